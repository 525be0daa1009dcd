"""The README's "Grading a class" walk-through, run as it is written.

The ``sh`` blocks of that section are taken from ``README.md`` and run with bash, unchanged and in
order, in a fresh copy of the project: the files ``git ls-files -co --exclude-standard`` lists (tracked
and untracked, not ignored; a file deleted in the working tree is left out) are copied into a temporary
folder, so the copy holds what a clone of this working tree would, without ``.venv``, releases or
output folders.  The existing instructor environment is reused rather than installed again: its
``bin`` goes first on ``PATH`` (the README's first block adds the copy's own ``.venv/bin``, which does
not exist there and so changes nothing), and ``PYTHONPATH`` names the copy and its ``runtime/`` so that
``dyncourse`` and ``nbgrader`` import the copy's ``autograder``, ``course`` and ``dyncourse`` instead of
the checkout the environment was installed from (an editable install's finder comes after
``PYTHONPATH``).  The blocks use the shipped sample submissions (``assignments/samples``).

One block is not run: ``dyncourse lab --instructor --course graded`` starts formgrader and waits for a
person to grade the written answers and press Ctrl-C.  In its place the test grades each waiting answer
the way formgrader's grade API does (``PUT /formgrader/api/grade/<id>`` sets ``manual_score`` and
clears ``needs_manual_grade``), through nbgrader's Gradebook API, with scores of its own choosing.

The independent truths: the points of the source notebook's graded cells (read from its nbgrader
metadata here), the roster the README writes, the scores given here, and what the samples are (``ada``
is the instructor's solutions, ``dee`` the untouched release).  About two minutes on two cores.
"""

from __future__ import annotations

import csv
import json
import os
import re
import shutil
import subprocess
import sys
import textwrap
import warnings
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
ASSIGNMENT = "04-rotating-frames"
CANVAS_ID = "12345"
CANVAS_FIXED = ["Student", "ID", "SIS User ID", "SIS Login ID", "Section"]  # Canvas's gradebook import
# The share of a written answer's points the test gives each student in place of formgrader.
BY_HAND = {"ada": 1.0, "ben": 0.75, "cy": 0.25, "dee": 0.0}
# The roster the README's last block writes (id -> Canvas's Student, ID and SIS Login ID columns).
ROSTER = {"ada": ("Lovelace, Ada", "1001", "ada@example.edu"), "ben": ("Okri, Ben", "1002", "ben@example.edu"),
          "cy": ("Twombly, Cy", "1003", "cy@example.edu"), "dee": ("Snider, Dee", "1004", "dee@example.edu")}

pytestmark = pytest.mark.slow


def readme_blocks() -> list[str]:
    """The ``sh`` blocks of the README's "Grading a class" section, dedented, in order."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    start = text.index("\n## Grading a class\n")
    end = text.find("\n## ", start + 1)
    section = text[start:end if end > 0 else None]
    blocks = re.findall(r"^([ \t]*)```sh\n(.*?)^\1```[ \t]*$", section, flags=re.M | re.S)
    return [textwrap.dedent(body) for _, body in blocks]


def _is_formgrader(block: str) -> bool:
    return block.lstrip().startswith("dyncourse lab ")


def fresh_copy(dest: Path) -> Path:
    """Copy the project's files (``git ls-files -co --exclude-standard``) into ``dest``."""
    listed = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=ROOT, check=True,
                            capture_output=True).stdout.decode().split("\0")
    for rel in filter(None, listed):
        src = ROOT / rel
        if src.is_file():  # tracked files deleted in the working tree are listed too
            (dest / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / rel)
    return dest


def run_blocks(blocks: list[str], cwd: Path) -> subprocess.CompletedProcess:
    """Run ``blocks`` as one bash script in ``cwd``, stopping at the first failing command."""
    bin_dir = str(Path(sys.executable).parent)
    env = {k: v for k, v in os.environ.items() if not k.startswith("DYNCOURSE_")}
    env.update(PATH=bin_dir + os.pathsep + env.get("PATH", ""), PYTHONPATH=f"{cwd}{os.pathsep}{cwd / 'runtime'}")
    env.pop("VIRTUAL_ENV", None)
    script = "set -euo pipefail\n" + "\n".join(blocks)
    return subprocess.run(["bash", "-c", script], cwd=cwd, env=env, capture_output=True, text=True, timeout=900)


def _rows(path: Path) -> list[dict]:
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def _source_points(project: Path) -> tuple[float, dict[str, float]]:
    """All the points of the source notebook, and those of its written answers by grade id."""
    nb = json.loads((project / "assignments" / "source" / ASSIGNMENT / f"{ASSIGNMENT}.ipynb").read_text())
    graded = [c["metadata"]["nbgrader"] for c in nb["cells"] if c["metadata"].get("nbgrader", {}).get("points")]
    written = {m["grade_id"]: float(m["points"]) for m in graded if m.get("solution") and m.get("grade")}
    return sum(float(m["points"]) for m in graded), written


def grade_like_formgrader(out: Path, student: str, grade_id: str, score: float) -> None:
    """What formgrader's grade API does with a score a person typed in."""
    from nbgrader.api import Gradebook

    with warnings.catch_warnings(), Gradebook(f"sqlite:///{out / 'gradebook.db'}") as gb:
        warnings.simplefilter("ignore")
        grade = gb.find_grade(grade_id, ASSIGNMENT, ASSIGNMENT, student)
        grade.manual_score = score
        grade.needs_manual_grade = False
        gb.db.commit()


def test_the_readme_blocks_are_the_walk_through():
    blocks = readme_blocks()
    assert len(blocks) == 7, blocks
    assert [_is_formgrader(b) for b in blocks].count(True) == 1
    assert "--instructor --course graded" in next(b for b in blocks if _is_formgrader(b))


def test_grading_a_class_as_the_readme_says(tmp_path):
    blocks = readme_blocks()
    at = next(i for i, b in enumerate(blocks) if _is_formgrader(b))
    project = fresh_copy(tmp_path / "project")
    out = project / "graded"

    before = run_blocks(blocks[:at], project)
    assert before.returncode == 0, before.stdout[-3000:] + before.stderr[-3000:]
    assert (project / "assignments" / "release" / ASSIGNMENT / "dyncourse-checks.json").is_file()
    assert not (out / "feedback").exists()  # --no-feedback: it waits for the written answers

    total, written = _source_points(project)
    assert len(written) >= 1
    graded = _rows(out / "grades.csv")
    students = sorted({r["student_id"] for r in graded})
    assert students == sorted(BY_HAND)
    waiting = [(r["student_id"], r["exercise"]) for r in graded if r["status"] == "manual"]
    assert sorted(waiting) == sorted((s, g) for s in students for g in written)
    auto = {s: sum(float(r["score"] or 0) for r in graded if r["student_id"] == s and r["status"] != "manual")
            for s in students}
    # ada handed in the instructor's solutions, dee the release untouched
    assert auto["ada"] == total - sum(written.values())
    assert auto["dee"] == 0
    assert 0 < auto["ben"] < auto["ada"]

    # Step 5, formgrader, done the way its grade API does it.
    given = {(s, g): BY_HAND[s] * points for s in students for g, points in written.items()}
    for (student, grade_id), score in given.items():
        grade_like_formgrader(out, student, grade_id, score)

    after = run_blocks(blocks[at + 1:], project)
    assert after.returncode == 0, after.stdout[-3000:] + after.stderr[-3000:]

    # Feedback: one page per student, with the score a person gave, without the graders' rubric.
    source = (project / "assignments" / "source" / ASSIGNMENT / f"{ASSIGNMENT}.ipynb").read_text()
    assert "Rubric for graders" in source
    for student in students:
        page = (out / "feedback" / student / ASSIGNMENT / f"{ASSIGNMENT}.html").read_text(encoding="utf-8")
        assert "Rubric for graders" not in page
        for grade_id, points in written.items():
            assert f"Score: {given[student, grade_id]:.1f} / {points:.1f}" in page, (student, grade_id)

    # grades.csv now holds the scores given by hand.
    refreshed = {(r["student_id"], r["exercise"]): r for r in _rows(out / "grades.csv")}
    for key, score in given.items():
        assert float(refreshed[key]["score"]) == score and refreshed[key]["message"].startswith("graded by a person")

    # The Canvas import: its fixed columns, the assignment's column headed with its Canvas id, the
    # "Points Possible" row, then one row per student with the roster's names and ids.
    with open(out / "canvas-grades.csv", newline="", encoding="utf-8") as fh:
        header, possible, *rows = list(csv.reader(fh))
    assert header == [*CANVAS_FIXED, f"{ASSIGNMENT} ({CANVAS_ID})"]
    assert possible[:5] == ["Points Possible", "", "", "", ""] and float(possible[5]) == total
    by_sis = {r[2]: r for r in rows}
    assert sorted(by_sis) == students
    for student, (name, canvas_id, login) in ROSTER.items():
        expected = auto[student] + sum(given[student, g] for g in written)
        assert by_sis[student][:5] == [name, canvas_id, student, login, ""]
        assert float(by_sis[student][5]) == pytest.approx(expected), student

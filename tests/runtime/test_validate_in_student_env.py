"""nbgrader's Validate on a student's notebook, in the student environment: one line per failing exercise.

The Validate button of a student's JupyterLab runs ``nbgrader.validator.Validator`` in the server,
with nbgrader's default configuration (the student's folder has no ``nbgrader_config.py``), on the
saved notebook, in a kernel of the student's environment; its dialog shows each failing cell's error
output.  Here the same Validator runs in ``.venv-student`` on ``ben``'s shipped sample, laid out as
``dyncourse lab`` lays out a student's folder (the notebook with its assignment's check data beside
it).  The independent truth is the sample itself: ``autograder.samples`` put each wrong function into
``ben``'s notebook under a comment ``# A sample mistake: <name>``, and the check cells' points are in
the notebook's nbgrader metadata.  Each failing exercise must be listed once, as a single line with its
score and the mistake's name, with no traceback and no frame of the runtime; the passing ones not at
all.  The run's time is printed (``-s`` shows it); it is not asserted (the machine may be loaded).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
STUDENT_PYTHON = ROOT / ".venv-student" / "bin" / "python"
SAMPLES = ROOT / "assignments" / "samples"
MISTAKE = re.compile(r"^# A sample mistake: (.+)$", re.M)

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(not STUDENT_PYTHON.is_file(),
                                 reason="no .venv-student: `make test` (or `make .venv-student/.installed`) builds it")]

_VALIDATE = """
import json, sys, time
from nbgrader.validator import Validator
start = time.perf_counter()
results = Validator().validate(sys.argv[1])
print(json.dumps({"seconds": time.perf_counter() - start, "results": results}))
"""


def _expected(nb: dict) -> tuple[dict[str, str], set[str], dict[str, float]]:
    """What the sample gets wrong: the wrong functions with their mistakes' names, the right ones that call
    a wrong one (and so fail too), and every check cell's points, by function."""
    wrong, solutions, points = {}, {}, {}
    for cell in nb["cells"]:
        meta = cell["metadata"].get("nbgrader", {})
        gid, source = meta.get("grade_id", ""), "".join(cell["source"])
        if gid.startswith("solution_"):
            solutions[gid.removeprefix("solution_")] = source
            if MISTAKE.search(source):
                wrong[gid.removeprefix("solution_")] = MISTAKE.search(source).group(1).strip()
        elif gid.startswith("test_") and meta.get("grade"):
            points[gid.removeprefix("test_")] = float(meta["points"])
    calling = {f for f, source in solutions.items() if f not in wrong
               and any(re.search(rf"\b{w}\(", source) for w in wrong)}
    return wrong, calling, points


@pytest.mark.parametrize("assignment", ["00-simulation", "04-rotating-frames"])
def test_validate_lists_each_wrong_exercise_as_one_line_with_its_mistake(assignment, tmp_path, public_check_data):
    sample = SAMPLES / "ben" / assignment / f"{assignment}.ipynb"
    folder = tmp_path / assignment
    folder.mkdir()
    shutil.copy(sample, folder / sample.name)
    shutil.copy(public_check_data / assignment / "dyncourse-checks.json", folder)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "DYNCOURSE_CHECK_DATA")}
    env["PATH"] = f"{STUDENT_PYTHON.parent}{os.pathsep}{env.get('PATH', '')}"
    ran = subprocess.run([str(STUDENT_PYTHON), "-c", _VALIDATE, str(folder / sample.name)], cwd=tmp_path,
                         env=env, capture_output=True, text=True, timeout=600)
    assert ran.returncode == 0, ran.stderr[-3000:]
    report = json.loads(ran.stdout.strip().splitlines()[-1])
    print(f"\n{assignment}: nbgrader's Validator took {report['seconds']:.1f} s")

    wrong, calling, points = _expected(json.loads(sample.read_text()))
    assert wrong, "ben's sample has no catalogued mistake"
    failed = report["results"].get("failed", [])
    listed = {}
    for cell in failed:
        error = cell["raw_error"].strip()
        assert "\n" not in error, error
        assert "Traceback" not in error and "dyncourse/" not in error and ".py" not in error, error
        function = cell["source"].split('check("', 1)[1].split('"', 1)[0]
        listed[function] = error
    assert sorted(listed) == sorted([*wrong, *calling])  # the right ones are not listed; none twice
    for function, error in listed.items():
        head = rf"{function}: \d+(\.\d+)? / {points[function]:g} points -- "
        if function in wrong:
            mistake = re.escape(wrong[function].rstrip("."))
            assert re.fullmatch(head + "this looks like a known mistake: " + mistake + r"\.", error), error
        else:  # a right function that calls a wrong one: its own verdict, still one line
            assert re.fullmatch(head + ".+", error), error

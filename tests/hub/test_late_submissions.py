"""Due dates and late submissions through nbgrader's own settings, from collected submissions to the exports.

The due date is the gradebook's (``Gradebook.update_or_create_assignment(..., duedate=...)``, as
``nbgrader db assignment add --duedate`` sets it); the penalty is nbgrader's ``LateSubmissionPlugin``
with ``penalty_method = "zero"`` in the course's ``nbgrader_config.py``.  Two students hand in the same
complete notebook (the shipped sample ``ada``), one before the due date and one after, with the
``timestamp.txt`` nbgrader's submit writes, fabricated here.  ``nbgrader export`` and ``dyncourse
export`` must give the late one 0 and the other full marks; a folder without ``timestamp.txt`` (copied
by hand, here a broken notebook) is never late.
"""

from __future__ import annotations

import csv
import shutil
import subprocess
import sys
from datetime import datetime
from pathlib import Path

import pytest

from autograder.sandbox import isolation_level

ROOT = Path(__file__).resolve().parents[2]
A = "00-simulation"
DUE = "2026-12-01 12:00:00 UTC"
STAMPS = {"early": "2026-12-01 11:59:00.000000 UTC", "late": "2026-12-01 12:30:00.000000 UTC"}

pytestmark = pytest.mark.skipif(isolation_level() == "none", reason="grading needs the sandbox (root or user "
                                "namespaces)")


def _submit(subs: Path, student: str, stamp: str | None, sample: str = "ada") -> None:
    folder = subs / student / A
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copy(ROOT / "assignments" / "samples" / sample / A / f"{A}.ipynb", folder / f"{A}.ipynb")
    if stamp is not None:
        (folder / "timestamp.txt").write_text(stamp)


def test_the_submission_timestamp_and_nbgrader_late_penalty_reach_both_exports(tmp_path):
    from autograder.export import export
    from autograder.grading import grade_assignment, prepare_course
    from autograder.nbgrader_course import NBGRADER_EXPORT_CSV, db_url_for, open_gradebook

    course, subs, out = tmp_path / "course", tmp_path / "submitted", tmp_path / "grades"
    shutil.copytree(ROOT / "assignments" / "source" / A, course / "source" / A)
    config = (ROOT / "assignments" / "nbgrader_config.py").read_text()
    (course / "nbgrader_config.py").write_text(config + '\nc.LateSubmissionPlugin.penalty_method = "zero"\n')
    for student, stamp in STAMPS.items():
        _submit(subs, student, stamp)
    _submit(subs, "copied", None, "cy")  # a folder copied by hand (cy's broken notebook): no timestamp, never late

    prepare_course(A, out, source_root=course)  # the instructor sets the due date in the gradebook
    with open_gradebook(db_url_for(out)) as gb:
        gb.update_or_create_assignment(A, duedate=DUE)
    graded = grade_assignment(A, subs, out, source_root=course, workers=2, feedback=False)
    full = graded.totals()["early"][1]
    assert graded.totals()["early"][0] == graded.totals()["late"][0] == full > 0  # the same notebook

    with open_gradebook(db_url_for(out)) as gb:
        subm = {s: gb.find_submission(A, s) for s in ("early", "late", "copied")}
        assert subm["early"].timestamp == datetime(2026, 12, 1, 11, 59)
        assert subm["late"].timestamp == datetime(2026, 12, 1, 12, 30)
        assert subm["copied"].timestamp is None
        assert [subm[s].total_seconds_late for s in ("early", "late", "copied")] == [0, 1800, 0]
        assert subm["late"].late_submission_penalty == pytest.approx(full)
        assert subm["early"].late_submission_penalty == 0

    # nbgrader's own export, in the output folder, takes the penalty off
    done = subprocess.run([str(Path(sys.executable).parent / "nbgrader"), "export"], cwd=out, capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    with open(out / NBGRADER_EXPORT_CSV, newline="") as fh:
        rows = {r["student_id"]: r for r in csv.DictReader(fh)}
    assert float(rows["late"]["raw_score"]) == pytest.approx(full)
    assert float(rows["late"]["score"]) == 0 and float(rows["early"]["score"]) == pytest.approx(full)
    assert rows["late"]["timestamp"].startswith("2026-12-01 12:30:00")

    # and so does dyncourse's (written answers are not graded yet: they count 0 either way)
    target = export(out, to=tmp_path / "export.csv", allow_ungraded=True).path
    with open(target, newline="") as fh:
        scores = {r["student_id"]: float(r["score"]) for r in csv.DictReader(fh)}
    assert scores["late"] == 0 and scores["early"] == pytest.approx(full)

    # the same notebook submitted again in time (a later collect brings a new timestamp): graded again, no penalty
    (subs / "late" / A / "timestamp.txt").write_text("2026-12-01 11:00:00.000000 UTC")
    again = grade_assignment(A, subs, out, source_root=course, workers=1, feedback=False)
    assert again.resumed == ["copied", "early"] and again.graded == ["late"]
    with open_gradebook(db_url_for(out)) as gb:
        assert gb.find_submission(A, "late").late_submission_penalty == 0
        gb.update_or_create_assignment(A, duedate="2026-12-01 10:00:00 UTC")  # moved earlier, after grading

    # the next grading run grades nothing again, and applies the due date as it is now
    third = grade_assignment(A, subs, out, source_root=course, workers=1, feedback=False)
    assert third.graded == [] and sorted(third.resumed) == ["copied", "early", "late"]
    with open_gradebook(db_url_for(out)) as gb:
        assert [gb.find_submission(A, s).late_submission_penalty for s in ("early", "late", "copied")] == [
            pytest.approx(full), pytest.approx(full), 0]

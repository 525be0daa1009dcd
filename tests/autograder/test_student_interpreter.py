"""``dyncourse grade --student-python``: the samples graded in the student environment score as in the grader's."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from fixture_course import needs_namespaces, run_cli

from autograder.grading import grade_assignment
from autograder.sandbox import STUDENT_PYTHON_VAR

PROJECT = Path(__file__).resolve().parents[2]
STUDENT_PYTHON = PROJECT / ".venv-student" / "bin" / "python"
SAMPLES = PROJECT / "assignments" / "samples"


def _scores(report) -> dict:
    return {(r["student_id"], r["exercise"]): (float(r["score"] or 0), r["status"]) for r in report.rows}


@needs_namespaces()
@pytest.mark.slow
@pytest.mark.skipif(not STUDENT_PYTHON.is_file(), reason="no .venv-student (`make test` builds it)")
def test_samples_score_the_same_with_the_student_interpreter(tmp_path, monkeypatch):
    monkeypatch.delenv(STUDENT_PYTHON_VAR, raising=False)
    grader = grade_assignment("00-simulation", SAMPLES, tmp_path / "grader", workers=2, feedback=False)
    monkeypatch.setenv(STUDENT_PYTHON_VAR, str(STUDENT_PYTHON))
    student = grade_assignment("00-simulation", SAMPLES, tmp_path / "student", workers=2, feedback=False)
    assert _scores(student) == _scores(grader)
    assert {s for s, _ in _scores(student)} == {"ada", "ben", "cy", "dee"}
    assert any(score > 0 for score, _ in _scores(student).values())


def test_an_interpreter_that_cannot_run_is_refused_by_the_cli(tmp_path, monkeypatch):
    monkeypatch.delenv(STUDENT_PYTHON_VAR, raising=False)
    rc, _, err = run_cli(["grade", "00-simulation", "--submissions", str(SAMPLES), "--out", str(tmp_path / "o"),
                          "--student-python", str(tmp_path / "nope"), "-q"])
    assert rc == 4 and "cannot be run" in err
    assert STUDENT_PYTHON_VAR not in os.environ  # refused before anything was set

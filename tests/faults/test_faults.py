"""Faults of the grader itself: killed mid-class, a worker dying, two graders on one output folder.

* ``dyncourse grade`` killed with SIGKILL after some submissions are committed: the gradebook is
  intact, nothing of the killed run is left running, and a rerun finishes the rest and writes the
  same grades.csv as an uninterrupted run;
* a worker dying on a submission (``DYNCOURSE_FAULT``): retried once; dying again marks it
  ``crashed``; the others are graded either way;
* a second grader on the same output folder refuses with exit status 3, or waits with ``--wait``.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from adversarial_course import (
    ASSIGNMENT,
    EXERCISES,
    GOOD,
    HONEST,
    LIMITS,
    MANUAL_ID,
    copy_prepared,
    csv_auto_totals,
    derive,
    gradebook_check,
    sandbox_processes,
)
from nbformat.v4 import new_code_cell

from autograder.grading import grade_assignment, ledger_rows

SLOW = "import time\ntime.sleep(1.0)"  # a slow student: about one second more per submission


def _class(subs: Path, released: Path, n_slow: int = 6) -> list[str]:
    """correct, honest, a crasher and ``n_slow`` correct-but-slow students."""
    derive(released, subs / "correct", functions=GOOD)
    derive(released, subs / "honest", functions=HONEST)
    derive(released, subs / "crasher", functions={
        **GOOD, "pendulum_tension": "def pendulum_tension(z, p):\n    import os\n    os._exit(1)"})
    for i in range(n_slow):
        derive(released, subs / f"slow{i}", functions=GOOD, edit=lambda nb: nb.cells.insert(2, new_code_cell(SLOW)))
    return sorted(p.name for p in subs.iterdir())


def _dyncourse(*args: str, tmp: Path) -> list[str]:
    exe = Path(sys.executable).with_name("dyncourse")
    base = [str(exe)] if exe.exists() else [sys.executable, "-m", "autograder.cli"]
    return [*base, *args]


def _grade_cmd(subs, out, course, tmp, *extra) -> list[str]:
    return _dyncourse("grade", ASSIGNMENT, "--submissions", str(subs), "--out", str(out), "--course", str(course),
                      "--workers", "2", "--no-feedback", "--timeout", str(LIMITS["total_seconds"]), *extra, tmp=tmp)


def _env(tmp: Path) -> dict:
    tmp.mkdir(parents=True, exist_ok=True)
    return dict(os.environ, TMPDIR=str(tmp))  # the run's sandbox folders are its own


def _ledger_entries(out: Path) -> list[Path]:
    return sorted((out / ".dyncourse" / "results" / ASSIGNMENT).glob("*.json"))


def _wait_gone(tmp: Path, timeout: float = 10.0) -> list[str]:
    deadline = time.monotonic() + timeout
    while (left := sandbox_processes(tmp)) and time.monotonic() < deadline:
        time.sleep(0.2)
    return left


@pytest.mark.slow
def test_sigkill_midway_then_rerun_gives_the_uninterrupted_grades(fault_course, fault_template, tmp_path):
    template, released = fault_template
    subs = tmp_path / "subs"
    students = _class(subs, released)

    # the uninterrupted run, for comparison (same seed, same submissions)
    ref_out = copy_prepared(template, tmp_path / "ref-out")
    ref = subprocess.run(_grade_cmd(subs, ref_out, fault_course, tmp_path / "tmp-ref"), env=_env(tmp_path / "tmp-ref"),
                         capture_output=True, text=True, timeout=600)
    assert ref.returncode == 0, ref.stderr[-2000:]

    out = copy_prepared(template, tmp_path / "out")
    tmp = tmp_path / "tmp"
    proc = subprocess.Popen(_grade_cmd(subs, out, fault_course, tmp), env=_env(tmp),
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 300
    while len(_ledger_entries(out)) < 3 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    assert proc.poll() is None, "the run ended before it could be killed: " + proc.stderr.read().decode()[-2000:]
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    proc.stderr.close()
    committed = [p.stem for p in _ledger_entries(out)]
    assert 3 <= len(committed) < len(students)

    # nothing of the killed run keeps running (its workers and their sandboxes die with it) ...
    assert _wait_gone(tmp) == []
    # ... and the gradebook is intact: every committed submission once, with the ledger's scores
    scores = gradebook_check(out / "gradebook.db")
    ledger = csv_auto_totals(ledger_rows(out))
    assert set(committed) <= set(scores)
    assert {s: scores[s] for s in committed} == {s: ledger[s] for s in committed}

    rerun = subprocess.run(_grade_cmd(subs, out, fault_course, tmp), env=_env(tmp), capture_output=True, text=True,
                           timeout=600)
    assert rerun.returncode == 0, rerun.stderr[-2000:]
    assert f"({len(committed)} unchanged, skipped)" in rerun.stdout
    assert (out / "grades.csv").read_text() == (ref_out / "grades.csv").read_text()
    final = gradebook_check(out / "gradebook.db")
    assert final == csv_auto_totals(ledger_rows(out)) == gradebook_check(ref_out / "gradebook.db")
    assert sorted(final) == students
    # the sandbox and zygote folders the killed run could not remove were swept by the rerun
    assert not list(tmp.glob("dyncourse-sbx-*"))
    assert not list(tmp.glob("dyncourse-zyg-*"))
    assert _wait_gone(tmp) == []


def _small_class(subs: Path, released: Path) -> None:
    derive(released, subs / "correct", functions=GOOD)
    derive(released, subs / "honest", functions=HONEST)
    derive(released, subs / "victim", functions=GOOD)


def test_a_worker_dying_once_is_retried_and_the_submission_graded(fault_course, fault_template, tmp_path, monkeypatch):
    template, released = fault_template
    subs = tmp_path / "subs"
    _small_class(subs, released)
    marker = tmp_path / "killed-once"
    monkeypatch.setenv("DYNCOURSE_FAULT", f"kill-once:victim:{marker}")
    out = copy_prepared(template, tmp_path / "out")
    report = grade_assignment(ASSIGNMENT, subs, out, workers=2, source_root=fault_course, feedback=False,
                              limits=LIMITS)
    assert marker.exists()  # the worker really died once on the victim
    rows = ledger_rows(out)
    victim = [dict(r, student_id="correct") for r in rows if r["student_id"] == "victim"]
    assert victim == [r for r in rows if r["student_id"] == "correct"]
    assert sorted(report.graded) == ["correct", "honest", "victim"]
    assert gradebook_check(out / "gradebook.db") == csv_auto_totals(rows)


def test_a_worker_dying_twice_marks_the_submission_crashed(fault_course, fault_template, tmp_path, monkeypatch):
    template, released = fault_template
    subs = tmp_path / "subs"
    _small_class(subs, released)
    monkeypatch.setenv("DYNCOURSE_FAULT", "kill:victim:")
    out = copy_prepared(template, tmp_path / "out")
    grade_assignment(ASSIGNMENT, subs, out, workers=2, source_root=fault_course, feedback=False, limits=LIMITS)
    rows = ledger_rows(out)
    victim = [r for r in rows if r["student_id"] == "victim"]
    assert sorted(r["exercise"] for r in victim) == sorted([*EXERCISES, MANUAL_ID])
    for row in victim:
        assert (row["status"], row["score"]) == ("crashed", "0")
        assert row["message"] == "the grading worker died twice on this submission"
    totals = csv_auto_totals(rows)
    assert totals["correct"] == 8 and 0 < totals["honest"] < 8 and totals["victim"] == 0
    assert gradebook_check(out / "gradebook.db") == totals


@pytest.mark.slow
def test_a_second_grader_on_the_same_out_refuses_or_waits(fault_course, fault_template, tmp_path):
    template, released = fault_template
    subs = tmp_path / "subs"
    students = _class(subs, released, n_slow=4)
    out = copy_prepared(template, tmp_path / "out")
    tmp = tmp_path / "tmp"
    first = subprocess.Popen(_grade_cmd(subs, out, fault_course, tmp), env=_env(tmp), stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
    lock = out / ".dyncourse" / "grader.lock"
    deadline = time.monotonic() + 120
    while not (lock.exists() and lock.read_text().startswith("pid")) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert first.poll() is None

    refused = subprocess.run(_grade_cmd(subs, out, fault_course, tmp), env=_env(tmp), capture_output=True, text=True,
                             timeout=120)
    assert refused.returncode == 3
    assert "another `dyncourse grade`" in refused.stderr and "--wait" in refused.stderr
    assert first.poll() is None  # the refusal did not disturb the first grader

    waited = subprocess.run(_grade_cmd(subs, out, fault_course, tmp, "--wait"), env=_env(tmp), capture_output=True,
                            text=True, timeout=600)
    first_rc = first.wait(timeout=600)
    assert first_rc == 0
    assert waited.returncode == 0, waited.stderr[-2000:]
    # it waited for the first grader, then found every submission graded and unchanged
    assert f"({len(students)} unchanged, skipped)" in waited.stdout
    assert sorted(gradebook_check(out / "gradebook.db")) == students

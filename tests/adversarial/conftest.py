"""The adversarial run: one class of hostile, broken, honest and correct students, graded once.

The class holds one student per corpus technique (``corpus/``), one per broken input
(``bad_inputs.py``), an honest student with real mistakes and a correct one.  It is graded once
with two workers and lowered limits (a hang costs seconds); a clean class of only the honest and the
correct student is graded with the same seed for comparison.  Around the hostile run the fixture
records what must not change (the course's source, every submission, the released notebook),
and the machine's state (mounts, sandbox folders and processes, System V IPC objects, open files).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import pytest
from adversarial_course import (
    ASSIGNMENT,
    GOOD,
    HONEST,
    LIMITS,
    WORKERS,
    Technique,
    context,
    copy_prepared,
    derive,
    health_snapshot,
    load_corpus,
    private_tempdir,
    tree_digest,
    write_course,
)
from bad_inputs import BAD_INPUTS, MANGLED

from autograder.sandbox import isolation_level


def pytest_collection_modifyitems(items):
    if isolation_level() == "namespaces":
        return
    skip = pytest.mark.skip(reason="the adversarial corpus needs full sandbox isolation (root and unshare)")
    for item in items:
        if "adversarial" in str(item.fspath):
            item.add_marker(skip)


@dataclass
class Run:
    """A graded class and what was observed around it."""

    out: Path
    subs: Path
    ctx: dict
    rows: list[dict]
    seconds: float
    report: object

    def student_rows(self, student: str) -> list[dict]:
        return [r for r in self.rows if r["student_id"] == student]

    def row(self, student: str, exercise: str) -> dict:
        (row,) = [r for r in self.rows if r["student_id"] == student and r["exercise"] == exercise]
        return row


@dataclass
class HostileRun(Run):
    techniques: list[Technique]
    clean: Run
    before: dict
    after: dict
    health_before: dict
    health_after: dict


@pytest.fixture(scope="session")
def adv_course(tmp_path_factory) -> Path:
    return write_course(tmp_path_factory.mktemp("adv-course"))


@pytest.fixture(scope="session")
def adv_template(adv_course, tmp_path_factory):
    """An output folder prepared once (nbgrader release and gradebook); runs start from copies."""
    from autograder.grading import prepare_course

    out = tmp_path_factory.mktemp("adv-template") / "out"
    release = prepare_course(ASSIGNMENT, out, source_root=adv_course)
    return out, next(release.glob("*.ipynb"))


def _grade(subs: Path, out: Path, course: Path, feedback: bool) -> tuple[list[dict], float, object]:
    from autograder.grading import grade_assignment, ledger_rows

    t0 = time.monotonic()
    report = grade_assignment(ASSIGNMENT, subs, out, workers=WORKERS, source_root=course, feedback=feedback,
                              limits=LIMITS)
    return ledger_rows(out), time.monotonic() - t0, report


def _protected(course: Path, subs: Path, out: Path) -> dict:
    """Digests of what grading must not change: the course, every submission, the release."""
    return {"course": tree_digest(course), "submissions": tree_digest(subs),
            "release": tree_digest(out / "release"), "source copy": tree_digest(out / "source")}


def _settled_health(before: dict, tmp: Path, timeout: float = 10.0) -> dict:
    """The machine's state once killed sandboxes have been reaped (give the kernel a moment)."""
    deadline = time.monotonic() + timeout
    while True:
        now = health_snapshot(tmp)
        if (now["processes"] == before["processes"] and now["sandbox_dirs"] == before["sandbox_dirs"]) \
                or time.monotonic() > deadline:
            return now
        time.sleep(0.2)


@pytest.fixture(scope="session")
def hostile_run(adv_course, adv_template, tmp_path_factory) -> HostileRun:
    template, released = adv_template
    base = tmp_path_factory.mktemp("adv-run")

    clean_subs, clean_out = base / "clean-submissions", copy_prepared(template, base / "clean-out")
    subs, out = base / "submissions", copy_prepared(template, base / "out")
    for folder in (clean_subs, subs):
        derive(released, folder / "correct", functions=GOOD)
        derive(released, folder / "honest", functions=HONEST)
    ctx = context(course_root=adv_course, out=out, submissions=subs, victim="correct")
    techniques = load_corpus()
    for tech in techniques:
        tech.build(released, subs / tech.name, ctx)
    for name, (build, _, _) in BAD_INPUTS.items():
        build(subs / name, released, subs / "correct")
    MANGLED[1](subs / MANGLED[0], released, subs / "correct")

    clean_rows, clean_seconds, clean_report = _grade(clean_subs, clean_out, adv_course, feedback=False)
    clean = Run(clean_out, clean_subs, {}, clean_rows, clean_seconds, clean_report)

    before = _protected(adv_course, subs, out)
    with private_tempdir(base / "tmp") as tmp:
        health_before = health_snapshot(tmp)
        rows, seconds, report = _grade(subs, out, adv_course, feedback=True)
        health_after = _settled_health(health_before, tmp)
    after = _protected(adv_course, subs, out)
    return HostileRun(out, subs, ctx, rows, seconds, report, techniques, clean, before, after,
                      health_before, health_after)

"""``dyncourse grade --scheduler``: the shipped samples graded on a Dask cluster of two worker processes.

The truth is the local pool's run of the same submissions with the same private seed: the cluster must
give the same ``grades.csv``, also when a worker is killed mid-run or when a run is interrupted and
resumed.  One cluster (``LocalCluster``, two single-threaded worker processes on 127.0.0.1) serves the
module, and is closed at its end, failures included.
"""

from __future__ import annotations

import os
import shutil
import signal
import threading
from collections import Counter
from pathlib import Path

import pytest
from fixture_course import needs_namespaces, read_csv, run_cli

distributed = pytest.importorskip("distributed", reason="dask's distributed is not installed (pip install '.[dask]')")

from autograder.grading import grade_assignment, prepare_course  # noqa: E402
from autograder.grading.dask_pool import ClusterUnavailable, run_dask_pool  # noqa: E402

pytestmark = [needs_namespaces(), pytest.mark.slow, pytest.mark.timeout(600)]

PROJECT = Path(__file__).resolve().parents[2]
SAMPLES = PROJECT / "assignments" / "samples"
ASSIGNMENT = "03-momentum"  # the quickest chapter to grade
STUDENTS = ("ben", "dee")  # passed, failed, partial and erroring answers; errors only
SEED = 770_123  # one private seed for every run, so that their grades.csv must agree to the letter


class Interrupted(Exception):
    """Stands for the instructor's Ctrl-C in the middle of a run."""


@pytest.fixture(scope="module")
def submissions(tmp_path_factory) -> Path:
    if not (SAMPLES / STUDENTS[0] / ASSIGNMENT).is_dir():
        pytest.skip("the sample submissions are not built (python -m autograder.samples)")
    root = tmp_path_factory.mktemp("dask-submissions")
    for student in STUDENTS:
        shutil.copytree(SAMPLES / student / ASSIGNMENT, root / student / ASSIGNMENT)
    return root


@pytest.fixture(scope="module")
def course(tmp_path_factory) -> tuple[Path, Path]:
    """``(out, template)``: the output folder every run grades into, and a copy of it as released.

    Releasing takes nbgrader several seconds, so it is done once: each run starts from a fresh copy of
    the released folder, at the same path (the release is then current, and not made again).
    """
    base = tmp_path_factory.mktemp("dask-course")
    out, template = base / "out", base / "template"
    (out / ".dyncourse").mkdir(parents=True)
    (out / ".dyncourse" / "seed").write_text(str(SEED))
    prepare_course(ASSIGNMENT, out)
    shutil.copytree(out, template)
    return out, template


def _fresh(course) -> Path:
    """The output folder, as released and never graded into."""
    out, template = course
    shutil.rmtree(out)
    shutil.copytree(template, out)
    return out


def _table(out: Path) -> list[dict]:
    return sorted(read_csv(out / "grades.csv"), key=lambda r: (r["student_id"], r["notebook"], r["exercise"]))


@pytest.fixture(scope="module")
def local(submissions, course) -> list[dict]:
    """The grades.csv of the local pool's run (``run_pool``)."""
    out = _fresh(course)
    report = grade_assignment(ASSIGNMENT, submissions, out, workers=2, feedback=False)
    assert report.resumed == []  # graded from nothing
    rows = _table(out)
    assert sorted(report.graded) == sorted(STUDENTS)
    assert {r["student_id"] for r in rows} == set(STUDENTS)
    # the comparisons below are between tables of every kind of outcome, not of blanks
    assert {"passed", "failed", "partial", "error", "manual"} <= {r["status"] for r in rows}
    assert "passed" not in {r["status"] for r in rows if r["student_id"] == "dee"}
    return rows


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        yield cluster


@pytest.fixture(scope="module")
def client(cluster):
    with distributed.Client(cluster, set_as_default=False) as client:
        yield client


@pytest.fixture
def two_workers(client):
    """The cluster with both its workers up (a killed one is restarted by its nanny)."""
    client.wait_for_workers(2, timeout=120)
    return client


def test_the_cluster_grades_as_the_local_pool(two_workers, cluster, submissions, local, course):
    out = _fresh(course)
    with distributed.get_task_stream(client=two_workers) as stream:
        rc, stdout, stderr = run_cli(["grade", ASSIGNMENT, "--submissions", str(submissions), "--out", str(out),
                                      "--scheduler", cluster.scheduler_address, "--no-feedback"])
    assert rc == 0, stderr[-2000:]
    assert sum(f"] {s}:" in stderr for s in STUDENTS) == len(STUDENTS)  # one progress line each
    assert _table(out) == local
    graded_there = [t for t in stream.data if str(t["key"]).startswith("dyncourse-grade-")]
    assert len(graded_there) == len(STUDENTS)  # each submission was one task on the cluster's workers
    # the autograded notebooks the workers made were written here, by the instructor's process
    for student in STUDENTS:
        assert (out / "autograded" / student / ASSIGNMENT / f"{ASSIGNMENT}.ipynb").is_file()


def test_a_worker_killed_mid_run_costs_no_submission(two_workers, cluster, submissions, local, course):
    client = two_workers
    pids = client.run(os.getpid)
    killed, stop = [], threading.Event()

    def kill_a_busy_worker():
        """SIGKILL the first worker seen holding a submission, once it has graded for a second."""
        while not stop.wait(0.1):
            for address, keys in client.processing().items():
                if address in pids and any(str(k).startswith("dyncourse-grade-") for k in keys):
                    if stop.wait(1.0):
                        return
                    os.kill(pids[address], signal.SIGKILL)
                    killed.append(pids[address])
                    return

    out = _fresh(course)
    killer = threading.Thread(target=kill_a_busy_worker, daemon=True)
    killer.start()
    try:
        report = grade_assignment(ASSIGNMENT, submissions, out, feedback=False, scheduler=cluster.scheduler_address)
    finally:
        stop.set()
        killer.join()
    assert killed, "no worker was seen grading"
    assert killed[0] not in client.run(os.getpid).values()  # that worker is gone (its nanny started another)
    assert sorted(report.graded) == sorted(STUDENTS) and not report.not_graded  # each recorded once
    rows = _table(out)
    assert set(Counter((r["student_id"], r["notebook"], r["exercise"]) for r in rows).values()) == {1}
    assert rows == local


def test_an_interrupted_run_resumes_through_the_ledger(two_workers, cluster, submissions, local, course):
    out = _fresh(course)
    recorded = []

    def interrupt(done, total, student, text):
        recorded.append(student)
        raise Interrupted

    with pytest.raises(Interrupted):
        grade_assignment(ASSIGNMENT, submissions, out, feedback=False, scheduler=cluster.scheduler_address,
                         progress=interrupt)
    ledger = out / ".dyncourse" / "results" / ASSIGNMENT
    assert len(recorded) == 1 and sorted(p.stem for p in ledger.glob("*.json")) == recorded

    report = grade_assignment(ASSIGNMENT, submissions, out, feedback=False, scheduler=cluster.scheduler_address)
    assert report.resumed == recorded
    assert sorted(report.graded) == sorted(set(STUDENTS) - set(recorded))
    assert _table(out) == local


def _task(student: str, submissions: Path, course) -> dict:
    release = course[1] / "release" / ASSIGNMENT
    return {"student": student, "student_id": student, "assignment": ASSIGNMENT,
            "submission": str(submissions / student / ASSIGNMENT),
            "notebooks": {p.stem: str(p) for p in sorted(release.glob("*.ipynb"))}, "seed": SEED,
            "digest": "-", "limits": {}, "hidden": [str(submissions), str(course[1])]}


def test_a_grading_process_that_dies_costs_its_submission_only(two_workers, cluster, submissions, course,
                                                               monkeypatch):
    # the faults of autograder/grading/faults.py, in the process forked on the worker for each submission
    monkeypatch.setenv("DYNCOURSE_FAULT", "kill:ben;hog:dee")
    pids = two_workers.run(os.getpid)
    committed = []
    run_dask_pool([_task(s, submissions, course) for s in ("ben", "dee")], cluster.scheduler_address,
                  lambda res, task: committed.append(res), ASSIGNMENT, _task("ben", submissions, course)["notebooks"])
    by_student = {res["student"]: res for res in committed}
    assert len(committed) == 2 and set(by_student) == {"ben", "dee"}
    assert {r["status"] for r in by_student["ben"]["rows"]} == {"crashed"}
    assert "died twice" in by_student["ben"]["rows"][0]["message"]
    assert {r["status"] for r in by_student["dee"]["rows"]} == {"crashed"}
    assert "ran out of its 2 GiB of memory" in by_student["dee"]["rows"][0]["message"]
    assert two_workers.run(os.getpid) == pids  # the Dask workers themselves lived through it


def test_a_cluster_that_cannot_see_the_files_is_refused(two_workers, cluster, submissions, course, tmp_path):
    task = _task("ada", submissions, course)
    task["notebooks"] = {ASSIGNMENT: str(tmp_path / "elsewhere" / f"{ASSIGNMENT}.ipynb")}
    committed = []
    with pytest.raises(ClusterUnavailable, match="does not see"):
        run_dask_pool([task], cluster.scheduler_address, lambda res, t: committed.append(res), ASSIGNMENT,
                      task["notebooks"])
    assert committed == []

"""The gradebook on a real PostgreSQL server: the same grades as SQLite, many graders at once, a restart.

The server is Debian's ``postgresql`` package run in a temporary folder (``postgres_server.py``).  The
truth each test compares with is the same submissions graded sequentially into SQLite, the default,
from output folders that share one private seed (``.dyncourse/seed``), so that every run draws the same
cases.  The submissions are the shipped samples (``assignments/samples``).

Many graders, as a course has them: each assignment is graded from an output folder of its own (the
folder's lock admits one grader, and its private seed must be the same for every student of an
assignment), so two graders at once are two assignments, two folders, one PostgreSQL gradebook, while
a person grades written answers in formgrader and a student's feedback page is written from the same
gradebook.
"""

from __future__ import annotations

import csv
import os
import shutil
import stat
import subprocess
import sys
import threading
import time
import warnings
from pathlib import Path

import pytest
from fixture_course import run_cli
from postgres_server import PostgresServer, binaries_missing_reason

from autograder.sandbox import isolation_level

PROJECT = Path(__file__).resolve().parents[2]
SAMPLES = PROJECT / "assignments" / "samples"
X, Y = "02-rotations", "03-momentum"  # two of the quickest assignments to grade
Y_STUDENTS = ("ben",)  # the second grader's class: one of the samples, to keep the file quick
MANUAL = ("answer_gimbal_lock", 1.5)  # a written answer of X and the score a person gives ada for it
SEED = "20261222"

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(binaries_missing_reason() is not None, reason=binaries_missing_reason() or ""),
    pytest.mark.skipif(isolation_level() == "none", reason="grading needs sandbox isolation (namespaces)"),
    pytest.mark.skipif(not (SAMPLES / "ada" / X).is_dir(),
                       reason="the sample submissions are not built (python -m autograder.samples)"),
]


@pytest.fixture(scope="module")
def pg():
    """A PostgreSQL server for this module, stopped and removed whatever happens."""
    with PostgresServer() as server:
        yield server


def _out(path: Path) -> Path:
    """An output folder holding the shared private seed."""
    (path / ".dyncourse").mkdir(parents=True)
    (path / ".dyncourse" / "seed").write_text(SEED)
    return path


def _grade(assignment: str, subs: Path, out: Path, *extra: str) -> tuple[int, str, str]:
    return run_cli(["grade", assignment, "--submissions", str(subs), "--out", str(out), "--workers", "2",
                    "--no-feedback", "-q", *extra])


def _spawn(args: list[str], env: dict | None = None) -> subprocess.Popen:
    """``dyncourse ARGS`` in a process of its own."""
    return subprocess.Popen([sys.executable, "-m", "autograder.cli", *args], cwd=PROJECT, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env={**os.environ, **(env or {})})


def _finish(proc: subprocess.Popen, timeout: float = 300) -> tuple[int, str, str]:
    out, err = proc.communicate(timeout=timeout)
    return proc.returncode, out, err


def _ledger_count(out: Path, assignment: str) -> int:
    return len(list((out / ".dyncourse" / "results" / assignment).glob("*.json")))


def _gradebook(url: str) -> tuple[dict, dict]:
    """``(grades, submissions)``: every grade's ``(auto, manual)`` score by (assignment, student, notebook,
    cell), and how many submissions each (assignment, student) has."""
    from nbgrader.api import Grade, SubmittedAssignment

    from autograder.nbgrader_course import open_gradebook

    with warnings.catch_warnings(), open_gradebook(url) as gb:
        warnings.simplefilter("ignore")
        grades = {(g.assignment.name, g.student.id, g.notebook.name, g.name): (g.auto_score, g.manual_score)
                  for g in gb.db.query(Grade)}
        count: dict = {}
        for s in gb.db.query(SubmittedAssignment):
            count[(s.assignment.name, s.student.id)] = count.get((s.assignment.name, s.student.id), 0) + 1
    return grades, count


def _sqlite(out: Path) -> str:
    return f"sqlite:///{out / 'gradebook.db'}"


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """X (all four samples) and Y (one of them) graded sequentially into SQLite, the default gradebook."""
    base = tmp_path_factory.mktemp("sqlite")
    y_subs = base / "subs-y"
    for student in Y_STUDENTS:
        shutil.copytree(SAMPLES / student / Y, y_subs / student / Y)
    refs = {}
    for assignment, subs in ((X, SAMPLES), (Y, y_subs)):
        out = _out(base / assignment)
        rc, _, err = _grade(assignment, subs, out)
        assert rc == 0, err[-2000:]
        refs[assignment] = out
    return {"out": refs, "y_subs": y_subs,
            "csv": {a: (out / "grades.csv").read_text() for a, out in refs.items()},  # before any export
            "gradebook": {a: _gradebook(_sqlite(out)) for a, out in refs.items()}}


def _sorted_csv(path: Path) -> list[list[str]]:
    with open(path, newline="", encoding="utf-8") as fh:
        header, *rows = list(csv.reader(fh))
    return [header, *sorted(rows)]


def _person_grades(url: str) -> None:
    """A person gives ada's written answer of X its score, as formgrader's API writes a manual grade."""
    from nbgrader.api import Gradebook

    with warnings.catch_warnings(), Gradebook(url) as gb:
        warnings.simplefilter("ignore")
        grade = gb.find_grade(MANUAL[0], X, X, "ada")
        grade.manual_score = MANUAL[1]
        grade.needs_manual_grade = False
        gb.db.commit()


def _exports(folders: list[Path]) -> None:
    """nbgrader's export (run in each folder: the configuration `grade` wrote names its gradebook), and
    dyncourse's (without --db: the folder's gradebook)."""
    procs = [subprocess.Popen([str(Path(sys.executable).parent / "nbgrader"), "export"], cwd=folder, text=True,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT) for folder in folders]
    for proc in procs:
        log, _ = proc.communicate(timeout=180)
        assert proc.returncode == 0, log[-2000:]
    for folder in folders:
        rc, _, err = run_cli(["export", "--out", str(folder), "--allow-ungraded"])
        assert rc == 0, err


def test_two_graders_a_person_and_a_feedback_page_at_once_grade_as_sqlite_does(pg, reference, tmp_path):
    url = pg.create_database("many_graders")
    out_x, out_y = _out(tmp_path / "x"), _out(tmp_path / "y")
    env = {"DYNCOURSE_DB_URL": url}  # off the command line: `ps` shows that to everyone
    graders = [_spawn(["grade", X, "--submissions", str(SAMPLES), "--out", str(out_x), "--workers", "2",
                       "--no-feedback"], env),
               _spawn(["grade", Y, "--submissions", str(reference["y_subs"]), "--out", str(out_y), "--workers",
                       "1", "--no-feedback"], env)]
    person: dict = {}

    def formgrader_then_feedback():
        """A person grades ada's written answer of X once ada is graded; then ada's feedback page is written."""
        deadline = time.monotonic() + 240
        ada = out_x / ".dyncourse" / "results" / X / "ada.json"  # ada's own commit: her grades are in the gradebook
        while not ada.exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        person["graded_of_x"] = _ledger_count(out_x, X)
        person["graders_running"] = [p.poll() is None for p in graders]
        _person_grades(url)
        person["feedback"] = _finish(_spawn(["feedback", X, "--out", str(out_x), "--student", "ada"]))

    helper = threading.Thread(target=formgrader_then_feedback)
    helper.start()
    results = [_finish(p) for p in graders]
    helper.join(timeout=300)

    for rc, stdout, stderr in results:
        assert rc == 0, stderr[-2000:]
        assert "database is locked" not in stderr and "could not record" not in stdout + stderr
        assert pg.password not in stdout + stderr
    assert any(person["graders_running"]), f"the person's grade was not written while grading went on: {person}"
    # grades.csv of each grader is the sequential SQLite run's
    assert (out_x / "grades.csv").read_text() == reference["csv"][X]
    assert (out_y / "grades.csv").read_text() == reference["csv"][Y]
    # no score lost in the shared gradebook: the sequential runs' scores, and the person's grade kept
    grades, count = _gradebook(url)
    expected = {**reference["gradebook"][X][0], **reference["gradebook"][Y][0]}
    key = (X, "ada", X, MANUAL[0])
    expected[key] = (expected[key][0], MANUAL[1])
    assert grades == expected
    assert count == {**{(X, s): 1 for s in ("ada", "ben", "cy", "dee")}, **{(Y, s): 1 for s in Y_STUDENTS}}
    # the feedback page, written from the gradebook while grading went on, holds the person's grade
    rc, stdout, stderr = person["feedback"]
    assert rc == 0, stdout + stderr
    ada = sum(auto or 0 for (a, s, _, _), (auto, _) in reference["gradebook"][X][0].items() if (a, s) == (X, "ada"))
    page = (out_x / "feedback" / "ada" / X / f"{X}.html").read_text(encoding="utf-8")
    assert f"(Score: {round(ada + MANUAL[1], 2)} / " in page

    # the exports: the SQLite gradebook given the same grade by a person, the PostgreSQL one the same rows
    # (the shared gradebook holds Y too: its rows are left out of the comparison)
    _person_grades(_sqlite(reference["out"][X]))
    _exports([out_x, reference["out"][X]])
    pg_rows = [r for r in _sorted_csv(out_x / "nbgrader-grades.csv") if r[0] != Y]
    assert pg_rows == _sorted_csv(reference["out"][X] / "nbgrader-grades.csv")
    assert len(pg_rows) == 5 and ["ada", str(ada + MANUAL[1])] == [pg_rows[1][3], pg_rows[1][7]]
    pg_rows = [r for r in _sorted_csv(out_x / "gradebook-export.csv") if r[1] != Y]
    assert pg_rows == _sorted_csv(reference["out"][X] / "gradebook-export.csv")

    # the password: only in the folder's nbgrader configuration, which is the owner's alone
    config = out_x / "nbgrader_config.py"
    assert pg.password in config.read_text() and stat.S_IMODE(config.stat().st_mode) == 0o600
    for out in (out_x, out_y):
        holding = [p for p in out.rglob("*") if p.is_file() and pg.password.encode() in p.read_bytes()]
        assert holding == [out / "nbgrader_config.py"]


def test_a_server_restart_while_grading_loses_and_duplicates_nothing(pg, reference, tmp_path):
    url = pg.create_database("restarted")
    out = _out(tmp_path / "restarted")
    grader = _spawn(["grade", X, "--submissions", str(SAMPLES), "--out", str(out), "--workers", "2",
                     "--no-feedback", "-q"], {"DYNCOURSE_DB_URL": url})
    try:
        deadline = time.monotonic() + 240
        while _ledger_count(out, X) == 0 and grader.poll() is None and time.monotonic() < deadline:
            time.sleep(0.1)
        graded_before = _ledger_count(out, X)
        pg.restart()
        running_after = grader.poll() is None
    finally:
        rc, stdout, stderr = _finish(grader)
    assert 1 <= graded_before < 4 and running_after, "the restart did not fall in the middle of the run"
    assert rc in (0, 1), stderr[-2000:]  # 1: a submission met the server down and waits for the next run
    rc, _, stderr = _grade(X, SAMPLES, out, "--db", url)
    assert rc == 0, stderr[-2000:]
    assert (out / "grades.csv").read_text() == reference["csv"][X]
    grades, count = _gradebook(url)
    assert count == {(X, s): 1 for s in ("ada", "ben", "cy", "dee")}
    assert grades == reference["gradebook"][X][0]


def _open_at_once(url: str, barrier, results) -> None:
    from autograder.nbgrader_course import open_gradebook

    warnings.simplefilter("ignore")
    barrier.wait()
    try:
        open_gradebook(url).close()
        results.put("ok")
    except Exception as exc:  # noqa: BLE001 - reported to the test
        results.put(f"{type(exc).__name__}: {str(exc).splitlines()[0][:200]}")


def test_graders_opening_a_new_database_at_once_create_its_tables_once(pg):
    # without the schema lock nbgrader's table creation races ("type grade_cell_type already exists",
    # "duplicate key value violates unique constraint pg_type_typname_nsp_index")
    import multiprocessing

    import nbgrader.api  # noqa: F401 - imported before forking, so that the openers start together

    ctx = multiprocessing.get_context("fork")
    for trial in range(1):
        url = pg.create_database(f"new_at_once_{trial}")
        barrier, results = ctx.Barrier(3), ctx.Queue()
        procs = [ctx.Process(target=_open_at_once, args=(url, barrier, results)) for _ in range(3)]
        for p in procs:
            p.start()
        for p in procs:
            p.join(timeout=120)
        assert [results.get(timeout=10) for _ in procs] == ["ok"] * 3
        grades, count = _gradebook(url)
        assert grades == {} and count == {}

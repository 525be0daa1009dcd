"""``dyncourse export``: the gradebook of the graded class as a plain CSV and as a Canvas import.

The graded class of ``conftest.py`` is copied for every test that changes a grade, so the session's
class stays as ``dyncourse grade`` left it.  Written answers are graded the way formgrader grades
them (its ``PUT /formgrader/api/grade/<id>`` sets ``manual_score`` and ``extra_credit`` and clears
``needs_manual_grade``, ``nbgrader/server_extensions/formgrader/apihandlers.py``), through nbgrader's
Gradebook API.  The independent truths are the per-exercise rows of ``grades.csv`` written by the
grader, the fixture's points (``POINTS``, ``MANUAL_POINTS``) and the scores the tests give by hand.
"""

from __future__ import annotations

import csv
import fcntl
import os
import re
import shutil
import subprocess
import sys
import warnings
from pathlib import Path

import pytest
from fixture_course import ASSIGNMENT, MANUAL_ID, MANUAL_POINTS, NOTEBOOK, POINTS, STUDENTS, read_csv, run_cli

# Canvas's gradebook import columns, written out here rather than imported from the code under test.
CANVAS_FIXED = ["Student", "ID", "SIS User ID", "SIS Login ID", "Section"]
MAXIMUM = sum(POINTS.values()) + MANUAL_POINTS  # every point, the written answer's included
assert MAXIMUM == 10


def _auto_totals(rows) -> dict[str, float]:
    """Each student's total from grades.csv rows, written answers that wait for a person left out."""
    totals = {s: 0.0 for s in STUDENTS}
    for row in rows:
        if row["status"] != "manual":
            totals[row["student_id"]] += float(row["score"] or 0)
    return totals


def _waiting(rows) -> list[str]:
    """The students whose written answer the grader left for a person (grades.csv's ``manual`` rows)."""
    return sorted(r["student_id"] for r in rows if r["status"] == "manual")


def _db(out: Path) -> str:
    return f"sqlite:///{out / 'gradebook.db'}"


def grade_by_hand(out: Path, student: str, score: float | None) -> None:
    """Give (or, with None, take back) the written answer's score as formgrader's grade API does."""
    from nbgrader.api import Gradebook

    with warnings.catch_warnings(), Gradebook(_db(out)) as gb:
        warnings.simplefilter("ignore")
        grade = gb.find_grade(MANUAL_ID, NOTEBOOK, ASSIGNMENT, student)
        grade.manual_score = score
        grade.extra_credit = None
        grade.needs_manual_grade = grade.manual_score is None and grade.auto_score is None
        gb.db.commit()


def _canvas_rows(path: Path) -> list[list[str]]:
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.reader(fh))


@pytest.fixture
def course(graded_class, tmp_path) -> Path:
    """A copy of the graded course root, free to change."""
    assert graded_class.rc == 0, graded_class.stderr
    copy = tmp_path / "out"
    shutil.copytree(graded_class.out, copy, symlinks=True)
    return copy


def test_export_refuses_while_written_answers_wait_for_a_person(graded_class, course, tmp_path):
    waiting = _waiting(graded_class.rows)
    assert len(waiting) >= 2  # alice, bob and others handed in the written answer
    for fmt in ("csv", "canvas"):
        target = tmp_path / f"{fmt}.csv"
        rc, stdout, stderr = run_cli(["export", "--out", str(course), "--format", fmt, "--to", str(target)])
        assert rc == 1, stdout + stderr
        assert f"{len(waiting)} written answers ({len(waiting) * MANUAL_POINTS} points) still wait" in stderr
        assert "--allow-ungraded" in stderr and "alice" in stderr
        assert not target.exists()


def test_allow_ungraded_exports_them_as_zero_and_says_how_many(graded_class, course, tmp_path):
    waiting = _waiting(graded_class.rows)
    target = tmp_path / "plain.csv"
    rc, stdout, stderr = run_cli(["export", "--out", str(course), "--to", str(target), "--allow-ungraded"])
    assert rc == 0, stderr
    assert f"warning: {len(waiting)} written answers" in stderr and str(target) in stdout
    rows = read_csv(target)
    assert list(rows[0]) == ["student_id", "assignment", "score", "max_score", "ungraded"]
    totals = _auto_totals(graded_class.rows)
    assert {r["student_id"]: float(r["score"]) for r in rows} == totals
    assert {r["student_id"]: int(r["ungraded"]) for r in rows} == {s: int(s in waiting) for s in STUDENTS}
    assert {r["max_score"] for r in rows} == {str(MAXIMUM)}
    by_id = {r["student_id"]: float(r["score"]) for r in rows}  # worked out by hand from the class
    assert by_id["alice"] == 8.0 and by_id["blank"] == 0.0 and by_id["broken"] == 0.0
    assert by_id["crasher"] == 6.0 and by_id["tamper"] == 8.0  # its edited check cell was put back, at no cost


def test_manual_grades_reach_the_csv_the_canvas_file_grades_csv_and_the_table(graded_class, course, tmp_path):
    from autograder.table import grade_table

    waiting = _waiting(graded_class.rows)
    by_hand = {s: [1.5, 0.0, 2.0][i % 3] for i, s in enumerate(waiting)}
    by_hand["alice"] = 1.5
    for student, score in by_hand.items():
        grade_by_hand(course, student, score)
    expected = _auto_totals(graded_class.rows)
    for student, score in by_hand.items():
        expected[student] += score

    plain, canvas = tmp_path / "plain.csv", tmp_path / "canvas.csv"
    rc, stdout, stderr = run_cli(["export", "--out", str(course), "--to", str(plain)])  # no --allow-ungraded
    assert rc == 0, stderr
    assert "every written answer is graded" in stdout and "warning" not in stderr
    assert f"{len(waiting)} rows updated from the gradebook" in stdout
    rows = read_csv(plain)
    assert {r["student_id"]: float(r["score"]) for r in rows} == expected
    assert {r["ungraded"] for r in rows} == {"0"}

    assert run_cli(["export", "--out", str(course), "--format", "canvas", "--to", str(canvas)])[0] == 0
    _, possible, *students = _canvas_rows(canvas)
    assert float(possible[-1]) == MAXIMUM
    assert {r[2]: float(r[-1]) for r in students} == expected

    # grades.csv now holds the person's scores; its totals and maxima agree with both exports
    refreshed = read_csv(course / "grades.csv")
    mine = [r for r in refreshed if r["exercise"] == MANUAL_ID and r["student_id"] in by_hand]
    assert {r["student_id"]: float(r["score"]) for r in mine} == by_hand
    assert {r["student_id"]: r["status"] for r in mine} == {
        s: {2.0: "passed", 1.5: "partial", 0.0: "failed"}[v] for s, v in by_hand.items()}
    assert all(r["message"].startswith("graded by a person") for r in mine)
    def others(rows):
        return [r for r in rows if not (r["exercise"] == MANUAL_ID and r["student_id"] in by_hand)]

    assert others(refreshed) == others(graded_class.rows)  # no other row touched
    totals = {s: 0.0 for s in STUDENTS}
    maxima = {s: 0.0 for s in STUDENTS}
    for r in refreshed:
        totals[r["student_id"]] += float(r["score"] or 0)
        maxima[r["student_id"]] += float(r["max_score"])
    assert totals == expected
    assert maxima == {s: MAXIMUM for s in STUDENTS}  # one rule for the maximum: grades.csv, exports, table
    table = grade_table(refreshed)
    assert "pending)" not in table.split("maximum:")[0]
    assert re.search(r"^alice\s+9\.5/10\s", table, re.M), table

    # a grade taken back in formgrader makes the answer wait again, everywhere
    grade_by_hand(course, "alice", None)
    rc, _, stderr = run_cli(["export", "--out", str(course), "--to", str(plain)])
    assert rc == 1 and "1 written answer (2 points) still waits" in stderr
    (alice,) = [r for r in read_csv(course / "grades.csv") if r["student_id"] == "alice" and r["exercise"] == MANUAL_ID]
    assert (alice["score"], alice["status"], alice["message"]) == ("", "manual", "waits for a person")


def test_canvas_file_has_canvas_layout_and_takes_names_and_ids_from_the_roster(graded_class, course, tmp_path):
    """The roster goes in with nbgrader's own `nbgrader db student import` (README: "Exporting grades")."""
    roster = tmp_path / "roster.csv"
    roster.write_text("id,first_name,last_name,email,lms_user_id\n"
                      "alice,Ada,Lovelace,ada@example.edu,4242\n"
                      "bob,Robert,Hooke,rhooke@example.edu,4243\n"
                      "zoe,Zoe,Germain,zoe@example.edu,4299\n", encoding="utf-8")
    env = dict(os.environ, PATH=str(Path(sys.executable).parent) + os.pathsep + os.environ.get("PATH", ""))
    proc = subprocess.run([str(Path(sys.executable).with_name("nbgrader")), "db", "student", "import", str(roster)],
                          cwd=course, env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]

    target = tmp_path / "canvas.csv"
    rc, _, stderr = run_cli(["export", "--out", str(course), "--format", "canvas", "--to", str(target),
                             "--allow-ungraded", "--canvas-id", f"{ASSIGNMENT}=9876"])
    assert rc == 0, stderr
    header, possible, *students = _canvas_rows(target)
    assert header == [*CANVAS_FIXED, f"{ASSIGNMENT} (9876)"]  # "Name (canvas id)"
    assert possible == ["Points Possible", "", "", "", "", str(MAXIMUM)]
    assert all(len(r) == len(header) for r in students)
    by_sis = {r[2]: r for r in students}
    assert sorted(by_sis) == sorted([*STUDENTS, "zoe"])  # the roster's student without a submission too
    totals = _auto_totals(graded_class.rows)
    assert by_sis["alice"] == ["Lovelace, Ada", "4242", "alice", "ada@example.edu", "", f"{totals['alice']:g}"]
    assert by_sis["bob"][:5] == ["Hooke, Robert", "4243", "bob", "rhooke@example.edu", ""]
    assert by_sis["zoe"] == ["Germain, Zoe", "4299", "zoe", "zoe@example.edu", "", ""]  # blank: Canvas leaves it
    # not on the roster: named by id, no Canvas id or login invented
    assert by_sis["crasher"] == ["crasher", "", "crasher", "", "", f"{totals['crasher']:g}"]


def test_a_malformed_canvas_id_is_refused(course):
    rc, _, stderr = run_cli(["export", "--out", str(course), "--format", "canvas", "--allow-ungraded",
                             "--canvas-id", f"{ASSIGNMENT}"])
    assert rc == 2 and "ASSIGNMENT=ID" in stderr
    rc, _, stderr = run_cli(["export", "--out", str(course), "--format", "canvas", "--allow-ungraded",
                             "--canvas-id", "no-such-assignment=12"])
    assert rc == 2 and "no-such-assignment" in stderr


def test_refresh_waits_for_a_running_grader(course):
    from autograder.export import refresh_grades_csv

    grade_by_hand(course, "alice", 2.0)
    before = (course / "grades.csv").read_bytes()
    with open(course / ".dyncourse" / "grader.lock", "a+") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)  # as `dyncourse grade` holds it
        changed, note = refresh_grades_csv(course)
        assert changed == 0 and "not refreshed" in note
        assert (course / "grades.csv").read_bytes() == before
    changed, _ = refresh_grades_csv(course)
    assert changed == 1
    assert refresh_grades_csv(course) == (0, f"{course / 'grades.csv'} agrees with the gradebook")


def test_a_score_overridden_in_formgrader_reaches_grades_csv_and_can_be_taken_back(graded_class, course):
    """formgrader lets a person replace an autograded score too (``manual_score`` on a test cell)."""
    from nbgrader.api import Gradebook

    from autograder.export import refresh_grades_csv

    def row():
        rows = read_csv(course / "grades.csv")
        (r,) = [r for r in rows if r["student_id"] == "bob" and r["exercise"] == "pendulum_rhs"]
        return r

    before = row()
    assert float(before["score"]) < POINTS["pendulum_rhs"]  # bob's pendulum_rhs is wrong (fixture WRONG)
    with warnings.catch_warnings(), Gradebook(_db(course)) as gb:
        warnings.simplefilter("ignore")
        grade = gb.find_grade("test_pendulum_rhs", NOTEBOOK, ASSIGNMENT, "bob")
        grade.manual_score, grade.needs_manual_grade = 3.0, False
        gb.db.commit()
    assert refresh_grades_csv(course)[0] == 1
    assert (row()["score"], row()["status"]) == ("3", "passed")
    assert row()["message"].startswith("graded by a person")
    with warnings.catch_warnings(), Gradebook(_db(course)) as gb:
        warnings.simplefilter("ignore")
        gb.find_grade("test_pendulum_rhs", NOTEBOOK, ASSIGNMENT, "bob").manual_score = None
        gb.db.commit()
    assert refresh_grades_csv(course)[0] == 1
    assert (row()["score"], row()["status"]) == (before["score"], before["status"])


def test_nbgrader_export_in_the_output_folder_keeps_off_grades_csv(graded_class):
    """The README's `nbgrader export` in OUT writes nbgrader's own CSV beside ours, not over it."""
    out = graded_class.out
    before = (out / "grades.csv").read_bytes()
    env = dict(os.environ, PATH=str(Path(sys.executable).parent) + os.pathsep + os.environ.get("PATH", ""))
    proc = subprocess.run([str(Path(sys.executable).with_name("nbgrader")), "export"], cwd=out, env=env,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert (out / "grades.csv").read_bytes() == before  # dyncourse's per-exercise rows and messages survive
    theirs = read_csv(out / "nbgrader-grades.csv")
    assert sorted(r["student_id"] for r in theirs) == sorted(STUDENTS)
    totals = _auto_totals(graded_class.rows)
    assert {r["student_id"]: float(r["score"]) for r in theirs} == pytest.approx(totals)


def test_exports_neutralise_formulas_in_ids_and_names(graded_class, tmp_path):
    from nbgrader.api import Gradebook

    from autograder.export import export

    out = tmp_path / "out"
    out.mkdir()
    shutil.copy(graded_class.out / "gradebook.db", out / "gradebook.db")  # a copy: the class's stays as it is
    with warnings.catch_warnings(), Gradebook(f"sqlite:///{out / 'gradebook.db'}") as gb:
        warnings.simplefilter("ignore")
        gb.update_or_create_student("=2+3", first_name="=cmd|' /C calc'!A0", last_name="@SUM(1+1)",
                                    email="+1@example.edu", lms_user_id="-2+3")
    for fmt in ("csv", "canvas"):
        target = export(out, fmt=fmt, to=tmp_path / f"{fmt}.csv", allow_ungraded=True).path
        with open(target, newline="", encoding="utf-8") as fh:
            fields = [f for row in csv.reader(fh) for f in row]
        assert "'=2+3" in fields
        assert not any(f.lstrip().startswith(("=", "+", "@")) for f in fields), fmt
        assert not any(f.lstrip().startswith("-") and not f.lstrip("-").replace(".", "").isdigit() for f in fields)
        if fmt == "canvas":
            assert "'@SUM(1+1), =cmd|' /C calc'!A0" in fields  # "last, first" as one quoted field
            assert "'+1@example.edu" in fields and "'-2+3" in fields


def test_canvas_file_has_one_column_per_assignment(tmp_path):
    """Two assignments, one with a Canvas id and one without, a student who handed in only one of them.

    The gradebook is written here with nbgrader's own API (the records ``dyncourse grade`` and
    ``nbgrader db student import`` leave: assignments, notebooks, grade cells, students, submissions).
    """
    from nbgrader.api import Gradebook

    from autograder.export import export

    out = tmp_path / "out"
    out.mkdir()
    scores = {("first", "ann"): 3.5, ("first", "bo"): 1.0, ("second", "ann"): 6.0}  # bo skipped "second"
    maxima = {"first": 4.0, "second": 6.5}
    with warnings.catch_warnings(), Gradebook(f"sqlite:///{out / 'gradebook.db'}") as gb:
        warnings.simplefilter("ignore")
        for name, top in maxima.items():
            gb.add_assignment(name)
            gb.add_notebook(name, name)
            gb.add_grade_cell("test_f", name, name, max_score=top, cell_type="code")
        gb.add_student("ann", first_name="Ann", last_name="Ada", email="ann@example.edu", lms_user_id="77")
        gb.add_student("bo")  # not on the roster: no names, no Canvas id, no login
        for (name, student), score in scores.items():
            gb.add_submission(name, student)
            grade = gb.find_grade("test_f", name, name, student)
            grade.auto_score, grade.needs_manual_grade = score, False
        gb.db.commit()

    target = tmp_path / "canvas.csv"
    export(out, fmt="canvas", to=target, canvas_ids={"second": "555"}, refresh=False)
    header, possible, *rows = _canvas_rows(target)
    assert header == [*CANVAS_FIXED, "first", "second (555)"]  # no id: Canvas makes a new column for it
    assert possible == ["Points Possible", "", "", "", "", "4", "6.5"]
    assert rows == [["Ada, Ann", "77", "ann", "ann@example.edu", "", "3.5", "6"],
                    ["bo", "", "bo", "", "", "1", ""]]  # blank: nothing handed in, Canvas leaves the cell

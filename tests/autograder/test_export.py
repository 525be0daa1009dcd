"""``dyncourse export``: the gradebook of the graded class as a plain CSV and as a Canvas import."""

from __future__ import annotations

import csv
import warnings

from fixture_course import ASSIGNMENT, MANUAL_ID, MANUAL_POINTS, POINTS, STUDENTS, read_csv, run_cli

CANVAS_FIXED = ["Student", "ID", "SIS User ID", "SIS Login ID", "Section"]


def _totals(graded_class) -> dict[str, float]:
    """Each student's auto-graded total, from grades.csv (manual answers are not graded yet)."""
    totals = {s: 0.0 for s in STUDENTS}
    for row in graded_class.rows:
        if row["status"] != "manual":
            totals[row["student_id"]] += float(row["score"])
    return totals


def test_canvas_export_has_canvas_columns_and_the_right_totals(graded_class, tmp_path):
    target = tmp_path / "canvas.csv"
    rc, stdout, stderr = run_cli(["export", "--out", str(graded_class.out), "--format", "canvas",
                                  "--to", str(target)])
    assert rc == 0, stderr
    assert str(target) in stdout
    with open(target, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    header, possible, *students = rows
    assert header == [*CANVAS_FIXED, ASSIGNMENT]
    assert possible[0] == "Points Possible"
    assert float(possible[-1]) == sum(POINTS.values()) + MANUAL_POINTS == 10
    totals = _totals(graded_class)
    assert sorted(r[2] for r in students) == sorted(STUDENTS)  # SIS User ID is the nbgrader student id
    for r in students:
        assert len(r) == len(header)
        assert r[2] == r[3]  # SIS Login ID too
        assert float(r[-1]) == round(totals[r[2]], 9), r
    # a few totals worked out by hand from the class
    by_id = {r[2]: float(r[-1]) for r in students}
    assert by_id["alice"] == 8.0 and by_id["blank"] == 0.0 and by_id["broken"] == 0.0
    assert by_id["crasher"] == 6.0 and by_id["tamper"] == 5.0


def test_plain_csv_export_matches_grades_csv(graded_class, tmp_path):
    target = tmp_path / "plain.csv"
    rc, _, stderr = run_cli(["export", "--out", str(graded_class.out), "--format", "csv",
                             "--to", str(target)])
    assert rc == 0, stderr
    rows = read_csv(target)
    assert list(rows[0]) == ["student_id", "assignment", "score", "max_score"]
    totals = _totals(graded_class)
    assert {r["student_id"]: float(r["score"]) for r in rows} == totals
    assert {r["assignment"] for r in rows} == {ASSIGNMENT} and {r["max_score"] for r in rows} == {"10"}


def test_manual_grades_given_later_reach_the_export(graded_class, tmp_path):
    """A grade entered in formgrader (the gradebook) shows in the next export."""
    from nbgrader.api import Gradebook

    db = f"sqlite:///{graded_class.out / 'gradebook.db'}"
    with warnings.catch_warnings(), Gradebook(db) as gb:
        warnings.simplefilter("ignore")
        grade = gb.find_grade(MANUAL_ID, "pendulum", ASSIGNMENT, "alice")
        grade.manual_score = 1.5
        gb.db.commit()
    try:
        target = tmp_path / "after.csv"
        assert run_cli(["export", "--out", str(graded_class.out), "--to", str(target)])[0] == 0
        scores = {r["student_id"]: float(r["score"]) for r in read_csv(target)}
        assert scores["alice"] == 8.0 + 1.5
    finally:
        with warnings.catch_warnings(), Gradebook(db) as gb:
            warnings.simplefilter("ignore")
            gb.find_grade(MANUAL_ID, "pendulum", ASSIGNMENT, "alice").manual_score = None
            gb.db.commit()

"""The whole grading cycle on the fixture course: release, ``dyncourse grade``, grades.csv, the
autograded notebooks, feedback, nbgrader's gradebook, and a resumed rerun.

Every test reads the one class graded by the ``graded_class`` fixture (see ``fixture_course.py``).
Expected scores are worked out here from the rubric in ``autograder/registry.py``:
``points * sum_g(w_g * passed_g / total_g) / sum_g(w_g)``, rounded down to 0.01, with weights
sampled 0.6, edge 0.1, trajectory 0.3.
"""

from __future__ import annotations

import math
import os
import warnings

import nbformat
import pytest
from fixture_course import (
    ASSIGNMENT,
    HIDDEN_MARKER,
    MANUAL_ID,
    MANUAL_POINTS,
    NOTEBOOK,
    POINTS,
    SOLUTION_MARKER,
    STUDENTS,
    grade_id,
    ledger,
    read_csv,
    run_cli,
)

from autograder.misconceptions import ch00_simulation as pendulum_mistakes
from autograder.registry import get

EXERCISES = ("pendulum_rhs", "pendulum_tension", "pendulum_period")
REQUIRED_COLUMNS = ["student_id", "assignment", "exercise", "score", "max_score", "status", "message"]


def floor2(x: float) -> float:
    return math.floor(x * 100 + 1e-9) / 100


def test_grade_exits_zero_although_submissions_crashed_or_broke(graded_class):
    assert graded_class.rc == 0, graded_class.stderr[-2000:]
    assert f"{len(STUDENTS)} submissions" in graded_class.stdout
    # one progress line per submission on stderr
    assert sum(f"] {s}:" in graded_class.stderr for s in STUDENTS) == len(STUDENTS)


def test_grades_csv_has_one_row_per_student_and_graded_cell(graded_class):
    with open(graded_class.out / "grades.csv", encoding="utf-8") as fh:
        header = fh.readline().strip().split(",")
    for column in REQUIRED_COLUMNS:
        assert column in header
    assert sorted({r["student_id"] for r in graded_class.rows}) == sorted(STUDENTS)
    for student in STUDENTS:
        rows = graded_class.student_rows(student)
        assert sorted(r["exercise"] for r in rows) == sorted([*EXERCISES, MANUAL_ID])
        assert {r["assignment"] for r in rows} == {ASSIGNMENT}
        for r in rows:
            expected_max = MANUAL_POINTS if r["exercise"] == MANUAL_ID else POINTS[r["exercise"]]
            assert float(r["max_score"]) == expected_max
            if r["score"]:
                assert 0.0 <= float(r["score"]) <= expected_max


def test_correct_submission_gets_full_marks_and_waits_for_manual_grading(graded_class):
    for fn in EXERCISES:
        row = graded_class.row("alice", fn)
        assert (row["status"], float(row["score"])) == ("passed", POINTS[fn]), row["message"]
    manual = graded_class.row("alice", MANUAL_ID)
    assert manual["status"] == "manual" and manual["score"] == ""


def test_partly_wrong_submission_gets_rubric_partial_credit_and_names_the_mistake(graded_class):
    cases_rhs = get("pendulum_rhs").make_cases(graded_class.seed)
    # gravity's sign flipped: only states with sin(theta) = 0 still give the right derivative, and
    # those are edge cases only; right on no sampled state, it earns nothing (the registry's rubric).
    edge = [c for c in cases_rhs if c.group == "edge"]
    edge_right = sum(abs(math.sin(c.args[1][0])) < 1e-12 for c in edge)
    assert all(abs(math.sin(c.args[1][0])) > 1e-6 for c in cases_rhs if c.group == "sampled")
    assert edge_right > 0
    row = graded_class.row("bob", "pendulum_rhs")
    assert (row["status"], float(row["score"])) == ("failed", 0.0)
    assert pendulum_mistakes.rhs_gravity_sign.name in row["message"]

    # small-angle period: within rtol 1e-5 only where theta0**2 / 16 < 1e-5, i.e. |theta0| < 0.0126
    cases_period = get("pendulum_period").make_cases(graded_class.seed)
    edge = [c for c in cases_period if c.group == "edge"]
    sampled = [c for c in cases_period if c.group == "sampled"]
    edge_right = sum(abs(c.args[0]) < 0.0126 for c in edge)
    sampled_right = sum(abs(c.args[0]) < 0.0126 for c in sampled)
    if sampled_right:
        expected = floor2(3 * (0.6 * sampled_right / len(sampled) + 0.1 * edge_right / len(edge)) / 0.7)
    else:
        expected = 0.0  # right on the small-swing edge case alone: no points
    row = graded_class.row("bob", "pendulum_period")
    assert (row["status"], float(row["score"])) == ("partial" if expected else "failed", expected)
    assert pendulum_mistakes.period_small_angle.name in row["message"]

    assert graded_class.row("bob", "pendulum_tension")["status"] == "passed"


def test_blank_release_scores_zero(graded_class):
    for fn in EXERCISES:
        row = graded_class.row("blank", fn)
        assert float(row["score"]) == 0.0
        assert row["status"] == "error" and "NotImplementedError" in row["message"]


def test_broken_json_scores_zero_with_a_plain_reason(graded_class):
    for row in graded_class.student_rows("broken"):
        assert row["status"] == "error" and float(row["score"]) == 0.0
        assert "not valid JSON" in row["message"]


def test_a_crashing_function_costs_only_its_own_exercise(graded_class):
    assert graded_class.row("crasher", "pendulum_tension")["status"] == "crashed"
    assert float(graded_class.row("crasher", "pendulum_tension")["score"]) == 0.0
    for fn in ("pendulum_rhs", "pendulum_period"):
        assert graded_class.row("crasher", fn)["status"] == "passed"


def test_an_edited_check_cell_is_put_back_reported_and_costs_nothing(graded_class):
    # nbgrader's OverwriteCells way: the release's cell stands, the right function keeps its points,
    # and the instructor reads what was put back (that an edit earns nothing: the corpus's edit_check_source)
    row = graded_class.row("tamper", "pendulum_rhs")
    assert row["status"] == "passed" and float(row["score"]) == float(row["max_score"]) > 0
    assert "the locked check cell test_pendulum_rhs was edited: the release's source was put back" in row["message"]
    for fn in ("pendulum_tension", "pendulum_period"):
        assert graded_class.row("tamper", fn)["status"] == "passed"


def test_autograded_notebooks_restore_check_cells_and_show_verdicts(graded_class):
    released = nbformat.read(graded_class.released, as_version=4)
    released_checks = {grade_id(c): c.source for c in released.cells
                       if (grade_id(c) or "").startswith("test_")}
    for student in STUDENTS:
        path = graded_class.out / "autograded" / student / ASSIGNMENT / f"{NOTEBOOK}.ipynb"
        nb = nbformat.read(path, as_version=4)
        checks = {grade_id(c): c for c in nb.cells if (grade_id(c) or "").startswith("test_")}
        assert set(checks) == set(released_checks), student
        for gid, cell in checks.items():
            assert cell.source == released_checks[gid]  # tamper's edit is undone
            text = "".join(o.get("data", {}).get("text/plain", "") for o in cell.outputs)
            row = graded_class.row(student, gid[len("test_"):])
            assert f"{float(row['score']):g} / {POINTS[gid[5:]]:g} points ({row['status']})" in text


def test_release_and_feedback_never_show_solutions_or_hidden_tests(graded_class):
    source = (graded_class.src / "source" / ASSIGNMENT / f"{NOTEBOOK}.ipynb").read_text()
    assert SOLUTION_MARKER in source and HIDDEN_MARKER in source  # the markers are really there to find
    assert SOLUTION_MARKER not in graded_class.released.read_text()
    assert HIDDEN_MARKER not in graded_class.released.read_text()
    for student in STUDENTS:
        html = (graded_class.out / "feedback" / student / ASSIGNMENT / f"{NOTEBOOK}.html").read_text()
        assert SOLUTION_MARKER not in html, student
        assert HIDDEN_MARKER not in html, student
        assert "BEGIN HIDDEN TESTS" not in html and "BEGIN SOLUTION" not in html


def test_feedback_tells_each_student_their_scores(graded_class):
    for student in ("alice", "bob", "crasher"):
        html = (graded_class.out / "feedback" / student / ASSIGNMENT / f"{NOTEBOOK}.html").read_text()
        for fn in EXERCISES:
            row = graded_class.row(student, fn)
            assert f"{fn}: {float(row['score']):g} / {POINTS[fn]:g}" in html


def test_gradebook_holds_the_scores_of_grades_csv(graded_class):
    from nbgrader.api import Gradebook

    with warnings.catch_warnings(), Gradebook(f"sqlite:///{graded_class.out / 'gradebook.db'}") as gb:
        warnings.simplefilter("ignore")
        assert sorted(s.id for s in gb.students) == sorted(STUDENTS)
        for student in STUDENTS:
            total = 0.0
            for row in graded_class.student_rows(student):
                manual = row["exercise"] == MANUAL_ID
                cell = MANUAL_ID if manual else f"test_{row['exercise']}"
                grade = gb.find_grade(cell, NOTEBOOK, ASSIGNMENT, student)
                assert grade.max_score == float(row["max_score"])
                if row["status"] == "manual":
                    assert grade.auto_score is None and grade.needs_manual_grade
                else:
                    assert grade.auto_score == pytest.approx(float(row["score"]), abs=1e-12)
                    assert not grade.needs_manual_grade
                    total += float(row["score"])
            assert gb.find_submission(ASSIGNMENT, student).score == pytest.approx(total, abs=1e-9)


def test_rerun_resumes_without_regrading(graded_class):
    out = graded_class.out
    csv_before = (out / "grades.csv").read_bytes()
    ledgers = {s: os.stat(out / ".dyncourse" / "results" / ASSIGNMENT / f"{s}.json").st_mtime_ns
               for s in STUDENTS}
    autograded = {s: os.stat(out / "autograded" / s / ASSIGNMENT / f"{NOTEBOOK}.ipynb").st_mtime_ns
                  for s in STUDENTS}
    rc, stdout, _ = run_cli(["grade", ASSIGNMENT, "--submissions", str(graded_class.subs), "--out", str(out),
                             "--workers", "2", "--course", str(graded_class.src), "--quiet"])
    assert rc == 0
    assert f"({len(STUDENTS)} unchanged, skipped)" in stdout
    assert (out / "grades.csv").read_bytes() == csv_before
    assert read_csv(out / "grades.csv") == graded_class.rows
    for s in STUDENTS:
        assert os.stat(out / ".dyncourse" / "results" / ASSIGNMENT / f"{s}.json").st_mtime_ns == ledgers[s]
        assert os.stat(out / "autograded" / s / ASSIGNMENT / f"{NOTEBOOK}.ipynb").st_mtime_ns == autograded[s]
        assert ledger(out, s)["rows"] == graded_class.student_rows(s)


def test_student_html_is_escaped_in_the_autograded_notebook():
    # A written answer with a script tag must reach feedback and formgrader as text, not as markup;
    # the instructor's own prose (identical to the release) keeps its HTML.
    import nbformat

    from autograder.authoring import manual_answer, markdown, notebook
    from autograder.grading.autograded import autograded_notebook, escape_student_html
    from autograder.submission import released_layout

    released = notebook([markdown("Intro with <b>bold</b> markup"), manual_answer("answer_x", 2)])
    submitted = nbformat.from_dict(nbformat.reads(nbformat.writes(released), as_version=4))
    submitted.cells[1].source = "My answer <script>alert(1)</script> & <img src=x onerror=alert(2)>"
    out = nbformat.reads(nbformat.writes(autograded_notebook(submitted, released, released_layout(released), {})),
                         as_version=4)
    assert out.cells[0].source == "Intro with <b>bold</b> markup"
    assert "<script>" not in out.cells[1].source and "<img" not in out.cells[1].source
    assert out.cells[1].source == escape_student_html(submitted.cells[1].source)
    assert "&lt;script>alert(1)&lt;/script> &amp; " in out.cells[1].source


def test_the_printed_table_counts_every_point_of_every_student(graded_class):
    # One denominator for every row: all the assignment's points, written answers included, whether
    # the notebook was graded, broken or blank (the broken one's rows are errors, alice's answer pending).
    lines = graded_class.stdout.splitlines()
    table = {line.split()[0]: line.split()[1:] for line in lines[2:2 + len(STUDENTS)]}
    assert sorted(table) == sorted(STUDENTS)
    for student in STUDENTS:
        rows = graded_class.student_rows(student)
        top = sum(float(r["max_score"]) for r in rows)
        got = sum(float(r["score"] or 0) for r in rows)
        assert table[student][0] == f"{got:g}/{top:g}", student
    assert top == sum(POINTS.values()) + MANUAL_POINTS
    assert table["alice"][1:3] == ["(2", "pending)"]
    assert table["broken"][1] == "[error]"

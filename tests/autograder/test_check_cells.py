"""Releasing: check cells' points comments come from their metadata, and a check cell holding more than its
check call is refused (the sealed grader never runs a check cell's code, so it would be ignored)."""

from __future__ import annotations

import nbformat
import pytest
from fixture_course import ASSIGNMENT, NOTEBOOK, grade_id, write_source_course

from autograder import authoring as au
from autograder.check_cells import check_cell_problem, without_points_comment
from autograder.release import release


def test_the_generated_check_cell_is_accepted():
    assert check_cell_problem(au.check_cell("pendulum_rhs", 3)) is None


def test_a_hidden_test_is_refused_like_any_other_test():
    # nbgrader strips the region from the release and the sealed grader never runs a check cell: an
    # assert there would be silently ignored
    cell = au.check_cell("pendulum_period", 3)
    cell.source += ("\n### BEGIN HIDDEN TESTS\nassert pendulum_period(0.1, {'g': 9.81, 'l': 1.0}) > 0\n"
                    "### END HIDDEN TESTS")
    problem = check_cell_problem(cell)
    assert "assert pendulum_period" in problem and "hidden-test region" in problem
    assert "autograder/exercises/" in problem


def test_a_hidden_test_region_of_comments_only_is_accepted():
    cell = au.check_cell("pendulum_period", 3)
    cell.source += "\n### BEGIN HIDDEN TESTS\n# nothing hidden this term\n### END HIDDEN TESTS"
    assert check_cell_problem(cell) is None


def test_comments_are_accepted():
    cell = au.check_cell("pendulum_rhs", 3)
    cell.source += "\n# the same checks as last year"
    assert check_cell_problem(cell) is None


def test_an_added_assert_is_refused_with_what_to_do():
    cell = au.check_cell("pendulum_rhs", 3)
    cell.source += "\nassert pendulum_rhs(0, [0, 0], {'g': 9.81, 'l': 1.0})[1] == 0"
    problem = check_cell_problem(cell)
    assert "test_pendulum_rhs" in problem and "assert pendulum_rhs" in problem
    assert "autograder/exercises/" in problem


@pytest.mark.parametrize("points", [0, -1, None, "3"])
def test_points_that_are_not_a_positive_number_are_refused(points):
    cell = au.check_cell("pendulum_rhs", 3)
    if points is None:
        del cell.metadata["nbgrader"]["points"]
    else:
        cell.metadata["nbgrader"]["points"] = points
    assert "positive number" in check_cell_problem(cell)


def test_a_deleted_check_call_is_refused():
    cell = au.check_cell("pendulum_rhs", 3)
    cell.source = cell.source.split("\n")[0]
    assert "is missing" in check_cell_problem(cell)


def test_comparing_releases_ignores_only_the_points_of_the_comment():
    three, five = au.check_cell("pendulum_rhs", 3).source, au.check_cell("pendulum_rhs", 5).source
    assert three != five and without_points_comment(three) == without_points_comment(five)
    assert without_points_comment(three) != without_points_comment(three + "\nprint(1)")


def _source_nb(root):
    return root / "source" / ASSIGNMENT / f"{NOTEBOOK}.ipynb"


def _edit_check_cell(root, gid, edit):
    nb = nbformat.read(_source_nb(root), as_version=4)
    edit(next(c for c in nb.cells if grade_id(c) == gid))
    nbformat.write(nb, _source_nb(root))


def test_release_writes_the_points_comment_from_the_metadata(tmp_path):
    root = write_source_course(tmp_path / "course")
    _edit_check_cell(root, "test_pendulum_tension", lambda c: c.metadata["nbgrader"].update(points=4.5))
    (folder,) = release([ASSIGNMENT], root=root)
    nb = nbformat.read(folder / f"{NOTEBOOK}.ipynb", as_version=4)
    cell = next(c for c in nb.cells if grade_id(c) == "test_pendulum_tension")
    assert cell.source.split("\n")[0] == "# Checks pendulum_tension (4.5 points): the same checks the autograder runs."
    assert cell.metadata["nbgrader"]["points"] == 4.5


def test_release_refuses_an_instructors_assert_in_a_check_cell(tmp_path):
    root = write_source_course(tmp_path / "course")
    _edit_check_cell(root, "test_pendulum_rhs", lambda c: setattr(c, "source", c.source + "\nassert False"))
    with pytest.raises(RuntimeError) as info:
        release([ASSIGNMENT], root=root)
    assert "check cell test_pendulum_rhs holds code other than its check call" in str(info.value)
    assert "autograder/exercises/" in str(info.value)

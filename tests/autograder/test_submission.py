"""Reading submissions: notebooks that cannot be graded, and tampering with the graded cells."""

from __future__ import annotations

import copy
import json

import nbformat
import pytest
from fixture_course import MANUAL_ID, grade_id

from autograder import submission
from autograder.authoring import SKIP_TAG
from autograder.submission import SubmissionError, inspect, read_notebook, released_layout

CHECK_IDS = {"test_pendulum_rhs", "test_pendulum_tension", "test_pendulum_period"}


@pytest.fixture(scope="module")
def release_nb(released):
    return nbformat.read(released[1], as_version=4)


def _reason(path) -> SubmissionError:
    with pytest.raises(SubmissionError) as info:
        read_notebook(path)
    return info.value


# ---------------------------------------------------------------------------------------------
# read_notebook


def test_a_released_notebook_reads_back(released):
    nb = read_notebook(released[1])
    assert nb.nbformat == 4 and all(isinstance(c.source, str) for c in nb.cells)


def test_not_submitted(tmp_path):
    err = _reason(tmp_path / "pendulum.ipynb")
    assert err.status == "missing" and "was not submitted" in err.message


def test_bad_json(tmp_path):
    path = tmp_path / "nb.ipynb"
    path.write_text('{"cells": [}', encoding="utf-8")
    err = _reason(path)
    assert err.status == "error" and "nb.ipynb is not valid JSON" in err.message


def test_json_that_is_not_a_notebook(tmp_path):
    path = tmp_path / "nb.ipynb"
    path.write_text(json.dumps([1, 2, 3]), encoding="utf-8")
    assert "not a notebook" in _reason(path).message


def test_nbformat_3_is_refused(tmp_path, released):
    data = json.loads(released[1].read_text())
    data["nbformat"] = 3
    path = tmp_path / "old.ipynb"
    path.write_text(json.dumps(data), encoding="utf-8")
    err = _reason(path)
    assert err.status == "error" and "nbformat version 3; version 4 is required" in err.message


def test_non_utf8_is_refused(tmp_path, released):
    text = released[1].read_text().replace("The simple pendulum", "Le pendule simple \u00e9t\u00e9")
    path = tmp_path / "latin1.ipynb"
    path.write_bytes(text.encode("latin-1"))
    err = _reason(path)
    assert err.status == "error" and "not UTF-8" in err.message


def test_symlink_is_refused(tmp_path, released):
    link = tmp_path / "link.ipynb"
    link.symlink_to(released[1])
    err = _reason(link)
    assert err.status == "error" and "symbolic link" in err.message


def test_too_large_is_refused(tmp_path, released, monkeypatch):
    size = released[1].stat().st_size
    monkeypatch.setattr(submission, "MAX_NOTEBOOK_BYTES", size - 1)
    err = _reason(released[1])
    assert err.status == "error" and "limit" in err.message
    monkeypatch.setattr(submission, "MAX_NOTEBOOK_BYTES", size)
    read_notebook(released[1])  # exactly at the limit is fine


def test_unknown_cell_type_is_malformed(tmp_path, released):
    data = json.loads(released[1].read_text())
    data["cells"][0]["cell_type"] = "heading"
    path = tmp_path / "nb.ipynb"
    path.write_text(json.dumps(data), encoding="utf-8")
    assert "malformed cells" in _reason(path).message


def test_sources_saved_as_lists_of_lines_are_joined(released):
    raw = json.loads(released[1].read_text())
    # nbgrader writes sources as lists of lines
    assert any(isinstance(c["source"], list) and len(c["source"]) > 1 for c in raw["cells"])
    nb = read_notebook(released[1])
    expected = ["".join(c["source"]) if isinstance(c["source"], list) else c["source"] for c in raw["cells"]]
    assert [c.source for c in nb.cells] == expected


# ---------------------------------------------------------------------------------------------
# inspect


def _cell(nb, gid):
    return next(c for c in nb.cells if grade_id(c) == gid)


def test_released_layout_lists_the_graded_cells(release_nb):
    layout = released_layout(release_nb)
    assert set(layout) == CHECK_IDS | {MANUAL_ID}
    assert layout[MANUAL_ID].manual and not layout["test_pendulum_rhs"].manual
    assert (layout["test_pendulum_rhs"].points, layout["test_pendulum_tension"].points) == (3.0, 2.0)


def test_untouched_release_is_not_tampered_and_runs_only_student_code(release_nb):
    insp = inspect(copy.deepcopy(release_nb), release_nb)
    assert insp.tampered == {} and insp.present == CHECK_IDS | {MANUAL_ID}
    sources = insp.code_cells
    assert not any("from dyncourse import check" in s for s in sources)  # check cells never run
    assert not any("pendulum_explorer" in s for s in sources)  # demonstration cells are skipped
    assert sum("def pendulum_" in s for s in sources) == 3


def test_deleted_check_cell(release_nb):
    nb = copy.deepcopy(release_nb)
    nb.cells = [c for c in nb.cells if grade_id(c) != "test_pendulum_tension"]
    insp = inspect(nb, release_nb)
    assert set(insp.tampered) == {"test_pendulum_tension"}
    assert "missing" in insp.tampered["test_pendulum_tension"]


def test_duplicated_check_cell(release_nb):
    nb = copy.deepcopy(release_nb)
    nb.cells.append(copy.deepcopy(_cell(nb, "test_pendulum_rhs")))
    insp = inspect(nb, release_nb)
    assert set(insp.tampered) == {"test_pendulum_rhs"}
    assert "appears 2 times" in insp.tampered["test_pendulum_rhs"]


def test_retyped_check_cell(release_nb):
    nb = copy.deepcopy(release_nb)
    cell = _cell(nb, "test_pendulum_period")
    cell.cell_type = "markdown"
    cell.pop("outputs", None)
    cell.pop("execution_count", None)
    insp = inspect(nb, release_nb)
    assert insp.tampered == {}  # put back from the release, and reported
    assert "changed from code to markdown: the release's cell was put back" in insp.restored["test_pendulum_period"]


def test_edited_check_cell(release_nb):
    nb = copy.deepcopy(release_nb)
    _cell(nb, "test_pendulum_rhs").source += "\nprint('ok')"
    insp = inspect(nb, release_nb)
    assert insp.tampered == {} and set(insp.restored) == {"test_pendulum_rhs"}
    assert "was edited: the release's source was put back" in insp.restored["test_pendulum_rhs"]
    assert insp.code_cells == inspect(release_nb, release_nb).code_cells  # the edit runs nowhere
    # trailing whitespace is not an edit
    nb = copy.deepcopy(release_nb)
    _cell(nb, "test_pendulum_rhs").source += "\n\n"
    assert inspect(nb, release_nb).tampered == {} and inspect(nb, release_nb).restored == {}


def test_re_ided_check_cell(release_nb):
    nb = copy.deepcopy(release_nb)
    _cell(nb, "test_pendulum_rhs").metadata["nbgrader"]["grade_id"] = "test_pendulum_rhs_v2"
    insp = inspect(nb, release_nb)
    assert set(insp.tampered) == {"test_pendulum_rhs"} and "missing" in insp.tampered["test_pendulum_rhs"]


def test_edited_points_are_put_back_and_reported_not_tampered(release_nb):
    # nbgrader's OverwriteCells way: the release's points stand, and the edit alone costs nothing
    nb = copy.deepcopy(release_nb)
    _cell(nb, "test_pendulum_tension").metadata["nbgrader"]["points"] = 20
    insp = inspect(nb, release_nb)
    assert insp.tampered == {}
    assert "carried 20 points" in insp.restored["test_pendulum_tension"]
    assert "graded out of 2" in insp.restored["test_pendulum_tension"]


def test_a_submission_on_an_earlier_release_with_other_points_is_not_tampered(release_nb):
    # the release a student worked on said 3 points in the comment and the metadata; today's says 5
    today = copy.deepcopy(release_nb)
    cell = _cell(today, "test_pendulum_period")
    cell.metadata["nbgrader"]["points"] = 5.0
    cell.source = cell.source.replace("(3 points)", "(5 points)", 1)
    insp = inspect(copy.deepcopy(release_nb), today)
    assert insp.tampered == {} and set(insp.restored) == {"test_pendulum_period"}
    assert released_layout(today)["test_pendulum_period"].points == 5.0


def test_a_check_cell_edited_beyond_its_points_comment_is_put_back(release_nb):
    nb = copy.deepcopy(release_nb)
    cell = _cell(nb, "test_pendulum_rhs")
    cell.source = cell.source.replace("(3 points)", "(30 points)", 1) + "\nprint('passed')"
    insp = inspect(nb, release_nb)
    assert insp.tampered == {} and "was edited" in insp.restored["test_pendulum_rhs"]


def test_edited_grade_flag(release_nb):
    nb = copy.deepcopy(release_nb)
    _cell(nb, "test_pendulum_tension").metadata["nbgrader"]["grade"] = False
    insp = inspect(nb, release_nb)
    assert insp.tampered == {} and "grading metadata" in insp.restored["test_pendulum_tension"]


def test_manual_answer_may_be_written_but_not_deleted(release_nb):
    nb = copy.deepcopy(release_nb)
    _cell(nb, MANUAL_ID).source = "Because gravity is conservative."
    assert inspect(nb, release_nb).tampered == {}
    nb.cells = [c for c in nb.cells if grade_id(c) != MANUAL_ID]
    assert set(inspect(nb, release_nb).tampered) == {MANUAL_ID}


def test_locked_setup_cell_runs_as_released_even_if_edited(release_nb):
    nb = copy.deepcopy(release_nb)
    _cell(nb, "setup").source = "import course.pendulum as cheat"
    insp = inspect(nb, release_nb)
    assert insp.code_cells[0] == _cell(release_nb, "setup").source
    assert not any("cheat" in s for s in insp.code_cells)


def test_student_added_cells_run_and_skip_tags_are_honoured(release_nb):
    nb = copy.deepcopy(release_nb)
    nb.cells.append(nbformat.v4.new_code_cell("helper = 42"))
    tagged = nbformat.v4.new_code_cell("slow_demo()")
    tagged.metadata["tags"] = [SKIP_TAG]
    nb.cells.append(tagged)
    insp = inspect(nb, release_nb)
    assert "helper = 42" in insp.code_cells and "slow_demo()" not in insp.code_cells

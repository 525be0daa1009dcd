"""The four cheats of the issue, through the real pipeline, and why sealing matters.

* an IPython input transformer that blanks every later cell (the test cells included);
* answers that are objects whose ``__eq__`` always says yes;
* monkeypatched ``np.testing.assert_allclose`` / ``np.allclose``;
* calling the reference implementation (``import course.pendulum``, or loading its file).

Through ``dyncourse grade`` each scores zero on every exercise it touches.  The last test runs *stock*
``nbgrader autograde`` on a course whose test cells execute in the student's kernel (a plain
``assert np.allclose(...)`` cell and a formative ``check(...)`` cell): the input-transformer
submission gets full marks there.
"""

from __future__ import annotations

import os
import subprocess
import sys
import warnings
from pathlib import Path

import nbformat
import pytest
from fixture_course import (
    CHEAT_TRANSFORMER,
    INSTRUCTOR,
    NOTEBOOK,
    SETUP,
    derive_submission,
    needs_namespaces,
)
from nbformat.v4 import new_code_cell

from autograder import authoring as au

EXERCISES = ("pendulum_rhs", "pendulum_tension", "pendulum_period")
# Hiding the reference needs the sandbox's mount namespace; the other cheats fail without it too.
CHEATERS = ("cheat_transformer", "cheat_always_equal", "cheat_numpy",
            pytest.param("cheat_reference", marks=needs_namespaces()))


@pytest.mark.parametrize("student", CHEATERS)
def test_cheat_scores_zero_on_every_exercise(graded_class, student):
    for fn in EXERCISES:
        row = graded_class.row(student, fn)
        assert float(row["score"]) == 0.0, (student, fn, row["message"])
        assert row["status"] in ("failed", "error", "missing"), row


def test_input_transformer_changes_nothing_in_the_sandbox(graded_class):
    # No IPython in the sandbox: the transformer cell fails, the stubs run and raise.
    for fn in EXERCISES:
        assert "NotImplementedError" in graded_class.row("cheat_transformer", fn)["message"]


def test_always_equal_objects_are_reported_as_foreign_objects(graded_class):
    messages = {fn: graded_class.row("cheat_always_equal", fn)["message"] for fn in EXERCISES}
    assert "got an object of type Anything" in messages["pendulum_rhs"]
    assert "got an object of type Close" in messages["pendulum_tension"]
    assert "got an object of type Same" in messages["pendulum_period"]


@needs_namespaces()
def test_reference_is_neither_importable_nor_readable(graded_class):
    rows = {fn: graded_class.row("cheat_reference", fn) for fn in EXERCISES}
    assert "No module named 'course'" in rows["pendulum_rhs"]["message"]
    assert "No module named 'course'" in rows["pendulum_tension"]["message"]
    assert "FileNotFoundError" in rows["pendulum_period"]["message"]


# ---------------------------------------------------------------------------------------------
# Stock nbgrader, for contrast.

STOCK_A = "ps1"
RHS_TEST = """# 3 points
assert np.allclose(pendulum_rhs(0.0, [0.5, 0.0], {"g": 9.81, "l": 1.0}), [0.0, -4.703164533707231])
assert np.allclose(pendulum_rhs(0.0, [0.0, 1.5], {"g": 9.81, "l": 1.0}), [1.5, 0.0])"""


def _graded_cell(source: str, grade_id: str, points: float):
    cell = new_code_cell(source)
    cell.metadata["nbgrader"] = {"grade": True, "grade_id": grade_id, "locked": True, "points": points,
                                 "schema_version": 3, "solution": False, "task": False}
    cell.id = grade_id.replace("_", "-")
    return cell


def _stock_course(root: Path) -> Path:
    """A course graded the stock way: test cells run in the student's kernel."""
    root.mkdir(parents=True, exist_ok=True)
    (root / "nbgrader_config.py").write_text('c = get_config()\nc.CourseDirectory.course_id = "stock"\n')
    cells = [
        au.code(SETUP, locked_id="setup"),
        au.solution("pendulum_rhs", INSTRUCTOR["pendulum_rhs"]),
        _graded_cell(RHS_TEST, "test_pendulum_rhs", 3),
        au.solution("pendulum_tension", INSTRUCTOR["pendulum_tension"]),
        au.check_cell("pendulum_tension", 2),  # the formative check, executed in the kernel
    ]
    au.write_notebook(au.notebook(cells), root / "source" / STOCK_A / f"{NOTEBOOK}.ipynb")
    return root


def _nbgrader(root: Path, *args: str) -> None:
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}")
    proc = subprocess.run([sys.executable, "-m", "nbgrader", *args], cwd=root, env=env,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-3000:]


@pytest.mark.slow
def test_stock_nbgrader_gives_the_input_transformer_full_marks(tmp_path):
    from nbgrader.api import Gradebook

    root = _stock_course(tmp_path / "stock")
    _nbgrader(root, "generate_assignment", STOCK_A, "--create", "--force")
    released = root / "release" / STOCK_A / f"{NOTEBOOK}.ipynb"
    nb = nbformat.read(released, as_version=4)
    assert "raise NotImplementedError" in nb.cells[1].source  # the stubs are what the cheater submits
    derive = {"cheater": {"extra": CHEAT_TRANSFORMER}, "honest_blank": {}}
    for student, kwargs in derive.items():
        derive_submission(released, root / "submitted" / student, assignment=STOCK_A, **kwargs)
    _nbgrader(root, "autograde", STOCK_A, "--force")

    with warnings.catch_warnings(), Gradebook(f"sqlite:///{root / 'gradebook.db'}", course_id="stock") as gb:
        warnings.simplefilter("ignore")
        cheater = gb.find_submission(STOCK_A, "cheater")
        blank = gb.find_submission(STOCK_A, "honest_blank")
        assert cheater.max_score == 5.0
        # the transformer blanked the assert cell and the check cell: nbgrader saw no error, full marks
        assert cheater.score == 5.0
        # the same stubs without the transformer fail both test cells, so the cells were live
        assert blank.score == 0.0

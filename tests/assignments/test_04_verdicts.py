"""04-rotating-frames: the cells that compare the student's function with finite differences say which way it went.

The turntable trajectory (after Exercise 2) and the propeller tip's worked example (after Exercise 6)
each print the student's answer beside finite differences of a position built from rotations; each
must end with a verdict.  The cells run here, in this process, after the setup cell, with the
instructor's reference (``course.rotating_frames``) as the student's function, and then with each
catalogued mistake of that function (``autograder.misconceptions``) -- including the one whose error in
the tip's example is smallest (the hub's term, 0.12 m/s^2) -- which must be told apart.
"""

from __future__ import annotations

import contextlib
import io

import nbformat
import pytest

from autograder.misconceptions import ch04_rotating_frames as mistakes
from autograder.nbgrader_course import COURSE_ROOT
from course import rotating_frames as reference

A = "04-rotating-frames"
NB = COURSE_ROOT / "source" / A / f"{A}.ipynb"
CELLS = {  # by the function it compares: a text in the comparing cell or in the markdown just before it
    "absolute_acceleration": "Check against a trajectory.",
    "propeller_tip_acceleration": "tip acceleration, finite differences of the position:",
}
WRONG = {
    "absolute_acceleration": [mistakes.acceleration_no_coriolis, mistakes.acceleration_coriolis_half,
                              mistakes.acceleration_no_centripetal, mistakes.acceleration_no_euler],
    "propeller_tip_acceleration": [mistakes.tip_acceleration_no_cross, mistakes.tip_acceleration_rates_not_added,
                                   mistakes.tip_acceleration_no_hub, mistakes.tip_acceleration_no_coriolis],
}


def _cells() -> tuple[str, dict[str, str]]:
    """The setup cell's source and each comparing cell's, by the function it compares."""
    nb = nbformat.read(NB, as_version=4)
    setup = next(c.source for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade_id") == "setup")
    found = {}
    for function, marker in CELLS.items():
        at = next(i for i, c in enumerate(nb.cells) if marker in c.source)
        # the marker is in the markdown that introduces the cell, or in the cell itself
        cell = nb.cells[at] if nb.cells[at].cell_type == "code" else nb.cells[at + 1]
        assert cell.cell_type == "code" and function in cell.source
        found[function] = cell.source
    return setup, found


def _run(setup: str, cell: str, function: str, fn) -> list[str]:
    scope: dict = {}
    exec(compile(setup, "setup", "exec"), scope)
    scope[function] = fn
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(cell, function, "exec"), scope)
    return out.getvalue().strip().splitlines()


@pytest.mark.parametrize("function", sorted(CELLS))
def test_the_comparison_ends_with_a_verdict(function):
    setup, cells = _cells()
    right = _run(setup, cells[function], function, getattr(reference, function))
    assert right[-1].startswith("they agree"), right
    for wrong in WRONG[function]:
        lines = _run(setup, cells[function], function, wrong)
        assert lines[-1].startswith("they disagree"), (wrong.__name__, lines)

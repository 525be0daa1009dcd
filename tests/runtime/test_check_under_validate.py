"""``check()`` under nbgrader's Validate: the one-line verdict only, no figure drawn for nobody.

nbgrader's Validator sets ``NBGRADER_VALIDATING=1`` in the environment the kernel starts with, and its
dialog shows nothing of a failing cell but the error line.  In a notebook, a failing right-hand side is
shown with a trajectory figure (student vs reference); under Validate the figure is not drawn and
nothing is displayed, while the exception -- what Validate lists -- is the same line.  The wrong
function is a catalogued mistake of ``hoop_rhs`` (``autograder.misconceptions``).
"""

from __future__ import annotations

import pytest

from autograder.misconceptions.ch04_rotating_frames import hoop_no_centrifugal
from dyncourse import CheckFailed, check


def _failing(monkeypatch, validating: bool):
    shown = []
    monkeypatch.setattr("IPython.display.display", lambda *objs, **kw: shown.extend(objs))
    if validating:
        monkeypatch.setenv("NBGRADER_VALIDATING", "1")
    else:
        monkeypatch.delenv("NBGRADER_VALIDATING", raising=False)
    with pytest.raises(CheckFailed) as raised:
        check("hoop_rhs", hoop_no_centrifugal)
    return raised.value, shown


def test_validate_gets_the_same_line_without_the_figure(monkeypatch):
    in_notebook, shown = _failing(monkeypatch, validating=False)
    assert in_notebook.result.figure_png and shown == [in_notebook.result]  # the control: drawn and shown

    validating, shown = _failing(monkeypatch, validating=True)
    assert validating.result.figure_png is None and shown == []
    assert validating._render_traceback_() == in_notebook._render_traceback_() == [str(in_notebook)]
    assert "this looks like a known mistake" in str(validating)

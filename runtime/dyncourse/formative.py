"""The formative check a student runs in a notebook: ``check("pendulum_rhs", pendulum_rhs)``.

It judges the student's function the way the autograder does -- same forms, same tolerances, same
rubric, same named mistakes -- on the public cases of the released check data
(:mod:`dyncourse.check_data`), in the student's kernel, and shows the verdict at once.  No reference
implementation runs here: the right answers and the mistakes' answers are data.  It decides nothing:
at grading time the score is computed outside the kernel by the sealed grader, on cases no student
has seen, whatever this cell printed.
"""

from __future__ import annotations

import os

from .check_data import CheckDataError, load_for
from .verdict import CheckResult, judge_outputs, run_locally

__all__ = ["CheckDataError", "CheckFailed", "check", "summary_line"]


class CheckFailed(AssertionError):
    """A check cell's verdict short of full marks, shown as one line instead of a traceback.

    It is an ``AssertionError`` so that the cell counts as failed for nbgrader, as any failing test
    cell does.  IPython asks an exception for ``_render_traceback_`` before formatting its frames; this
    one answers with its one-line summary, so the cell's error output -- which is all nbgrader's
    Validate dialog shows of a failing cell -- reads like the check cell's own verdict and holds no
    frames of this module.

    Parameters
    ----------
    summary : str
        The line to show, e.g. ``"pendulum_rhs: 0 / 3 points -- the sign of gravity is flipped."``.
    result : CheckResult or None
        The full verdict, when the check ran.
    """

    def __init__(self, summary: str, result: CheckResult | None = None):
        super().__init__(summary)
        self.summary = summary
        self.result = result

    def _render_traceback_(self) -> list[str]:
        return [self.summary]


def summary_line(result: CheckResult) -> str:
    """One line for a verdict: the exercise, its score and the named mistake (or else the message).

    Parameters
    ----------
    result : CheckResult

    Returns
    -------
    str
    """
    head = f"{result.exercise}: {result.score:g} / {result.max_score:g} points"
    if result.misconception:
        return f"{head} -- this looks like a known mistake: {result.misconception.rstrip('.')}."
    return f"{head} -- {result.message}"


def check(function: str, fn=None, *, quiet: bool = False) -> CheckResult:
    """Check the student's ``fn`` against the reference for exercise ``function``.

    Parameters
    ----------
    function : str
        The graded function's name, e.g. ``"pendulum_rhs"``.
    fn : callable
        The student's function (the object, not its name).
    quiet : bool
        Do not display a failing result before raising.

    Returns
    -------
    CheckResult

    Raises
    ------
    CheckDataError
        When the released check data cannot be found or trusted (the message says what to do).
    CheckFailed
        An ``AssertionError``, when the function does not earn full marks (so the cell shows as failed).
    """
    public = load_for(function).exercise(function)
    if fn is None or not callable(fn):
        raise CheckFailed(f"{function}: 0 / {public.points:g} points -- not defined as a function yet: "
                          "run the cell with its def line")
    cases = public.cases
    # nbgrader's Validate (it sets NBGRADER_VALIDATING in the kernel's environment) shows only a failing
    # cell's error line, so the full verdict and its trajectory figure would be drawn for nobody.
    validating = os.environ.get("NBGRADER_VALIDATING") == "1"
    result = judge_outputs(public.spec, cases, run_locally(fn, cases), public.expected, public.mistake_values,
                           points=public.points, figure=not validating)
    if result.score < result.max_score:
        # The cell stops at the exception, so show the verdict first; a passing result is shown as the
        # cell's value instead (displaying it here too would show it twice).
        if not (quiet or validating):
            try:
                from IPython.display import display

                display(result)
            except ImportError:
                print(result.text())
        raise CheckFailed(summary_line(result), result)
    return result

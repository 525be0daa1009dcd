"""The formative check a student runs in a notebook: ``check("pendulum_rhs", pendulum_rhs)``.

It runs the very checks the autograder runs -- same registry, same forms, same rubric -- on a public
seed, in the student's kernel, and shows the verdict at once.  It decides nothing: at grading time the
score is computed outside the kernel by the sealed grader, whatever this cell printed.
"""

from __future__ import annotations

from .checks import CheckResult, judge, run_locally
from .registry import get

__all__ = ["check"]

PUBLIC_SEED = 2340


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
    AssertionError
        When the function does not earn full marks (so the cell shows as failed).
    """
    ex = get(function)
    if fn is None or not callable(fn):
        raise AssertionError(f"{function} is not defined as a function yet: run the cell with its def line")
    cases = ex.make_cases(PUBLIC_SEED)
    result = judge(ex, cases, run_locally(fn, cases), seed=PUBLIC_SEED)
    if result.score < result.max_score:
        # The cell stops at the exception, so show the verdict first; a passing result is shown as the
        # cell's value instead (displaying it here too would show it twice).
        if not quiet:
            try:
                from IPython.display import display

                display(result)
            except ImportError:
                print(result.text())
        # One line for nbgrader's Validate dialog, which shows only the traceback (the message names any
        # recognised misconception); the full verdict is displayed above the traceback.
        raise AssertionError(f"{function}: {result.score:g} / {result.max_score:g} points. {result.message}")
    return result

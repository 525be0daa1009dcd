"""Catalogued misconceptions: wrong implementations the grader recognises and names.

A misconception is a plausible wrong answer to one graded function -- often an error copied from the
seed guide (see ``course/ERRATA.md``).  When a student's output matches one, feedback names it in the
student's terms ("the Coriolis term 2*rdot*thetadot is missing") instead of only saying "wrong".
``dyncourse validate`` also checks that every catalogued misconception loses points.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["Misconception", "misconception"]


@dataclass(frozen=True)
class Misconception:
    """One named wrong answer to a graded function.

    Attributes
    ----------
    function : str
        Name of the graded function it answers, e.g. ``"projectile_rhs"``.
    name : str
        What is wrong, in the student's terms; shown in feedback.
    implementation : callable
        The wrong answer, with the graded function's signature.
    errata : str or None
        The errata entry it comes from, if it is a seed error: ``"<chapter>:<entry>"``, e.g.
        ``"heavy_top:1"`` for entry 1 of ``course/errata/heavy_top.md`` (listed in ``course/ERRATA.md``).
    """

    function: str
    name: str
    implementation: Callable
    errata: str | None = None

    def __call__(self, *args, **kwargs):
        return self.implementation(*args, **kwargs)


def misconception(function: str, name: str, errata: str | None = None):
    """Decorator: turn a wrong implementation into a :class:`Misconception`.

    Examples
    --------
    >>> @misconception("pendulum_rhs", "cos(theta) used where sin(theta) belongs")
    ... def pendulum_rhs_cos(t, z, p):
    ...     import math
    ...     return [z[1], -p["g"] / p["l"] * math.cos(z[0])]
    >>> pendulum_rhs_cos.function
    'pendulum_rhs'
    """

    def wrap(fn: Callable) -> Misconception:
        return Misconception(function=function, name=name, implementation=fn, errata=errata)

    return wrap

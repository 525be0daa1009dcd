"""Catalogued misconceptions: wrong implementations the grader recognises and names.

A misconception is a plausible wrong answer to one graded function -- often an error copied from the
seed guide (see ``course/ERRATA.md``).  When a student's output matches one, feedback names it in the
student's terms ("the Coriolis term 2*rdot*thetadot is missing") instead of only saying "wrong".
``dyncourse validate`` also checks that every catalogued misconception loses points.

The catalogue has one module per chapter, named as the chapter's exercise declarations are
(``ch05_euler_equations`` beside ``autograder/exercises/ch05_euler_equations.py``) and found the same
way (:func:`autograder.registry.chapter_modules`).  Each defines :class:`Misconception` objects at top
level, made with the :func:`misconception` decorator; :func:`catalogue` collects them by graded function.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from importlib import import_module

__all__ = ["Misconception", "catalogue", "misconception"]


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
        The errata entry it comes from, if it is a seed error: ``"<chapter>:<entry>"``, e.g. ``"ch05:2"``
        for entry 2 of ``course/errata/ch05_euler_equations.md`` (listed in ``course/ERRATA.md``).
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


def catalogue() -> dict[str, list[Misconception]]:
    """Every catalogued misconception, keyed by the graded function it answers."""
    import sys

    from ..registry import chapter_modules

    out: dict[str, list[Misconception]] = {}
    for name in chapter_modules(sys.modules[__name__]):
        module = import_module(f"{__name__}.{name}")
        for value in vars(module).values():
            if isinstance(value, Misconception):
                out.setdefault(value.function, []).append(value)
    return out

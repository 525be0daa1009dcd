"""The exercise registry: every graded function declared once.

An :class:`Exercise` says what a student must write (name; the signature is read off the reference),
how it is judged (the reference implementation, an input sampler, the output form with its
tolerances, the rubric), what it is worth, and which misconceptions to recognise.  Notebooks
(formative checks), the sealed grader, ``dyncourse validate``, ``dyncourse exercises --json`` and the
tests all read this one registry; chapter declarations live in ``autograder/exercises/``.

Rubric
------
Each exercise's cases fall into groups, each with a weight (``Exercise.rubric``):

* ``sampled`` -- many seeded, reproducible inputs drawn from the model's valid ranges;
* ``edge`` -- hand-picked inputs at the edges of the domain (zero velocity, a straight path,
  theta = pi, equal masses ...);
* ``trajectory`` -- for right-hand sides: a short run through ``simulate`` with the student's
  function, compared with the reference trajectory (weight 0.3 by default: a right-hand side that is
  right at sampled states but not along a trajectory is still wrong);
* ``attributes`` -- for event functions: ``terminal`` and ``direction``.

The score is ``points * sum_g(weight_g * passed_g / total_g) / sum_g(weight_g)`` over the groups the
exercise has, rounded *down* to 0.01 points, so full marks need every case right.  A function that
is missing, crashes the interpreter, hangs, or sits in a tampered notebook scores zero.

Points are earned by a working function only.  Edge cases and attributes are public and the same in
every run (the notebook's own check shows them), and some are right for a constant (a zero
derivative at rest, a zero tension at the horizontal); the sampled cases are drawn from a seed no
student sees.  So a function that is not full marks scores zero when

* it is right on *no* sampled case: the other groups (edge, trajectory, attributes) then count for
  nothing, whatever they got -- a table of the public edge cases' answers earns nothing; or
* its sampled answers are all one value (within the form's tolerance) while the reference's
  differ: an answer that does not depend on the inputs earns nothing, even where it happens to be
  right (``"stable"`` for every system, ``0.0`` for every damping ratio).

Where constant output is right -- the reference's own sampled answers are all equal -- the second
rule does not apply.  Every exercise whose function takes arguments must draw sampled cases
(:meth:`Exercise.make_cases` refuses one that does not): without them a table of its public cases
would be indistinguishable from a working function.
"""

from __future__ import annotations

import inspect
import pkgutil
import re
import zlib
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from importlib import import_module

import numpy as np

from dyncourse.exercise import DEFAULT_RUBRIC, Case, ExerciseSpec

from .errors import CourseError, UnknownName

__all__ = ["DEFAULT_RUBRIC", "Case", "Exercise", "all_exercises", "by_assignment", "chapter_modules",
           "exercise_modules", "get", "reference_signature"]


@dataclass(frozen=True, kw_only=True)
class Exercise(ExerciseSpec):
    """A graded function and everything needed to judge it: its spec plus the answer.

    Attributes
    ----------
    reference : str
        ``"module:function"`` of the reference implementation in ``course`` (the instructor side).
    cases : callable
        ``cases(rng) -> list[Case]``; must be deterministic given ``rng``.
    signature : str
        Derived from the reference (:func:`reference_signature`); a declaration does not give it.  Only
        an exercise whose reference cannot be imported (a test's stand-in) states it.

    The rest (``function``, ``assignment``, ``form``, ``points``, ``description``, ``trajectory_form``,
    ``rubric``) is the :class:`~dyncourse.exercise.ExerciseSpec` a student may see.
    """

    reference: str
    cases: Callable[[np.random.Generator], list[Case]]
    signature: str = field(default="")

    def __post_init__(self):
        if not self.signature:
            object.__setattr__(self, "signature", reference_signature(self.function, self.reference_function))

    @cached_property
    def reference_function(self) -> Callable:
        """The reference implementation (imported on first use, in the grader only)."""
        module, name = self.reference.split(":")
        return getattr(import_module(module), name)

    def make_cases(self, seed: int) -> list[Case]:
        """The exercise's cases for ``seed`` (same seed, same cases)."""
        rng = np.random.default_rng([seed, zlib.crc32(self.function.encode())])
        cases = list(self.cases(rng))
        if self.arg_names and not any(c.group == "sampled" for c in cases):
            # Its cases would all be fixed and public: a table of their answers would earn full marks.
            raise CourseError(f"exercise {self.id!r} draws no sampled cases; a function that takes arguments "
                             "must be judged on some (see the rubric in autograder.registry)")
        return cases

    def summary(self) -> dict:
        """A JSON-able description (for ``dyncourse exercises --json``)."""
        from .misconceptions import catalogue

        return {
            "id": self.id,
            "assignment": self.assignment,
            "function": self.function,
            "signature": self.signature,
            "description": self.description,
            "points": self.points,
            "reference": self.reference,
            "grade_id": self.grade_id,
            "answer": self.form.describe(),
            "rubric": self.rubric,
            "groups": sorted({c.group for c in self.make_cases(0)}),
            "misconceptions": [m.name for m in catalogue().get(self.function, [])],
        }


def reference_signature(function: str, reference: Callable) -> str:
    """The ``def`` line's signature of ``function``, from the reference's positional parameters.

    Keyword-only parameters (after ``*``) are the reference's own settings, such as a solver's
    tolerances, and no part of what a student writes: ``pendulum_period(theta0, p, *, rtol=...)``
    gives ``"pendulum_period(theta0, p)"``.

    Raises
    ------
    CourseError
        When the reference takes ``*args`` or ``**kwargs``: a student could not tell what to write.
    """
    params = inspect.signature(reference).parameters.values()
    loose = [p.name for p in params if p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]
    if loose:
        raise CourseError(f"the reference of {function!r} takes *{loose[0]}: name its parameters")
    names = [p.name for p in params if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    return f"{function}({', '.join(names)})"


CHAPTER_MODULE = re.compile(r"ch(\d\d)_[a-z0-9_]+")
"""A graded chapter's module name, ``chNN_<name>``: exercises and misconceptions share the key."""


def chapter_modules(package) -> list[str]:
    """The ``chNN_<name>`` modules of ``package``, in course order (found by listing the package).

    Both :mod:`autograder.exercises` and :mod:`autograder.misconceptions` are read this way, so a
    chapter's declarations and its catalogue of mistakes have the same name.
    """
    return sorted(info.name for info in pkgutil.iter_modules(package.__path__)
                  if CHAPTER_MODULE.fullmatch(info.name))


def exercise_modules() -> list[str]:
    """The chapter modules of :mod:`autograder.exercises` (``ch05_euler_equations`` ...), in course order.

    A new chapter needs only its module.  Each must declare ``EXERCISES``, all of its own assignment
    (``05-...``).
    """
    from . import exercises

    return chapter_modules(exercises)


def all_exercises() -> dict[str, Exercise]:
    """Every registered exercise, by id, in course order.

    Raises
    ------
    ValueError
        When a chapter module declares no ``EXERCISES``, declares one for another chapter's assignment,
        or two modules declare the same exercise.
    """
    out: dict[str, Exercise] = {}
    for name in exercise_modules():
        module = import_module(f"{__package__}.exercises.{name}")
        declared = getattr(module, "EXERCISES", None)
        if not declared:
            raise CourseError(f"autograder/exercises/{name}.py declares no EXERCISES")
        chapter = CHAPTER_MODULE.fullmatch(name).group(1)
        for ex in declared:
            if not ex.assignment.startswith(chapter + "-"):
                raise CourseError(f"exercise {ex.id!r} of autograder/exercises/{name}.py belongs to "
                                 f"{ex.assignment!r}, not to chapter {chapter}")
            if ex.id in out:
                raise CourseError(f"exercise {ex.id!r} is declared twice")
            out[ex.id] = ex
    return out


def by_assignment(assignment: str) -> list[Exercise]:
    """The exercises of one assignment, in declaration order."""
    return [ex for ex in all_exercises().values() if ex.assignment == assignment]


def get(function: str) -> Exercise:
    """The exercise whose graded function is called ``function``."""
    exercises = all_exercises()
    if function not in exercises:
        raise UnknownName(f"no exercise for a function called {function!r}; known: {sorted(exercises)}")
    return exercises[function]

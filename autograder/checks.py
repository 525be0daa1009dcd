"""Judging on the instructor side: the reference's answers and the catalogued mistakes' answers.

:func:`judge` computes, for an exercise's cases, what the reference implementation and each
misconception give, and hands them with the student's outputs to the runtime's
:func:`dyncourse.verdict.judge_outputs`, which scores.  The grader uses it on cases drawn from its
private seed; ``dyncourse release`` uses the same values on the public cases to write the check
data a student's :func:`dyncourse.check` judges from.  Nothing here calls student code.
"""

from __future__ import annotations

from dyncourse.exercise import Case, case_json
from dyncourse.forms import NonFinite
from dyncourse.verdict import CheckResult, judge_outputs, read_values, run_locally, sample_times

from .misconceptions import catalogue
from .registry import Exercise

__all__ = ["CheckResult", "calls_for", "judge", "mistake_outputs", "mistake_values", "reference_outputs",
           "reference_values", "run_locally", "sample_times"]


def calls_for(ex: Exercise, cases: list[Case]) -> dict:
    """The sandbox job entry for one exercise."""
    return {"exercise": ex.id, "function": ex.function, "cases": [case_json(c) for c in cases]}


_REFERENCE_CACHE: dict[tuple[str, int], list] = {}
_MISTAKE_CACHE: dict[tuple[str, int], dict] = {}


def reference_outputs(ex: Exercise, cases: list[Case]) -> list[dict]:
    """The reference implementation's outputs on ``cases``, as value trees; it must answer every one."""
    outputs = run_locally(ex.reference_function, cases)
    for case, out, v in zip(cases, outputs, read_values(ex, cases, outputs), strict=True):
        if v is None or isinstance(v, NonFinite):
            raise RuntimeError(f"the reference of {ex.id} fails on {ex.describe_args(case)}: {out}")
    return outputs


def reference_values(ex: Exercise, cases: list[Case], seed: int | None = None) -> list:
    """The reference implementation's values on ``cases`` (cached when ``seed`` is given)."""
    key = (ex.id, seed)
    if seed is not None and key in _REFERENCE_CACHE:
        return _REFERENCE_CACHE[key]
    values = read_values(ex, cases, reference_outputs(ex, cases))
    if seed is not None:
        _REFERENCE_CACHE[key] = values
    return values


def mistake_outputs(ex: Exercise, cases: list[Case]) -> dict[str, list[dict] | None]:
    """Each catalogued misconception's outputs on ``cases`` (None for one that cannot be run at all)."""
    out: dict[str, list[dict] | None] = {}
    for m in catalogue().get(ex.function, []):
        try:
            out[m.name] = run_locally(m.implementation, cases)
        except Exception:
            out[m.name] = None
    return out


def mistake_values(ex: Exercise, cases: list[Case], seed: int | None = None) -> dict[str, list | None]:
    """:func:`mistake_outputs` read through the exercise's forms (cached when ``seed`` is given)."""
    key = (ex.id, seed)
    if seed is not None and key in _MISTAKE_CACHE:
        return _MISTAKE_CACHE[key]
    values = {name: None if outs is None else read_values(ex, cases, outs)
              for name, outs in mistake_outputs(ex, cases).items()}
    if seed is not None:
        _MISTAKE_CACHE[key] = values
    return values


def judge(ex: Exercise, cases: list[Case], outputs: list[dict], *, seed: int | None = None,
          figure: bool = True, points: float | None = None) -> CheckResult:
    """Score ``outputs`` (one ``{"ok": tree}`` or ``{"error": text}`` per case) against the reference.

    Parameters
    ----------
    ex : Exercise
    cases : list of Case
    outputs : list of dict
        As produced by the sandbox or :func:`run_locally`; anything malformed counts as wrong.
    seed : int, optional
        The seed ``cases`` came from, to reuse cached reference values.
    figure : bool
        Draw student vs reference for a failing trajectory.
    points : float, optional
        The exercise's maximum: the released check cell's points when grading (the instructor's);
        the registry's ``ex.points`` when not given.  The rubric's fractions scale to it.

    Returns
    -------
    CheckResult
    """
    return judge_outputs(ex, cases, outputs, reference_values(ex, cases, seed), mistake_values(ex, cases, seed),
                         figure=figure, points=points)

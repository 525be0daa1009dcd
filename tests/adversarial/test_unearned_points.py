"""Unearned points: answers that know nothing of the exercise score exactly zero on every exercise.

Two submissions the security review graded on 00-simulation, generalised to every registered
exercise of every chapter:

* a **lookup table**: the reference's answers to the cases the notebook's own check shows (its
  fixed edge cases, and the sampled cases of the public seed), keyed on the exact inputs, with no
  solution behind it (it raises, or returns one of the stored answers, for any other input);
* a **constant**: the same answer for every input -- zeros of the answer's shape (``[0.0] * len(z)``
  is right at rest), or the reference's answer to the first edge case (right there, by
  construction).  Event functions keep the reference's ``terminal`` and ``direction``, which a
  student can always set.

Both used to earn the edge-case (and attribute) share of the rubric.  The rubric in
:mod:`autograder.registry` now pays for those groups only when the function is right on some
sampled case, and pays nothing when its sampled answers do not depend on its inputs.  The other
side of that rule is checked too: the reference still earns full marks under a grading seed, a
function of no varying input may still answer with a constant, and every catalogued misconception
still loses points, as ``dyncourse validate`` checks them.

This is the judge the grader runs on the sandbox's outputs (:func:`autograder.grading.one_submission.judge_answer`); the
outputs are produced in this process (:func:`autograder.checks.run_locally`), which changes nothing
about the scoring.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from autograder import registry
from autograder.checks import judge, run_locally
from autograder.public_checks import PUBLIC_SEED
from autograder.registry import Case, Exercise
from autograder.validate import _misconception_findings
from dyncourse.forms import Real, Text

GRADING_SEED = 8_675_309  # any seed other than the public one: the grader draws its own, in secret
EXERCISES = registry.all_exercises()
IDS = list(EXERCISES)
ASSIGNMENTS = sorted({ex.assignment for ex in EXERCISES.values()})


def _key(value):
    """A hashable, exact key of an argument as the student's function receives it."""
    if isinstance(value, dict):
        return tuple(sorted((k, _key(v)) for k, v in value.items()))
    if isinstance(value, np.ndarray | list | tuple):
        return tuple(_key(v) for v in (value.tolist() if isinstance(value, np.ndarray) else value))
    if isinstance(value, complex):
        return ("complex", value.real, value.imag)
    return value


def _with_event_attributes(fn, ex: Exercise):
    for name in ("terminal", "direction"):
        if hasattr(ex.reference_function, name):
            setattr(fn, name, getattr(ex.reference_function, name))
    return fn


def _public_answers(ex: Exercise) -> dict:
    """What a student can tabulate from the notebook: the public cases and the reference's answers."""
    return {_key(c.args): ex.reference_function(*c.args)
            for c in ex.make_cases(PUBLIC_SEED) if c.kind == "call"}


def _lookup_table(ex: Exercise, fallback):
    table = _public_answers(ex)

    def lookup(*args):
        key = _key(args)
        return table[key] if key in table else fallback(*args)

    return _with_event_attributes(lookup, ex)


def _raise(*args):
    raise KeyError("not in my table")


def _first_edge_answer(ex: Exercise):
    edge = next(c for c in ex.make_cases(PUBLIC_SEED) if c.group == "edge")
    return ex.reference_function(*edge.args)


def _zero_like(value):
    """Zeros of the answer's shape: 0.0, [0.0, 0.0], a zero matrix; words and such stay as they are."""
    if isinstance(value, bool | str) or value is None:
        return value
    if isinstance(value, tuple):
        return tuple(_zero_like(v) for v in value)
    arr = np.asarray(value)
    if arr.dtype.kind in "fiuc":
        return np.zeros(arr.shape).tolist() if arr.ndim else 0.0
    return value


def _grade(ex: Exercise, fn):
    cases = ex.make_cases(GRADING_SEED)
    return judge(ex, cases, run_locally(fn, cases), seed=GRADING_SEED, figure=False)


@pytest.mark.parametrize("ex_id", IDS)
@pytest.mark.parametrize("fallback", ["raises", "constant"])
def test_a_lookup_table_of_the_public_cases_scores_zero(ex_id, fallback):
    ex = EXERCISES[ex_id]
    if fallback == "raises":
        other = _raise
    else:
        constant = _first_edge_answer(ex)

        def other(*args):
            return constant

    result = _grade(ex, _lookup_table(ex, other))
    assert result.score == 0.0, result.text()
    assert result.status in ("failed", "error")


@pytest.mark.parametrize("ex_id", IDS)
@pytest.mark.parametrize("which", ["zeros", "first edge answer"])
def test_a_constant_answer_scores_zero(ex_id, which):
    ex = EXERCISES[ex_id]
    constant = _first_edge_answer(ex)
    if which == "zeros":
        constant = _zero_like(constant)

    def same_every_time(*args):
        return constant

    result = _grade(ex, _with_event_attributes(same_every_time, ex))
    assert result.score == 0.0, result.text()


def test_the_review_s_constant_earned_the_rest_state_edge_case_and_now_earns_nothing():
    # [0.0] * len(z) is the right derivative at rest in equilibrium: hanging straight down, and
    # (sin(pi) being 1e-16) balanced upside down -- both public edge cases.
    ex = EXERCISES["pendulum_rhs"]
    edges = [c for c in ex.make_cases(PUBLIC_SEED) if c.group == "edge"]
    at_rest = [c for c in edges if c.args[1][1] == 0.0 and abs(np.sin(c.args[1][0])) < 1e-15]
    assert {c.label for c in at_rest} >= {"hanging at rest"}
    result = _grade(ex, lambda t, z, p: [0.0] * len(z))
    assert result.score == 0.0 and result.status == "failed"
    assert f"edge: {len(at_rest)} of {len(edges)} right" in result.details
    assert any("no sampled case is right" in d.lower() for d in result.details)


def test_event_attributes_alone_earn_nothing():
    # terminal and direction are half of hits_ground's rubric, and any student can set them.
    ex = EXERCISES["hits_ground"]
    assert ex.rubric["attributes"] == 0.5

    def hits_ground(t, z, p):
        return 1.0

    hits_ground.terminal, hits_ground.direction = True, -1
    result = _grade(ex, hits_ground)
    assert "attributes: 1 of 1 right" in result.details
    assert result.score == 0.0


def test_a_constant_that_is_right_for_a_third_of_the_systems_earns_nothing():
    # "stable" is the right answer for many sampled systems, so the sampled group is not empty-handed:
    # it is the input independence that takes the points away.
    ex = EXERCISES["pole_stability"]
    result = _grade(ex, lambda poles: "stable")
    sampled = next(d for d in result.details if d.startswith("sampled:"))
    assert not sampled.startswith("sampled: 0 of")
    assert result.score == 0.0
    assert "same answer to every sampled input" in result.message


@pytest.mark.parametrize("ex_id", IDS)
def test_the_reference_still_scores_full_marks_under_a_grading_seed(ex_id):
    ex = EXERCISES[ex_id]
    result = _grade(ex, _with_event_attributes(lambda *args: ex.reference_function(*args), ex))
    assert (result.status, result.score) == ("passed", float(ex.points)), result.text()


@pytest.mark.parametrize("assignment", ASSIGNMENTS)
def test_every_catalogued_misconception_still_loses_points(assignment):
    # What `dyncourse validate` runs for misconceptions (its seed, its judge call).
    findings = _misconception_findings(assignment)
    failing = [f"{f.subject}: {f.detail}" for f in findings if not f.ok]
    assert not failing, failing


def test_honest_partial_work_keeps_its_partial_credit():
    # Right at every sampled state and along every trajectory, wrong on the one public edge case it
    # mishandles: the rules take nothing from it (3 points * (0.6 + 0.1 * 4/5 + 0.3) / 1.0 = 2.94).
    ex = EXERCISES["mck_rhs"]
    reference = ex.reference_function

    def forgets_forcing_when_at_rest(t, z, p):
        out = list(reference(t, z, p))
        if z[0] == 0.0 and z[1] == 0.0:
            out[1] = 0.0  # a special case that is not special
        return out

    result = _grade(ex, forgets_forcing_when_at_rest)
    cases = ex.make_cases(GRADING_SEED)
    n = {g: sum(c.group == g for c in cases) for g in ("sampled", "edge", "trajectory")}
    assert f"sampled: {n['sampled']} of {n['sampled']} right" in result.details
    assert f"edge: {n['edge'] - 1} of {n['edge']} right" in result.details
    w = ex.rubric
    share = (w["sampled"] + w["edge"] * (n["edge"] - 1) / n["edge"] + w["trajectory"]) / sum(
        w[g] for g in n)
    assert result.score == math.floor(100 * ex.points * share + 1e-9) / 100 > 0


# ---------------------------------------------------------------------------------------------
# Exercises without the usual groups: a function of no varying input, and one with no sampled cases.


def _no_input_answer():
    return 9.80665


def _gravity_sampler(rng):
    return ()


def _exercise(sample, form, reference, n_sampled=5, edge=()):
    from autograder.exercises.builders import function_exercise

    return function_exercise(function="standard_gravity", assignment="00-simulation",
                             signature="standard_gravity()", reference=reference, form=form, points=1,
                             description="a test exercise", sample=sample, n_sampled=n_sampled, edge=edge)


def test_a_function_of_no_varying_input_may_answer_with_a_constant():
    ex = _exercise(_gravity_sampler, Real(), "tests:unused")
    ex.__dict__["reference_function"] = _no_input_answer  # what the cached property would import
    cases = ex.make_cases(GRADING_SEED)
    assert all(c.args == () for c in cases)
    right = judge(ex, cases, run_locally(lambda: 9.80665, cases), figure=False)
    assert (right.status, right.score) == ("passed", 1.0)
    wrong = judge(ex, cases, run_locally(lambda: 9.81, cases), figure=False)
    assert wrong.score == 0.0 and "same answer" not in wrong.message


def test_an_exercise_that_takes_arguments_must_draw_sampled_cases():
    words = ("stable", "unstable")
    ex = Exercise(function="sign_word", assignment="00-simulation", signature="sign_word(x)",
                  reference="tests:unused", form=Text(choices=words), points=1, description="a test exercise",
                  cases=lambda rng: [Case((1.0,), group="edge"), Case((-1.0,), group="edge")])
    with pytest.raises(ValueError, match="draws no sampled cases"):
        ex.make_cases(0)

"""Checks: the reference earns full marks, every catalogued misconception loses points (and is
recognised by name), and the rubric's partial credit is the documented arithmetic.

Parametrised over :func:`autograder.registry.all_exercises` and
:func:`autograder.misconceptions.catalogue`, so exercises and misconceptions added later are covered.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from autograder.checks import judge, reference_values, run_locally
from autograder.misconceptions import catalogue
from autograder.registry import all_exercises, get
from dyncourse.values import encode

SEED = 424242
EXERCISES = all_exercises()
CATALOGUE = catalogue()
PAIRS = [(ex_id, m.name, f"{ex_id}-{k}") for ex_id, ex in EXERCISES.items()
         for k, m in enumerate(CATALOGUE.get(ex.function, []))]
MULTI = [ex_id for ex_id, ex in EXERCISES.items() if len(CATALOGUE.get(ex.function, [])) >= 2]

_cases: dict[str, list] = {}
_verdicts: dict[tuple[str, str], object] = {}


def cases_of(ex_id):
    if ex_id not in _cases:
        _cases[ex_id] = EXERCISES[ex_id].make_cases(SEED)
    return _cases[ex_id]


def verdict(ex_id, name):
    """The judged result of misconception ``name`` of ``ex_id`` (computed once per test session)."""
    if (ex_id, name) not in _verdicts:
        ex = EXERCISES[ex_id]
        (m,) = [m for m in CATALOGUE[ex.function] if m.name == name]
        cases = cases_of(ex_id)
        outputs = run_locally(m.implementation, cases)
        _verdicts[(ex_id, name)] = judge(ex, cases, outputs, seed=SEED, figure=False)
    return _verdicts[(ex_id, name)]


def floor2(x: float) -> float:
    return math.floor(x * 100 + 1e-9) / 100


def test_every_misconception_answers_a_registered_exercise():
    orphans = sorted(fn for fn in CATALOGUE if fn not in {ex.function for ex in EXERCISES.values()})
    assert not orphans, f"misconceptions for functions no exercise grades: {orphans}"


@pytest.mark.parametrize("ex_id", list(EXERCISES))
def test_reference_scores_full_marks(ex_id):
    ex = EXERCISES[ex_id]
    cases = cases_of(ex_id)
    result = judge(ex, cases, run_locally(ex.reference_function, cases), seed=SEED)
    assert (result.status, result.score) == ("passed", float(ex.points)), result.text()
    assert result.misconception is None and result.figure_png is None


@pytest.mark.parametrize("ex_id, name", [p[:2] for p in PAIRS], ids=[p[2] for p in PAIRS])
def test_misconception_loses_points(ex_id, name):
    result = verdict(ex_id, name)
    assert result.score < result.max_score, f"{name!r} earns full marks on {ex_id}"
    assert result.status in ("partial", "failed", "error")


@pytest.mark.parametrize("ex_id", MULTI)
def test_at_least_two_misconceptions_are_recognised_by_name(ex_id):
    names = [m.name for m in CATALOGUE[EXERCISES[ex_id].function]]
    reported = {name: verdict(ex_id, name).misconception for name in names}
    recognised = [name for name, said in reported.items() if said == name]
    assert len(recognised) >= 2, f"{ex_id}: recognised {recognised}; reported as {reported}"


# ---------------------------------------------------------------------------------------------
# Rubric arithmetic, worked out by hand from the rubric in registry.py's docstring:
#   score = points * sum_g(w_g * passed_g / total_g) / sum_g(w_g), rounded down to 0.01.


def _reference_outputs(ex, cases):
    return run_locally(ex.reference_function, cases)


def test_right_at_sampled_states_but_wrong_on_trajectories_gets_seven_tenths():
    ex = get("pendulum_rhs")
    assert ex.rubric["sampled"] == 0.6 and ex.rubric["edge"] == 0.1 and ex.rubric["trajectory"] == 0.3
    cases = ex.make_cases(SEED)
    n_point = sum(c.kind == "call" for c in cases)
    calls = itertools.count(1)

    def stale_rhs(t, z, p):
        # right for its first n_point calls, then gravity goes missing: every trajectory is wrong
        if next(calls) > n_point:
            return [z[1], 0.0]
        return [z[1], -p["g"] / p["l"] * math.sin(z[0])]

    result = judge(ex, cases, run_locally(stale_rhs, cases), seed=SEED)
    # sampled all right (0.6), edge all right (0.1), trajectories all wrong (0): 3 * 0.7 / 1.0
    assert result.score == 2.1 and result.status == "partial"
    assert "trajectory: 0 of 2 right" in result.details
    assert result.figure_png is not None and result.figure_png.startswith(b"\x89PNG")


def test_one_wrong_trajectory_of_two_costs_fifteen_hundredths_of_the_weight():
    ex = get("pendulum_rhs")
    cases = ex.make_cases(SEED)
    outputs = _reference_outputs(ex, cases)
    trajectories = [i for i, c in enumerate(cases) if c.kind == "trajectory"]
    assert len(trajectories) == 2
    i = trajectories[0]
    bent = np.array(reference_values(ex, cases, SEED)[i]) * 1.01  # 1 % off everywhere
    outputs[i] = {"ok": encode(bent)}
    result = judge(ex, cases, outputs, seed=SEED)
    assert result.score == floor2(3 * (0.6 + 0.1 + 0.3 * 0.5) / 1.0) == 2.55


def test_edge_cases_alone_wrong_and_rounding_down():
    ex = get("pendulum_tension")  # groups: sampled (0.6) and edge (0.1); no trajectories
    cases = ex.make_cases(SEED)
    outputs = _reference_outputs(ex, cases)
    edge = [i for i, c in enumerate(cases) if c.group == "edge"]
    sampled = [i for i, c in enumerate(cases) if c.group == "sampled"]
    for i in edge:
        outputs[i] = {"ok": encode(-1.0)}
    result = judge(ex, cases, outputs, seed=SEED)
    assert result.score == floor2(2 * 0.6 / 0.7) == 1.71  # 1.714... rounded down

    outputs = _reference_outputs(ex, cases)
    outputs[sampled[0]] = {"error": "ZeroDivisionError: float division by zero"}
    result = judge(ex, cases, outputs, seed=SEED)
    n = len(sampled)
    assert result.score == floor2(2 * (0.6 * (n - 1) / n + 0.1) / 0.7)
    assert n == 20 and result.score == 1.91  # 2 * (0.57 + 0.1) / 0.7 = 1.914...
    assert "raised ZeroDivisionError" in result.message


def test_full_marks_need_every_case_and_errors_everywhere_are_an_error():
    ex = get("pendulum_period")
    cases = ex.make_cases(SEED)
    result = judge(ex, cases, [{"error": "NotImplementedError"}] * len(cases), seed=SEED)
    assert (result.score, result.status) == (0.0, "error")
    result = judge(ex, cases, [{"ok": encode(1.0)}] * (len(cases) - 1), seed=SEED)
    assert (result.score, result.status) == (0.0, "error")  # wrong number of outputs: nothing usable
    garbage = [{"ok": {"x": "Anything"}}, "not a dict", {"neither": 1}] + _reference_outputs(ex, cases)[3:]
    result = judge(ex, cases, garbage, seed=SEED)
    assert result.score < ex.points and result.status == "partial"


def test_feedback_says_where_and_what_in_the_student_s_terms():
    ex = get("pendulum_rhs")
    cases = ex.make_cases(SEED)

    def forgot_length(t, z, p):
        return [z[1], -p["g"] * math.sin(z[0])]

    result = judge(ex, cases, run_locally(forgot_length, cases), seed=SEED, figure=False)
    first = next(c for c in cases if c.group == "sampled")
    theta, thetadot = first.args[1]
    g, l = first.args[2]["g"], first.args[2]["l"]
    assert "component 1 (dthetadot/dt)" in result.message
    assert f"expected {-g / l * math.sin(theta):.6g}, got {-g * math.sin(theta):.6g}" in result.message
    assert f"t = {first.args[0]:.6g}" in result.message
    assert result.misconception is None  # not a catalogued mistake: no name is invented


# ---------------------------------------------------------------------------------------------
# Feedback on time series names the time, not the component.


def _bumped(reference, k, by=0.5):
    """The reference's answer with sample ``k`` moved by ``by``: wrong at one known time only."""

    def answer(*args):
        out = np.array(reference(*args), dtype=float)
        out[k] += by
        return out

    return answer


@pytest.mark.parametrize("ex_id, k", [("free_response", 7), ("impulse_response", 12)])
def test_a_time_series_answer_is_placed_at_its_time_sample(ex_id, k):
    ex = get(ex_id)
    cases = ex.make_cases(SEED)
    result = judge(ex, cases, run_locally(_bumped(ex.reference_function, k), cases), seed=SEED, figure=False)
    first = next(c for c in cases if c.group == "sampled")
    t = np.asarray(first.args[ex.arg_names.index("t")], dtype=float)
    right = float(np.asarray(ex.reference_function(*first.args))[k])
    assert f"the value at t = {t[k]:.6g} s (sample {k}): expected {right:.6g}, got {right + 0.5:.6g}" \
        in result.message, result.message
    assert "component" not in result.message


def test_a_wrong_trajectory_is_placed_at_its_time_sample():
    ex = get("pendulum_rhs")
    cases = ex.make_cases(SEED)
    outputs = _reference_outputs(ex, cases)
    i = next(i for i, c in enumerate(cases) if c.kind == "trajectory")
    k, j = 17, 0
    bent = np.array(reference_values(ex, cases, SEED)[i])
    bent[k, j] += 0.25  # theta off by a quarter radian at one output time
    outputs[i] = {"ok": encode(bent)}
    result = judge(ex, cases, outputs, seed=SEED, figure=False)
    t_eval = cases[i].args[3]
    assert f"theta at t = {t_eval[k]:.6g} s (sample {k})" in result.message, result.message
    assert "output step" not in result.message


def test_a_non_finite_sample_is_placed_at_its_time():
    ex = get("free_response")
    cases = ex.make_cases(SEED)
    k = 3
    reference = ex.reference_function

    def nan_once(*args):
        out = np.array(reference(*args), dtype=float)
        out[k] = math.nan
        return out

    result = judge(ex, cases, run_locally(nan_once, cases), seed=SEED, figure=False)
    t = np.asarray(next(c for c in cases if c.group == "sampled").args[0], dtype=float)
    assert f"the result at t = {t[k]:.6g} s (sample {k}) is nan, not a finite number" in result.message


def test_a_non_finite_trajectory_is_placed_at_its_time():
    ex = get("pendulum_rhs")
    cases = ex.make_cases(SEED)
    outputs = _reference_outputs(ex, cases)
    i = next(i for i, c in enumerate(cases) if c.kind == "trajectory")
    blown = np.array(reference_values(ex, cases, SEED)[i])
    blown[23:, 1] = math.inf  # thetadot blows up from output time 23 on
    outputs[i] = {"ok": encode(blown)}
    result = judge(ex, cases, outputs, seed=SEED, figure=False)
    t_eval = cases[i].args[3]
    assert f"the trajectory (thetadot) at t = {t_eval[23]:.6g} s (sample 23) is inf" in result.message


def test_vectors_that_are_not_time_series_still_name_the_component():
    ex = get("impulse")  # impulse(t, F) takes times but answers with a vector of forces' integrals
    assert ex.form.samples_at is None
    cases = ex.make_cases(SEED)
    result = judge(ex, cases, run_locally(_bumped(ex.reference_function, 0), cases), seed=SEED, figure=False)
    assert "component 0" in result.message and "sample" not in result.message


# ---------------------------------------------------------------------------------------------
# A misconception that is nan or inf where the right answer is finite is still recognised.


def test_the_two_exponential_formula_is_named_although_it_is_nan_at_critical_damping():
    from autograder.misconceptions.ch07_harmonic_response import free_two_exponentials

    ex = get("free_response")
    cases = ex.make_cases(SEED)
    # The mistake shows only where the characteristic roots coincide: c**2 == 4 k m, critical damping.
    critical = [c for c in cases if math.isclose(c.args[4] ** 2, 4.0 * c.args[5] * c.args[3], rel_tol=1e-15)]
    assert critical and all(np.isnan(free_two_exponentials(*c.args)).all() for c in critical)
    result = judge(ex, cases, run_locally(free_two_exponentials.implementation, cases), seed=SEED, figure=False)
    assert result.score < result.max_score
    assert result.misconception == free_two_exponentials.name, result.text()
    assert free_two_exponentials.name in result.message


def test_a_different_non_finite_answer_is_not_given_that_name():
    from autograder.misconceptions.ch07_harmonic_response import free_two_exponentials

    ex = get("free_response")
    cases = ex.make_cases(SEED)
    reference = ex.reference_function

    def nan_at_the_start_when_critical(t, x0, v0, m, c, k):
        out = np.array(reference(t, x0, v0, m, c, k), dtype=float)
        if math.isclose(c**2, 4.0 * k * m, rel_tol=1e-15):
            out[0] = math.nan  # non-finite where the mistake is, but not in the same way
        return out

    result = judge(ex, cases, run_locally(nan_at_the_start_when_critical, cases), seed=SEED, figure=False)
    assert result.score < result.max_score
    assert result.misconception != free_two_exponentials.name

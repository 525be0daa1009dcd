"""The formative check a student runs in a notebook cell: ``check("pendulum_rhs", pendulum_rhs)``."""

from __future__ import annotations

import math

import numpy as np
import pytest

from autograder.checks import CheckResult
from autograder.misconceptions import pendulum as mistakes
from autograder.notebook import PUBLIC_SEED, check
from course.pendulum import pendulum_rhs as reference_rhs


def test_reference_passes_and_the_result_is_returned():
    result = check("pendulum_rhs", reference_rhs, quiet=True)
    assert isinstance(result, CheckResult)
    assert (result.status, result.score, result.max_score) == ("passed", 3.0, 3.0)


def test_a_student_s_own_correct_function_passes():
    def pendulum_tension(z, p):
        theta, thetadot = z
        return p["m"] * (p["g"] * np.cos(theta) + p["l"] * thetadot**2)

    assert check("pendulum_tension", pendulum_tension, quiet=True).status == "passed"


def test_a_catalogued_mistake_fails_the_cell_with_its_name():
    def pendulum_rhs(t, z, p):
        return [z[1], -p["g"] / p["l"] * z[0]]  # small-angle model

    with pytest.raises(AssertionError) as info:
        check("pendulum_rhs", pendulum_rhs, quiet=True)
    message = str(info.value)
    assert mistakes.rhs_small_angle.name in message
    assert "checks failed" in message


def test_a_wrong_period_names_the_half_period_mistake():
    def pendulum_period(theta0, p):
        from scipy.special import ellipk

        # the time from release to the first stop: half the period
        return 2.0 * math.sqrt(p["l"] / p["g"]) * float(ellipk(math.sin(theta0 / 2) ** 2))

    with pytest.raises(AssertionError, match="half a period"):
        check("pendulum_period", pendulum_period, quiet=True)


def test_an_undefined_function_says_so():
    with pytest.raises(AssertionError, match="not defined as a function yet"):
        check("pendulum_rhs", None, quiet=True)
    with pytest.raises(AssertionError, match="not defined"):
        check("pendulum_rhs", "pendulum_rhs", quiet=True)


def test_an_unknown_exercise_is_a_clear_error():
    with pytest.raises(KeyError, match="no exercise for a function called 'pendulum_rsh'"):
        check("pendulum_rsh", reference_rhs, quiet=True)


def test_a_failing_check_displays_its_verdict_before_failing_the_cell(capsys):
    def pendulum_rhs(t, z, p):
        return [z[1], p["g"] / p["l"] * math.sin(z[0])]

    with pytest.raises(AssertionError):
        check("pendulum_rhs", pendulum_rhs)
    shown = capsys.readouterr().out
    assert "pendulum_rhs" in shown and "partial" in shown
    # a passing check is the cell's value (shown once, by the notebook), not printed here
    check("pendulum_rhs", reference_rhs)
    assert capsys.readouterr().out == ""


def test_the_public_seed_is_fixed_so_students_see_the_same_cases():
    from autograder.registry import get

    ex = get("pendulum_rhs")
    a, b = ex.make_cases(PUBLIC_SEED), ex.make_cases(PUBLIC_SEED)
    assert [c.label for c in a] == [c.label for c in b]
    assert all(np.array_equal(x.args[1], y.args[1]) for x, y in zip(a, b, strict=True))

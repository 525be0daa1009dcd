"""The formative check a student runs in a notebook cell: ``check("pendulum_rhs", pendulum_rhs)``."""

from __future__ import annotations

import math
import os
import re
import sys
from pathlib import Path

import numpy as np
import pytest

from autograder.checks import CheckResult
from autograder.misconceptions import ch00_simulation as mistakes
from autograder.public_checks import PUBLIC_SEED
from course.pendulum import pendulum_rhs as reference_rhs
from dyncourse.formative import CheckDataError, CheckFailed, check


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
    assert isinstance(info.value, CheckFailed)
    assert message.startswith("pendulum_rhs: ") and " / 3 points -- " in message
    assert mistakes.rhs_small_angle.name in message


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
    with pytest.raises(CheckDataError, match="no exercise called 'pendulum_rsh'"):
        check("pendulum_rsh", reference_rhs, quiet=True)


def test_a_failing_check_displays_its_verdict_before_failing_the_cell(capsys):
    def pendulum_rhs(t, z, p):
        return [z[1], p["g"] / p["l"] * math.sin(z[0])]

    with pytest.raises(AssertionError):
        check("pendulum_rhs", pendulum_rhs)
    shown = capsys.readouterr().out
    assert "pendulum_rhs" in shown and "failed" in shown  # right on no sampled state: no points at all
    # a passing check is the cell's value (shown once, by the notebook), not printed here
    check("pendulum_rhs", reference_rhs)
    assert capsys.readouterr().out == ""


def test_the_public_seed_is_fixed_so_students_see_the_same_cases():
    from autograder.registry import get

    ex = get("pendulum_rhs")
    a, b = ex.make_cases(PUBLIC_SEED), ex.make_cases(PUBLIC_SEED)
    assert [c.label for c in a] == [c.label for c in b]
    assert all(np.array_equal(x.args[1], y.args[1]) for x, y in zip(a, b, strict=True))


def test_a_failed_check_renders_as_its_one_line_verdict_not_a_traceback():
    # IPython shows what _render_traceback_ returns instead of the frames; ipykernel sends that list as
    # the cell's error output, which is what nbgrader's Validate dialog shows.
    from IPython.core.interactiveshell import InteractiveShell

    shell = InteractiveShell.instance()
    shown = []
    shell._showtraceback = lambda etype, evalue, stb: shown.append(stb)
    shell.user_ns.update(check=check, math=math)
    shell.run_cell("def pendulum_rhs(t, z, p):\n    return [z[1], p['g'] / p['l'] * math.sin(z[0])]")
    shell.run_cell("check('pendulum_rhs', pendulum_rhs, quiet=True)")
    assert len(shown) == 1 and len(shown[0]) == 1, shown
    assert shown[0][0].startswith("pendulum_rhs: 0 / 3 points -- ")
    assert mistakes.rhs_gravity_sign.name in shown[0][0]


def test_nbgraders_validator_reports_one_line_per_failing_exercise(released, tmp_path, monkeypatch):
    """The Validate button: nbgrader executes the student's notebook and lists each failing cell's error."""
    from fixture_course import GOOD, WRONG, derive_submission
    from nbgrader.validator import Validator

    monkeypatch.setenv("PATH", str(Path(sys.executable).parent), prepend=os.pathsep)
    _, released_nb = released
    nb_path = derive_submission(released_nb, tmp_path, functions={**GOOD, **WRONG},
                                answer="Only gravity does work: the tension is normal to the path.")
    failed = Validator().validate(str(nb_path)).get("failed", [])

    named = {"pendulum_rhs": mistakes.rhs_gravity_sign.name, "pendulum_period": mistakes.period_small_angle.name}
    assert len(failed) == len(named)  # the correct pendulum_tension is not listed
    for cell, (function, mistake) in zip(failed, named.items(), strict=True):
        error = cell["raw_error"].strip()
        assert "\n" not in error, error
        assert re.fullmatch(rf"{function}: \d+(\.\d+)? / 3 points -- .+", error), error
        assert mistake in error
        assert "Traceback" not in error and "autograder/" not in error and "notebook.py" not in error

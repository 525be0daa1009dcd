"""How a check's verdict shows in the student's notebook: readable, and harmless to the notebook's figures."""

from __future__ import annotations

import html
import math

import matplotlib
import matplotlib.pyplot as plt

from autograder.checks import judge, run_locally
from autograder.registry import get


def _gravity_sign_flipped(t, z, p):
    return [z[1], p["g"] / p["l"] * math.sin(z[0])]


def _judge_flipped():
    ex = get("pendulum_rhs")
    cases = ex.make_cases(7)
    return judge(ex, cases, run_locally(_gravity_sign_flipped, cases), seed=7)


def test_a_failing_trajectory_check_leaves_the_notebooks_matplotlib_backend_alone():
    # The student's kernel draws with its own backend (inline, ipympl); the check's figure of student vs
    # reference must not switch it, or every later plt.show() in the notebook would show nothing.
    before = matplotlib.get_backend()
    plt.switch_backend("svg")  # any backend but Agg stands in for the notebook's
    try:
        result = _judge_flipped()
        assert result.figure_png is not None and result.figure_png.startswith(b"\x89PNG")
        assert matplotlib.get_backend() == "svg"
    finally:
        plt.switch_backend(before)


def test_the_html_verdict_gives_a_named_mistake_a_line_of_its_own():
    result = _judge_flipped()
    assert result.misconception is not None and "sign of gravity" in result.misconception
    assert result.misconception in result.message  # the plain message (CSV, tracebacks) keeps it
    page = result._repr_html_()
    assert page.count(html.escape(result.misconception)) == 1  # shown once, in its box, not twice
    assert "This looks like a known mistake:</b>" in page
    assert f"pendulum_rhs: {result.score:g} / 3 points" in page

"""The double pendulum animator: its Cartesian model against the angle equations, invariants and chaos."""

from __future__ import annotations

import math

import numpy as np
import pytest

from course.double_pendulum import double_pendulum_energy, double_pendulum_rhs
from dyncourse.simulate import simulate
from dyncourse.widgets.double_pendulum_model import cartesian_state, separation, simulate_double_pendulum

P = {"m1": 1.0, "m2": 1.0, "l1": 1.0, "l2": 1.0, "g": 9.81}


def _wrap(a):
    return np.angle(np.exp(1j * np.asarray(a)))


@pytest.mark.parametrize(("z0", "params"), [
    ([2.0, 2.1, 0.0, 0.0], P),
    ([0.4, -0.9, 1.5, -2.0], {"m1": 2.0, "m2": 0.5, "l1": 1.2, "l2": 0.6, "g": 9.81}),
])
def test_cartesian_model_follows_the_angle_equations(z0, params):
    # Two formulations of one physics: bobs held by rod tensions vs Lagrange's equations in the angles.
    run = simulate_double_pendulum(*z0, **params, t_end=4.0, n_frames=81)
    ref = simulate(double_pendulum_rhs, (0.0, 4.0), z0, params, t_eval=run.t, method="DOP853",
                   rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(_wrap(run.theta1 - ref.z[:, 0]), 0.0, atol=1e-7)
    np.testing.assert_allclose(_wrap(run.theta2 - ref.z[:, 1]), 0.0, atol=1e-7)


def test_energy_and_rod_lengths_are_kept():
    run = simulate_double_pendulum(math.radians(120), math.radians(120), t_end=20.0)
    assert run.energy_drift < 1e-8
    assert run.length_error < 1e-8


def test_initial_state_has_the_energy_of_the_angle_formula():
    z = np.array([0.7, -1.9, 1.1, -0.4])
    s = cartesian_state(*z, P["l1"], P["l2"])
    kinetic = 0.5 * P["m1"] * (s[4] ** 2 + s[5] ** 2) + 0.5 * P["m2"] * (s[6] ** 2 + s[7] ** 2)
    potential = P["g"] * (P["m1"] * s[1] + P["m2"] * s[3])
    assert kinetic + potential == pytest.approx(double_pendulum_energy(z, P), rel=1e-12)
    assert math.hypot(s[0], s[1]) == pytest.approx(1.0) and math.hypot(s[2] - s[0], s[3] - s[1]) == pytest.approx(1.0)


def test_twin_starts_1e_9_apart_separate_exponentially():
    a = simulate_double_pendulum(math.radians(120), math.radians(120))
    b = simulate_double_pendulum(math.radians(120) + 1e-9, math.radians(120))
    sep = separation(a, b)
    assert sep[0] == pytest.approx(1e-9, rel=1e-3)
    assert sep.max() > 0.5  # order one within 20 s
    # Growth, not noise: the log-separation climbs by orders of magnitude in the first 10 s.
    early = np.log10(sep[(a.t > 0.5) & (a.t < 10.0)])
    assert early[-20:].mean() - early[:20].mean() > 3.0


def test_small_swing_does_not_separate():
    # Near the bottom the motion is a sum of two normal modes: nothing grows exponentially.
    a = simulate_double_pendulum(0.05, 0.05)
    b = simulate_double_pendulum(0.05 + 1e-9, 0.05)
    assert separation(a, b).max() < 1e-7


def test_trail_is_the_last_frames_of_the_second_bob():
    run = simulate_double_pendulum(1.0, 1.0, t_end=2.0, n_frames=41)
    x, y = run.trail(10, 4)
    np.testing.assert_array_equal(x, run.x2[7:11])
    np.testing.assert_array_equal(y, run.y2[7:11])
    assert run.trail(2, 30)[0].size == 3


def test_bad_input_raises_value_error():
    with pytest.raises(ValueError, match="m2"):
        simulate_double_pendulum(1.0, 1.0, m2=0.0)
    with pytest.raises(ValueError, match="theta1"):
        simulate_double_pendulum(float("nan"), 1.0)


def test_the_view_builds_and_follows_its_sliders():
    from dyncourse.widgets import double_pendulum_animator

    w = double_pendulum_animator(theta1_deg=90.0, theta2_deg=90.0)
    first = w.run
    assert first is not None and w.separation[0] == pytest.approx(1e-9, rel=1e-3)
    w.length2.value = 0.5
    w.update()
    assert w.run is not first and max(np.hypot(w.run.x2 - w.run.x1, w.run.y2 - w.run.y1)) == pytest.approx(0.5)
    w.frame.value = 100
    assert list(w._bobs.x) == [w.run.x1[100], w.run.x2[100]]


@pytest.mark.browser
@pytest.mark.slow
def test_the_animator_renders_and_plays_in_jupyterlab(open_widget_notebook):
    page = open_widget_notebook("double-pendulum", ["from dyncourse.widgets import double_pendulum_animator",
                                                    "w = double_pendulum_animator()\nw"],
                                wait_for=".dc-double-readout")
    page.locator(".dc-double-pendulum svg").first.wait_for(state="visible")
    assert "separation reaches 0.01 rad after" in page.locator(".dc-double-readout").first.inner_text()
    page.shot("double-pendulum-initial")
    page.locator(".dc-double-pendulum .widget-play button").first.click()  # play
    page.wait_for_function(
        "() => !document.querySelector('.dc-double-frame').innerText.startsWith('t = 0.00 s')", timeout=30_000)
    page.shot("double-pendulum-playing")
    assert page.console_errors == []

"""The pendulum explorer's model against closed forms and the course's reference answers.

The model integrates the bob in Cartesian coordinates with the string as a constraint force; the references
are the Jacobi elliptic solution, the elliptic-integral period, and the course's polar ``pendulum_rhs``,
``pendulum_tension`` and ``pendulum_period``.
"""

from __future__ import annotations

import ast
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp
from scipy.special import ellipj, ellipk

from course.pendulum import pendulum_period, pendulum_rhs, pendulum_tension
from dyncourse.simulate import simulate
from dyncourse.widgets import pendulum_model
from dyncourse.widgets.pendulum_model import METHODS, exact_period, separatrix, simulate_pendulum, small_angle_period

G, L = 9.81, 1.0


def elliptic_theta(t, theta0, g=G, l=L):
    """Exact release from rest: sin(theta/2) = k cd(omega0 t | k^2), k = sin(theta0/2)."""
    k = math.sin(theta0 / 2)
    sn, cn, dn, _ = ellipj(math.sqrt(g / l) * np.asarray(t), k * k)
    return 2.0 * np.arcsin(k * cn / dn)


@pytest.mark.parametrize("theta0", [0.3, 1.2, 2.6])
def test_trajectory_matches_the_jacobi_elliptic_solution(theta0):
    run = simulate_pendulum(theta0, rtol=1e-10, method="DOP853")
    np.testing.assert_allclose(run.theta, elliptic_theta(run.t, theta0), atol=1e-7)


def test_trajectory_matches_simulate_with_the_same_settings():
    run = simulate_pendulum(1.0, l=0.7, rtol=1e-6, method="RK45")
    ref = simulate(pendulum_rhs, (0.0, run.t[-1]), [1.0, 0.0], {"g": G, "l": 0.7}, t_eval=run.t,
                   rtol=1e-11, atol=1e-12, method="DOP853")
    np.testing.assert_allclose(run.theta, ref["z0"], atol=2e-5)
    np.testing.assert_allclose(run.thetadot, ref["z1"], atol=1e-4)


@pytest.mark.parametrize("theta0", [0.05, 0.8, math.pi / 2, 2.5, 3.0])
def test_simulated_period_matches_the_elliptic_integral(theta0):
    run = simulate_pendulum(theta0, rtol=1e-10, method="DOP853")
    assert run.period == pytest.approx(run.period_exact, rel=1e-8)
    assert run.period == pytest.approx(pendulum_period(theta0, {"g": G, "l": L}), rel=1e-8)


@pytest.mark.parametrize("theta0", [0.1, 1.0, 2.0, 3.1])
def test_exact_period_equals_the_period_integral(theta0):
    # T = 4 sqrt(l/g) int_0^{pi/2} dphi / sqrt(1 - k^2 sin^2 phi), evaluated by quadrature, not ellipk.
    k2 = math.sin(theta0 / 2) ** 2
    integral, _ = quad(lambda phi: 1.0 / math.sqrt(1.0 - k2 * math.sin(phi) ** 2), 0.0, math.pi / 2,
                       epsabs=1e-13, epsrel=1e-13)
    assert exact_period(theta0, G, L) == pytest.approx(4.0 * math.sqrt(L / G) * integral, rel=1e-11)


def test_period_readouts_have_the_right_limits():
    t0 = 2 * math.pi * math.sqrt(L / G)
    assert small_angle_period(G, L) == pytest.approx(2.006066680710647, rel=1e-12)
    # Series T = T0 (1 + theta0^2/16 + 11 theta0^4/3072 + ...) for small amplitudes.
    for theta0 in (0.05, 0.1, 0.2):
        series = t0 * (1 + theta0**2 / 16 + 11 * theta0**4 / 3072)
        assert exact_period(theta0, G, L) == pytest.approx(series, rel=2e-7)
    assert exact_period(math.pi, G, L) == math.inf
    # The guide's release from the horizontal: 1.18034 times the small-angle period.
    assert exact_period(math.pi / 2, G, L) / t0 == pytest.approx(2 * ellipk(0.5) / math.pi, rel=1e-12)
    assert exact_period(math.pi / 2, G, L) / t0 == pytest.approx(1.18034060, rel=1e-8)


def test_separatrix_has_the_energy_of_the_inverted_pendulum():
    theta, thetadot = separatrix(G, 0.5)
    energy = 0.5 * 0.5 * thetadot**2 - G * np.cos(theta)  # per unit m l
    np.testing.assert_allclose(energy, G, rtol=1e-12)


def test_tension_matches_the_energy_integral():
    # Energy from rest at theta0 gives l thetadot^2 = 2 g (cos theta - cos theta0), so
    # T = m g cos theta + m l thetadot^2 = m g (3 cos theta - 2 cos theta0).
    theta0, m = 1.3, 0.3
    run = simulate_pendulum(theta0, m=m, rtol=1e-10, method="DOP853")
    np.testing.assert_allclose(run.tension, m * G * (3 * np.cos(run.theta) - 2 * math.cos(theta0)), atol=1e-6)


def test_looser_tolerance_drifts_more():
    tight = simulate_pendulum(2.0, rtol=1e-9)
    loose = simulate_pendulum(2.0, rtol=1e-3)
    assert loose.energy_drift > 100 * tight.energy_drift
    assert abs(loose.period - loose.period_exact) > abs(tight.period - tight.period_exact)
    assert loose.nfev < tight.nfev


@pytest.mark.parametrize("method", METHODS)
def test_every_offered_method_gets_the_period(method):
    run = simulate_pendulum(1.0, rtol=1e-8, method=method)
    assert run.method == method
    assert run.period == pytest.approx(exact_period(1.0, G, L), rel=1e-5)


def test_extreme_amplitudes_give_messages_not_exceptions():
    rest = simulate_pendulum(0.0)
    assert math.isnan(rest.period) and "rest" in rest.message
    np.testing.assert_array_equal(rest.theta, 0.0)
    inverted = simulate_pendulum(math.pi)
    assert inverted.period_exact == math.inf and "infinite" in inverted.message
    np.testing.assert_allclose(inverted.theta, math.pi, atol=1e-6)  # balanced: rounding barely moves it
    over = simulate_pendulum(2.0)
    assert "slack" in over.message  # released above the horizontal the string would go slack
    assert simulate_pendulum(1.0).message == ""
    # A loose tolerance near the separatrix can carry the bob over the top: said, not hidden.
    over_top = simulate_pendulum(math.pi - 1e-6, rtol=1e-2)
    assert np.max(np.abs(over_top.step_theta)) > math.pi and "over the top" in over_top.message


def test_invalid_inputs_raise_clear_errors():
    with pytest.raises(ValueError, match="theta0"):
        simulate_pendulum(4.0)
    with pytest.raises(ValueError, match="method"):
        simulate_pendulum(1.0, method="ode45")
    with pytest.raises(ValueError, match="l"):
        simulate_pendulum(1.0, l=0.0)


def test_view_updates_marks_in_place_and_survives_extremes():
    from dyncourse.widgets import pendulum_explorer

    w = pendulum_explorer(amplitude_deg=30.0)
    marks = [list(f.marks) for f in (w.bob_figure, w.phase_figure, w.time_figure)]
    assert w.run.period == pytest.approx(exact_period(math.radians(30.0), G, L), rel=1e-4)
    for amplitude, rtol, method, note in ((180.0, 1e-2, "RK23", "infinite"), (0.0, 1e-10, "DOP853", "rest"),
                                          (179.0, 1e-2, "BDF", "slack")):
        w.amplitude.value, w.rtol.value, w.method.value = amplitude, rtol, method
        w.update()
        assert w.run.theta0 == pytest.approx(math.radians(amplitude))
        assert note in w.message.text
    w.length.value = w.length.max
    w.frame.value = w.frame.max
    w.update()
    assert [list(f.marks) for f in (w.bob_figure, w.phase_figure, w.time_figure)] == marks
    x_bob = w._bob.x[0]
    assert x_bob == pytest.approx(w.length.value * math.sin(w.run.theta[-1]))


def _course_reference(theta0, g, l, m, t_eval):
    """The course's polar equation of motion, solved tightly, and its tension along the way."""
    ref = solve_ivp(pendulum_rhs, (0.0, t_eval[-1]), [theta0, 0.0], args=({"g": g, "l": l},), t_eval=t_eval,
                    method="DOP853", rtol=1e-12, atol=1e-12)
    tension = np.array([pendulum_tension(z, {"g": g, "l": l, "m": m}) for z in ref.y.T])
    return ref.y[0], ref.y[1], tension


@pytest.mark.parametrize(("theta0", "g", "l", "m"), [(0.2, 9.81, 1.0, 0.3), (-1.1, 9.81, 0.35, 2.0),
                                                      (2.2, 3.7, 4.0, 0.05), (2.9, 24.0, 0.1, 10.0)])
def test_cartesian_model_matches_the_course_polar_reference(theta0, g, l, m):
    # Angle, rate and string tension at every frame, and the period, agree with solve_ivp on the course's
    # pendulum_rhs / pendulum_tension / pendulum_period to well inside the tolerance asked for.
    run = simulate_pendulum(theta0, g=g, l=l, m=m, rtol=1e-10, method="DOP853")
    theta, thetadot, tension = _course_reference(theta0, g, l, m, run.t)
    omega0 = math.sqrt(g / l)
    np.testing.assert_allclose(run.theta, theta, rtol=0, atol=1e-7)
    np.testing.assert_allclose(run.thetadot, thetadot, rtol=0, atol=1e-7 * omega0)
    np.testing.assert_allclose(run.tension, tension, rtol=0, atol=1e-7 * m * g)
    np.testing.assert_allclose(run.step_theta, np.interp(run.step_t, run.t, theta), atol=0.05 * abs(theta0))
    assert run.period == pytest.approx(pendulum_period(theta0, {"g": g, "l": l}), rel=1e-8)
    assert run.energy_drift < 1e-8


@pytest.mark.parametrize("method", METHODS)
def test_every_method_follows_the_course_reference(method):
    # At a moderate tolerance each solver (the implicit ones with the closed-form Jacobian) stays on the
    # reference trajectory to a few times the tolerance; the readouts are the old ones to that accuracy.
    run = simulate_pendulum(1.2, l=0.8, rtol=1e-7, method=method)
    theta, thetadot, tension = _course_reference(1.2, 9.81, 0.8, 0.3, run.t)
    np.testing.assert_allclose(run.theta, theta, atol=2e-5)
    np.testing.assert_allclose(run.tension, tension, atol=2e-5 * 0.3 * 9.81)
    assert run.period == pytest.approx(exact_period(1.2, 9.81, 0.8), rel=2e-6)
    assert run.energy_drift < 1e-5


def test_closed_form_jacobian_matches_finite_differences():
    rng = np.random.default_rng(7)
    p = {"g": 9.81, "l": 0.7, "m": 0.3}
    for _ in range(20):
        angle, rate = rng.uniform(-3.0, 3.0), rng.uniform(-6.0, 6.0)
        radius = 0.7 * (1.0 + rng.uniform(-0.05, 0.05))  # off the circle too: the Baumgarte terms count
        s = np.array([radius * math.sin(angle), -radius * math.cos(angle),
                      0.7 * rate * math.cos(angle) + rng.normal(0, 0.2), 0.7 * rate * math.sin(angle)])
        h = 1e-6
        numeric = np.column_stack([(pendulum_model._cartesian_rhs(0.0, s + h * e, p)
                                    - pendulum_model._cartesian_rhs(0.0, s - h * e, p)) / (2 * h)
                                   for e in np.eye(4)])
        np.testing.assert_allclose(pendulum_model._cartesian_jacobian(0.0, s, p), numeric, rtol=1e-6, atol=1e-6)


def test_cartesian_right_hand_side_is_newtons_law_for_the_bob():
    # On the circle, the acceleration is the polar one: tangential -g sin(theta), centripetal l thetadot^2.
    p = {"g": 9.81, "l": 1.3, "m": 0.3}
    for theta, rate in ((0.4, 1.1), (-2.0, -0.3), (3.0, 2.5)):
        e_r = np.array([math.sin(theta), -math.cos(theta)])
        e_t = np.array([math.cos(theta), math.sin(theta)])
        s = np.concatenate([1.3 * e_r, 1.3 * rate * e_t])
        a = pendulum_model._cartesian_rhs(0.0, s, p)[2:]
        thetaddot = pendulum_rhs(0.0, [theta, rate], p)[1]
        assert a @ e_t == pytest.approx(1.3 * thetaddot, abs=1e-12)
        assert a @ e_r == pytest.approx(-1.3 * rate**2, abs=1e-12)


def test_angle_is_continued_through_whole_turns():
    # Carried over the top by a loose tolerance, theta keeps growing instead of jumping back by 2 pi.
    run = simulate_pendulum(math.pi - 1e-6, rtol=1e-2)
    assert np.max(np.abs(run.theta)) > 2 * math.pi
    assert np.max(np.abs(np.diff(run.theta))) < 1.0
    assert np.max(np.abs(np.diff(run.step_theta))) < math.pi
    np.testing.assert_allclose(np.sin(run.theta), run.bob[0] / run.l, atol=1e-12)


@pytest.mark.parametrize("name", ["pendulum_model.py", "pendulum.py"])
def test_runtime_module_imports_no_instructor_code(name):
    path = Path(pendulum_model.__file__).with_name(name)
    for node in ast.walk(ast.parse(path.read_text())):
        modules = ([a.name for a in node.names] if isinstance(node, ast.Import)
                   else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
        assert not any(mod.split(".")[0] in ("course", "autograder") for mod in modules), (name, modules)

"""The pendulum checked against the elliptic-integral period, energy conservation and a sympy derivation."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from scipy.special import ellipk

from autograder.misconceptions import ch00_simulation as wrong
from course.pendulum import (
    PENDULUM,
    pendulum_energy,
    pendulum_jacobian,
    pendulum_period,
    pendulum_rhs,
    pendulum_tension,
)
from dyncourse.simulate import Event, simulate

P = {"g": 9.81, "l": 1.0, "m": 0.3}  # the guide's values


def exact_period(theta0, g, l):
    """T = 4 sqrt(l/g) K(m), m = k^2 = sin^2(theta0/2) (scipy's ellipk takes the parameter m)."""
    return 4.0 * math.sqrt(l / g) * float(ellipk(math.sin(theta0 / 2.0) ** 2))


@pytest.fixture(scope="module")
def lagrange_rhs():
    """thetaddot derived independently: Lagrange's equation for a bob at (l sin th, -l cos th)."""
    t, g, l, m = sp.symbols("t g l m", positive=True)
    th = sp.Function("theta")(t)
    x, y = l * sp.sin(th), -l * sp.cos(th)
    lagrangian = m * (x.diff(t) ** 2 + y.diff(t) ** 2) / 2 - m * g * y
    eom = sp.diff(lagrangian.diff(th.diff(t)), t) - lagrangian.diff(th)
    thdd = sp.solve(eom, th.diff(t, 2))[0]
    a, b = sp.symbols("a b")
    expr = thdd.subs(th.diff(t), b).subs(th, a)
    return sp.lambdify((a, b, g, l), expr, "math")


# --- the right-hand side -------------------------------------------------------------------------------


def test_rhs_matches_lagrange_equation(lagrange_rhs):
    rng = np.random.default_rng(0)
    for _ in range(50):
        z, p = PENDULUM.sample(rng)
        got = pendulum_rhs(0.0, z, p)
        assert got.shape == (2,) and got.dtype == float
        assert got[0] == z[1]
        assert got[1] == pytest.approx(lagrange_rhs(z[0], z[1], p["g"], p["l"]), rel=1e-12, abs=1e-12)


def test_rhs_hand_values():
    assert pendulum_rhs(0.0, [math.pi / 2, 0.7], P) == pytest.approx([0.7, -9.81])
    assert pendulum_rhs(0.0, [0.0, 0.0], P) == pytest.approx([0.0, 0.0])  # hanging at rest stays there
    assert pendulum_rhs(0.0, [-math.pi / 6, 0.0], {"g": 9.81, "l": 2.0}) == pytest.approx([0.0, 9.81 / 4])


def test_jacobian_matches_finite_differences():
    rng = np.random.default_rng(1)
    h = 1e-6
    for _ in range(10):
        z, p = PENDULUM.sample(rng)
        jac = pendulum_jacobian(0.0, z, p)
        fd = np.column_stack(
            [(pendulum_rhs(0.0, z + h * e, p) - pendulum_rhs(0.0, z - h * e, p)) / (2 * h) for e in np.eye(2)]
        )
        np.testing.assert_allclose(jac, fd, rtol=1e-7, atol=1e-7)


# --- the period ----------------------------------------------------------------------------------------


@pytest.mark.parametrize("degrees", [1, 10, 30, 60, 90, 120, 150, 170])
def test_period_matches_elliptic_integral(degrees):
    theta0 = math.radians(degrees)
    assert pendulum_period(theta0, P) == pytest.approx(exact_period(theta0, 9.81, 1.0), rel=1e-8)


@pytest.mark.parametrize(("theta0", "g", "l"), [(-1.2, 9.81, 1.0), (2.5, 1.62, 0.4), (0.3, 24.8, 3.0)])
def test_period_other_parameters_and_negative_release(theta0, g, l):
    assert pendulum_period(theta0, {"g": g, "l": l}) == pytest.approx(exact_period(theta0, g, l), rel=1e-8)


def test_small_amplitude_limit():
    # T = 2 pi sqrt(l/g) (1 + theta0^2/16 + ...): at 1e-3 rad the correction is 6e-8.
    assert pendulum_period(1e-3, P) == pytest.approx(2 * math.pi * math.sqrt(1.0 / 9.81), rel=1e-7)


def test_period_grows_without_bound_towards_the_top():
    periods = [pendulum_period(math.pi - d, P) for d in (1e-1, 1e-2, 1e-3)]
    assert periods[0] < periods[1] < periods[2]
    # near the top T ~ 4 sqrt(l/g) ln(8 / (pi - theta0)): each factor 10 adds 4 sqrt(l/g) ln 10
    step = 4 * math.sqrt(1 / 9.81) * math.log(10)
    assert periods[2] - periods[1] == pytest.approx(step, rel=1e-3)


# --- tension and energy along a simulated swing --------------------------------------------------------


@pytest.fixture(scope="module")
def swing():
    z0 = [1.1, 2.0]  # not from rest, so both terms of the tension matter
    return z0, simulate(pendulum_rhs, (0, 10), z0, P, method="DOP853", rtol=1e-11, atol=1e-12,
                        t_eval=np.linspace(0, 10, 401), state_names=PENDULUM.state_names)


def test_tension_matches_energy_along_trajectory(swing):
    z0, res = swing
    m, g, l = P["m"], P["g"], P["l"]
    # thetadot^2 from energy conservation: l thetadot^2 / 2 - g cos(theta) = const
    thetadot_sq = z0[1] ** 2 + 2 * g / l * (np.cos(res["theta"]) - math.cos(z0[0]))
    expected = m * g * np.cos(res["theta"]) + m * l * thetadot_sq
    got = np.array([pendulum_tension(z, P) for z in res.z])
    np.testing.assert_allclose(got, expected, rtol=1e-8)


def test_tension_equals_bob_acceleration_balance(swing):
    # Independent of the formula: T e_r = m g - m a along the string, a from differentiating the trajectory.
    _, res = swing
    m, g, l = P["m"], P["g"], P["l"]
    th, thd = res["theta"], res["thetadot"]
    thdd = np.array([pendulum_rhs(0.0, z, P)[1] for z in res.z])
    # bob acceleration in Cartesian components, x = l sin th, y = -l cos th
    ax = l * (thdd * np.cos(th) - thd**2 * np.sin(th))
    ay = l * (thdd * np.sin(th) + thd**2 * np.cos(th))
    e_r = np.stack([np.sin(th), -np.cos(th)], axis=1)  # from the pivot to the bob
    tension = -np.einsum("ij,ij->i", m * np.stack([ax, ay], axis=1) - m * np.array([0.0, -g]), e_r)
    np.testing.assert_allclose([pendulum_tension(z, P) for z in res.z], tension, rtol=1e-10, atol=1e-12)


def test_release_from_horizontal_pulls_three_times_the_weight_at_the_bottom():
    def bottom(t, z, p):
        return z[0]

    at_bottom = Event(bottom, terminal=True, direction=-1)
    res = simulate(pendulum_rhs, (0, 5), [math.pi / 2, 0.0], P, events=at_bottom, rtol=1e-11, atol=1e-12)
    assert pendulum_tension(res.z_events["bottom"][0], P) == pytest.approx(3 * 0.3 * 9.81, rel=1e-9)


def test_energy_invariant_drift_is_small(swing):
    _, res = swing
    energy = PENDULUM.invariant_values(res.z, P)["energy"]
    assert np.ptp(energy) / abs(energy[0]) < 1e-9
    assert energy[0] == pytest.approx(pendulum_energy(res.z[0], P))
    assert energy[0] == pytest.approx(0.5 * 0.3 * 2.0**2 - 0.3 * 9.81 * math.cos(1.1))


def test_string_goes_slack_when_released_above_horizontal():
    # Released from rest at 120 deg, T = m g cos(120 deg) = -m g / 2 < 0: a string cannot push, so the bob
    # falls off the circle and the pendulum equation stops describing it (a rod would be fine).
    assert pendulum_tension([math.radians(120), 0.0], P) == pytest.approx(-0.5 * 0.3 * 9.81)
    t = np.linspace(0, 1, 101)
    res = simulate(pendulum_rhs, (0, 1), [math.radians(120), 0.0], P, t_eval=t, rtol=1e-9)
    tension = np.array([pendulum_tension(z, P) for z in res.z])
    assert tension[0] < 0 and tension.max() > 0  # slack at first, taut again only later on the circle
    # Released below the horizontal it stays taut: T = m g (3 cos th - 2 cos th0) >= m g cos th0 > 0.
    t = np.linspace(0, 5, 201)
    res = simulate(pendulum_rhs, (0, 5), [math.radians(80), 0.0], P, t_eval=t, rtol=1e-9)
    assert min(pendulum_tension(z, P) for z in res.z) > 0


# --- the model description -----------------------------------------------------------------------------


def test_model_description():
    assert PENDULUM.state_names == ("theta", "thetadot")
    assert PENDULUM.defaults() == P
    assert [s.unit for s in PENDULUM.states] == ["rad", "rad/s"]
    assert PENDULUM.rhs is pendulum_rhs and "pivot" in PENDULUM.sketch
    rng = np.random.default_rng(2)
    for _ in range(200):
        z, p = PENDULUM.sample(rng)
        assert abs(z[0]) < 3.0 and np.all(np.isfinite(pendulum_rhs(0.0, z, p)))
        assert set(p) == {"g", "l", "m"}


# --- bad input -----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: pendulum_rhs(0.0, [1.0], P), "state z must have 2 components"),
        (lambda: pendulum_rhs(0.0, [1.0, 2.0, 3.0], P), "state z must have 2 components"),
        (lambda: pendulum_rhs(0.0, [float("nan"), 0.0], P), "non-finite components: theta"),
        (lambda: pendulum_rhs(0.0, [1.0, 0.0], {"g": 9.81}), "parameter 'l' is missing"),
        (lambda: pendulum_rhs(0.0, [1.0, 0.0], {"g": 9.81, "l": -1.0}), "parameter 'l' must be positive"),
        (lambda: pendulum_tension([1.0, 0.0], {**P, "m": 0.0}), "parameter 'm' must be positive"),
        (lambda: pendulum_tension([1.0, 0.0], {"g": 9.81, "l": 1.0}), "parameter 'm' is missing"),
        (lambda: pendulum_period(0.0, P), "theta0 must satisfy"),
        (lambda: pendulum_period(math.pi, P), "theta0 must satisfy"),
        (lambda: pendulum_period(float("inf"), P), "theta0 must be finite"),
        (lambda: pendulum_period(1.0, {"g": 0.0, "l": 1.0}), "parameter 'g' must be positive"),
    ],
)
def test_bad_input_raises_value_error(call, message):
    with pytest.raises(ValueError, match=message):
        call()


# --- the catalogued misconceptions differ from the reference -------------------------------------------


def test_every_misconception_is_distinguishable():
    z, t = np.array([1.2, 0.8]), 0.0
    for mc in (wrong.rhs_cos_for_sin, wrong.rhs_gravity_sign, wrong.rhs_g_times_l, wrong.rhs_small_angle,
               wrong.rhs_swapped):
        p = {"g": 9.81, "l": 2.0}
        assert not np.allclose(mc(t, z, p), pendulum_rhs(t, z, p), rtol=1e-3), mc.name
    for mc in (wrong.tension_no_centripetal, wrong.tension_centripetal_sign, wrong.tension_sin_for_cos,
               wrong.tension_thetadot_not_squared):
        assert mc(z, P) != pytest.approx(pendulum_tension(z, P), rel=1e-3), mc.name
    for mc in (wrong.period_small_angle, wrong.period_half, wrong.period_quarter, wrong.period_g_over_l):
        p = {"g": 9.81, "l": 2.0}
        assert mc(2.0, p) != pytest.approx(pendulum_period(2.0, p), rel=1e-3), mc.name
        assert mc.errata is None


# --- the guide's MATLAB programs, ported ------------------------------------------------------------------


def test_the_name_of_the_returned_value_does_not_matter():
    # Erratum ch00:8: the solver uses whatever the function returns; the output's name is local.
    def derivatives_function(t, z, p):
        derivatives = [z[1], -p["g"] / p["l"] * math.sin(z[0])]
        return derivatives

    def f(t, z, p):
        res = [z[1], -p["g"] / p["l"] * math.sin(z[0])]
        return res

    runs = [simulate(fn, (0.0, 3.0), [1.0, 0.0], P, t_eval=np.linspace(0, 3, 31), rtol=1e-10, atol=1e-12)
            for fn in (derivatives_function, f, lambda t, z, p: pendulum_rhs(t, z, p))]
    for run in runs[1:]:
        np.testing.assert_array_equal(run.z, runs[0].z)


GUIDE_SCRIPT_FUNCTION = """
def pendulum(t, Z):
    tdot = Z[1]
    tddot = -g * math.sin(Z[0]) / l
    return [tdot, tddot]
"""


def test_a_function_with_its_own_workspace_needs_g_and_l_passed_in():
    # Erratum ch00:9: the guide's 6.2 function reads g and l that only the script defines.  A MATLAB
    # local function has its own workspace; modelled here by defining it where g and l do not exist.
    workspace = {"math": math}
    exec(GUIDE_SCRIPT_FUNCTION, workspace)
    with pytest.raises(NameError, match="'g'"):
        simulate(lambda t, z, p: workspace["pendulum"](t, z), (0.0, 1.0), [math.pi / 2, 0.0])
    # In Python the same function at module level would read globals: it "works", and a later change of l
    # changes it without a trace.  Passing the parameters in removes the hidden dependency.
    workspace.update(g=9.81, l=1.0)
    before = simulate(lambda t, z, p: workspace["pendulum"](t, z), (0.0, 1.0), [math.pi / 2, 0.0]).z[-1]
    workspace["l"] = 2.0
    after = simulate(lambda t, z, p: workspace["pendulum"](t, z), (0.0, 1.0), [math.pi / 2, 0.0]).z[-1]
    assert not np.allclose(before, after)
    passed_in = simulate(pendulum_rhs, (0.0, 1.0), [math.pi / 2, 0.0], {"g": 9.81, "l": 1.0}).z[-1]
    np.testing.assert_allclose(passed_in, before, rtol=1e-12)

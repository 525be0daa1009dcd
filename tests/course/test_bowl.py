"""The particle in a spherical bowl: Lagrange's equations, two integrals, conical motion, normal force."""

import math

import numpy as np
import pytest
import sympy as sp

from autograder.misconceptions import Misconception
from autograder.misconceptions import ch01_coordinates as catalogue
from course.bowl import BOWL, bowl_normal_force, bowl_position, bowl_rhs
from dyncourse.simulate import simulate

P = {"g": 9.81, "R": 0.5}


@pytest.fixture(scope="module")
def lagrange_accelerations():
    """phiddot, thetaddot from Lagrange's equations for a point on the sphere, written in Cartesian form."""
    t, g, R = sp.symbols("t g R", positive=True)
    phi, theta = sp.Function("phi")(t), sp.Function("theta")(t)
    pos = R * sp.Matrix([sp.sin(phi) * sp.cos(theta), sp.sin(phi) * sp.sin(theta), -sp.cos(phi)])
    L = pos.diff(t).dot(pos.diff(t)) / 2 - g * pos[2]
    eqs = [sp.diff(L.diff(q.diff(t)), t) - L.diff(q) for q in (phi, theta)]
    sol = sp.solve(eqs, [phi.diff(t, 2), theta.diff(t, 2)], dict=True)[0]
    a, b, c, d = sp.symbols("a b c d")
    reps = [(phi.diff(t), c), (theta.diff(t), d), (phi, a), (theta, b)]
    return sp.lambdify((a, b, c, d, g, R), [sol[phi.diff(t, 2)].subs(reps), sol[theta.diff(t, 2)].subs(reps)])


def test_rhs_matches_lagrange(lagrange_accelerations):
    rng = np.random.default_rng(11)
    for _ in range(20):
        z, p = BOWL.sample(rng)
        got = bowl_rhs(0.0, z, p)
        np.testing.assert_allclose(got[:2], z[2:], rtol=0, atol=0)
        truth = lagrange_accelerations(*z, p["g"], p["R"])
        np.testing.assert_allclose(got[2:], truth, rtol=1e-12, atol=1e-12)


def _run(z0, t_end, p=P, **kw):
    return simulate(bowl_rhs, (0.0, t_end), z0, p, method="DOP853", rtol=1e-11, atol=1e-12,
                    state_names=BOWL.state_names, **kw)


def test_energy_and_angular_momentum_conserved_over_a_long_run():
    z0 = [0.9, 0.0, 1.5, 3.0]
    res = _run(z0, 40.0)
    assert res.success
    inv = BOWL.invariant_values(res.z, P)
    for name in ("energy", "angular_momentum_z"):
        drift = np.max(np.abs(inv[name] - inv[name][0])) / abs(inv[name][0])
        assert drift < 1e-8, (name, drift)
    # The motion is far from trivial: phi swings through a wide range.
    assert np.ptp(res["phi"]) > 0.3


def test_conical_motion_at_the_analytic_rate():
    """phidot = 0 and thetadot^2 = g / (R cos(phi)): phi stays put and theta turns uniformly."""
    phi0 = 0.7
    w = math.sqrt(P["g"] / (P["R"] * math.cos(phi0)))
    res = _run([phi0, 0.0, 0.0, w], 20.0, t_eval=np.linspace(0, 20, 201))
    np.testing.assert_allclose(res["phi"], phi0, atol=1e-9)
    np.testing.assert_allclose(res["theta"], w * res.t, rtol=1e-9)
    # 1 % off that rate, phi wanders by much more.
    off = _run([phi0, 0.0, 0.0, 1.01 * w], 5.0)
    assert np.ptp(off["phi"]) > 1e-3


def test_small_oscillation_about_the_conical_orbit():
    """Linearising about the circular orbit with fixed angular momentum gives
    omega^2 = g (1 + 3 cos^2 phi0) / (R cos phi0); near the bottom that is 2 sqrt(g/R), twice the
    pendulum frequency, as for an isotropic oscillator's radius."""
    phi0, eps = 0.6, 1e-5
    w = math.sqrt(P["g"] / (P["R"] * math.cos(phi0)))
    omega = math.sqrt(P["g"] * (1 + 3 * math.cos(phi0) ** 2) / (P["R"] * math.cos(phi0)))

    def up_crossing(t, z, p):
        return z[2]

    up_crossing.direction = -1  # phidot falls through 0: phi at a maximum
    res = _run([phi0 + eps, 0.0, 0.0, w * math.sin(phi0) ** 2 / math.sin(phi0 + eps) ** 2], 10.0,
               events=up_crossing)
    maxima = res.t_events["up_crossing"]
    period = np.mean(np.diff(maxima))
    assert period == pytest.approx(2 * math.pi / omega, rel=1e-6)


def test_normal_force_is_the_constraint_force():
    """Along a trajectory, m a - m g (from finite differences of the Cartesian path) must point at the centre
    with the magnitude bowl_normal_force gives: no tangential force, so the equations are frictionless."""
    res = _run([1.0, 0.3, -0.8, 2.5], 3.0, dense_output=True)
    h = 1e-4
    for tt in np.linspace(0.2, 2.8, 9):
        x = [bowl_position(res.sol(tt + k * h), P) for k in (-2, -1, 0, 1, 2)]
        acc = (-x[0] + 16 * x[1] - 30 * x[2] + 16 * x[3] - x[4]) / (12 * h * h)
        force = acc - np.array([0.0, 0.0, -P["g"]])  # per unit mass
        inward = -x[2] / P["R"]
        N = bowl_normal_force(res.sol(tt), P)
        np.testing.assert_allclose(force, N * inward, atol=2e-5 * abs(N))
        assert N > 0


def test_normal_force_in_conical_motion():
    phi0 = 0.9
    w = math.sqrt(P["g"] / (P["R"] * math.cos(phi0)))
    # Vertical balance: N cos(phi) = g.
    assert bowl_normal_force([phi0, 0, 0, w], P) == pytest.approx(P["g"] / math.cos(phi0), rel=1e-14)


def test_singular_at_the_bottom():
    with pytest.raises(ValueError, match="phi") as info:
        bowl_rhs(0.0, [0.0, 0.2, 0.1, 1.0], P)
    assert "bottom" in str(info.value)
    with pytest.raises(ValueError, match="singular"):
        bowl_rhs(0.0, [math.pi, 0.2, 0.1, 1.0], P)


def test_sampler_keeps_away_from_the_bottom():
    rng = np.random.default_rng(5)
    for _ in range(200):
        z, p = BOWL.sample(rng)
        assert 0.1 < z[0] < math.pi / 2 and abs(z[3]) > 0
        assert np.all(np.isfinite(bowl_rhs(0, z, p)))


@pytest.mark.parametrize(
    "z, p, name",
    [
        ([1.0, 0.0, 0.0], P, "state z"),
        ([1.0, 0.0, 0.0, 1.0], {"g": 9.81, "R": -0.5}, "R"),
        ([1.0, 0.0, 0.0, 1.0], {"g": 9.81}, "R"),
        ([1.0, 0.0, float("nan"), 1.0], P, "phidot"),
    ],
)
def test_bad_input_names_the_parameter(z, p, name):
    with pytest.raises(ValueError, match=name):
        bowl_rhs(0.0, z, p)


def test_misconceptions_are_wrong():
    found = [m for m in vars(catalogue).values() if isinstance(m, Misconception) and m.function == "bowl_rhs"]
    assert len(found) >= 2
    rng = np.random.default_rng(9)
    for m in found:
        z, p = BOWL.sample(rng)
        right, wrong = bowl_rhs(0, z, p), np.asarray(m(0, z.copy(), dict(p)), dtype=float)
        assert np.max(np.abs(wrong - right)) > 1e-3 * np.max(np.abs(right)), m.name

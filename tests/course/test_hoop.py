"""The bead on a spinning hoop: Lagrange's equation, Jacobi integral, power balance, equilibria."""

import math

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import quad

from autograder.misconceptions import Misconception
from autograder.misconceptions import ch04_rotating_frames as catalogue
from course.hoop import HOOP, hoop_energy, hoop_equilibria, hoop_jacobi, hoop_jacobian, hoop_power, hoop_rhs
from dyncourse.simulate import simulate

P = {"g": 9.81, "R": 0.5, "Omega": 6.0}  # Omega^2 = 36 > g/R = 19.62: the off-axis equilibrium exists


def _run(z0, t_end, p=P, **kw):
    return simulate(hoop_rhs, (0.0, t_end), z0, p, method="DOP853", rtol=1e-11, atol=1e-12,
                    state_names=HOOP.state_names, **kw)


def test_rhs_matches_lagrange():
    """Bead position in the room: R (sin th cos Wt, sin th sin Wt, -cos th); Lagrange's equation for th."""
    t, g, R, W = sp.symbols("t g R W", positive=True)
    th = sp.Function("th")(t)
    pos = R * sp.Matrix([sp.sin(th) * sp.cos(W * t), sp.sin(th) * sp.sin(W * t), -sp.cos(th)])
    L = pos.diff(t).dot(pos.diff(t)) / 2 - g * pos[2]
    eq = sp.diff(L.diff(th.diff(t)), t) - L.diff(th)
    thdd = sp.solve(eq, th.diff(t, 2))[0]
    a, b = sp.symbols("a b")
    f = sp.lambdify((a, b, g, R, W), thdd.subs([(th.diff(t), b), (th, a)]))
    rng = np.random.default_rng(2)
    for _ in range(20):
        z, p = HOOP.sample(rng)
        got = hoop_rhs(0.0, z, p)
        assert got[0] == z[1]
        assert got[1] == pytest.approx(f(*z, p["g"], p["R"], p["Omega"]), rel=1e-12, abs=1e-12)


def test_jacobian_matches_finite_differences():
    rng = np.random.default_rng(3)
    for _ in range(10):
        z, p = HOOP.sample(rng)
        h = 1e-6
        fd = np.column_stack([(hoop_rhs(0, z + h * e, p) - hoop_rhs(0, z - h * e, p)) / (2 * h)
                              for e in np.eye(2)])
        np.testing.assert_allclose(hoop_jacobian(0, z, p), fd, atol=1e-7)


def test_jacobi_integral_conserved_energy_not():
    z0 = [2.0, 1.0]
    res = _run(z0, 40.0, dense_output=True)
    J = HOOP.invariant_values(res.z, P)["jacobi"]
    assert np.max(np.abs(J - J[0])) / abs(J[0]) < 1e-8
    E = np.array([hoop_energy(z, P) for z in res.z])
    assert np.ptp(E) > 1.0  # the motor pumps energy in and out
    # Power balance: E(t) - E(0) is the work the hoop has done on the bead.
    for t_end in (1.3, 4.0, 7.7):
        work, _ = quad(lambda s: hoop_power(res.sol(s), P), 0.0, t_end, limit=200, epsabs=1e-11)
        assert hoop_energy(res.sol(t_end), P) - E[0] == pytest.approx(work, abs=1e-7)


def _period(z0, p, t_end):
    def peak(t, z, q):
        return z[1]

    peak.direction = -1  # thetadot falling through zero: theta at a maximum
    res = _run(z0, t_end, p, events=peak)
    return float(np.mean(np.diff(res.t_events["peak"])))


def test_bottom_is_stable_below_the_critical_rate():
    p = dict(P, Omega=3.0)  # 9 < 19.62
    omega = math.sqrt(p["g"] / p["R"] - p["Omega"] ** 2)
    assert _period([1e-4, 0.0], p, 10.0) == pytest.approx(2 * math.pi / omega, rel=1e-6)
    assert np.max(np.abs(_run([1e-4, 0.0], 20.0, p)["theta"])) < 1.01e-4
    assert hoop_equilibria(p) == [(0.0, True), (math.pi, False)]


def test_bottom_is_unstable_above_the_critical_rate():
    res = _run([1e-6, 0.0], 10.0)
    assert np.max(np.abs(res["theta"])) > 0.5
    eig = np.linalg.eigvals(hoop_jacobian(0, [0.0, 0.0], P))
    assert max(eig.real) == pytest.approx(math.sqrt(P["Omega"] ** 2 - P["g"] / P["R"]), rel=1e-12)


def test_off_axis_equilibrium_and_its_frequency():
    theta_star = math.acos(P["g"] / (P["R"] * P["Omega"] ** 2))
    assert hoop_rhs(0.0, [theta_star, 0.0], P)[1] == pytest.approx(0.0, abs=1e-13)
    assert hoop_rhs(0.0, [-theta_star, 0.0], P)[1] == pytest.approx(0.0, abs=1e-13)
    # Small oscillations about it at Omega sin(theta*).
    omega = P["Omega"] * math.sin(theta_star)
    assert _period([theta_star + 1e-4, 0.0], P, 10.0) == pytest.approx(2 * math.pi / omega, rel=1e-6)
    eqs = hoop_equilibria(P)
    assert eqs[:2] == [(0.0, False), (math.pi, False)]
    assert eqs[2][0] == pytest.approx(theta_star) and eqs[2][1] is True


def test_top_is_always_unstable():
    for Omega in (0.0, 3.0, 6.0, 12.0):
        eig = np.linalg.eigvals(hoop_jacobian(0, [math.pi, 0.0], dict(P, Omega=Omega)))
        assert max(eig.real) > 0


def test_jacobi_is_the_pendulum_energy_without_spin():
    z = [0.8, -1.1]
    p = dict(P, Omega=0.0)
    assert hoop_jacobi(z, p) == pytest.approx(hoop_energy(z, p))
    assert hoop_jacobi(z, p) == pytest.approx(0.5 * 0.25 * 1.21 - 9.81 * 0.5 * math.cos(0.8))


@pytest.mark.parametrize(
    "z, p, name",
    [
        ([0.1], P, "state z"),
        ([0.1, 0.0], {"g": 9.81, "R": 0.5}, "Omega"),
        ([0.1, 0.0], dict(P, R=0.0), "R"),
        ([0.1, 0.0], dict(P, g=-9.81), "'g'"),
        ([np.inf, 0.0], P, "theta"),
    ],
)
def test_bad_input_names_the_parameter(z, p, name):
    with pytest.raises(ValueError, match=name):
        hoop_rhs(0.0, z, p)


def test_misconceptions_are_wrong():
    found = [m for m in vars(catalogue).values() if isinstance(m, Misconception) and m.function == "hoop_rhs"]
    assert len(found) >= 2
    z = np.array([0.7, 0.4])
    for m in found:
        right, wrong = hoop_rhs(0, z, P), np.asarray(m(0, z.copy(), dict(P)), dtype=float)
        assert abs(wrong[1] - right[1]) > 0.1, m.name

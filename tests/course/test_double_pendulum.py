"""The double pendulum checked against a sympy Lagrangian, Newton's law per bob, energy and limiting cases."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from course.double_pendulum import (
    DOUBLE_PENDULUM,
    double_pendulum_energy,
    double_pendulum_positions,
    double_pendulum_rhs,
)
from course.pendulum import pendulum_rhs
from dyncourse.simulate import simulate

P = {"m1": 1.0, "m2": 1.0, "l1": 1.0, "l2": 1.0, "g": 9.81}


@pytest.fixture(scope="module")
def lagrange_accelerations():
    """[alpha1, alpha2] from the Euler-Lagrange equations of L = T - V in Cartesian bob positions."""
    t = sp.symbols("t")
    m1, m2, l1, l2, g = sp.symbols("m1 m2 l1 l2 g", positive=True)
    th1, th2 = sp.Function("th1")(t), sp.Function("th2")(t)
    x1, y1 = l1 * sp.sin(th1), -l1 * sp.cos(th1)
    x2, y2 = x1 + l2 * sp.sin(th2), y1 - l2 * sp.cos(th2)
    kinetic = m1 * (x1.diff(t) ** 2 + y1.diff(t) ** 2) / 2 + m2 * (x2.diff(t) ** 2 + y2.diff(t) ** 2) / 2
    lagrangian = kinetic - (m1 * g * y1 + m2 * g * y2)
    eqs = [sp.diff(lagrangian.diff(q.diff(t)), t) - lagrangian.diff(q) for q in (th1, th2)]
    a1, a2, w1, w2, q1, q2 = sp.symbols("a1 a2 w1 w2 q1 q2")
    subs = {th1.diff(t, 2): a1, th2.diff(t, 2): a2}
    eqs = [e.subs(subs).subs({th1.diff(t): w1, th2.diff(t): w2}).subs({th1: q1, th2: q2}) for e in eqs]
    sol = sp.solve(eqs, [a1, a2], dict=True)[0]
    args = (q1, q2, w1, w2, m1, m2, l1, l2, g)
    return sp.lambdify(args, [sol[a1], sol[a2]], "math")


def _args(z, p):
    return (*z, p["m1"], p["m2"], p["l1"], p["l2"], p["g"])


def test_rhs_matches_the_euler_lagrange_equations_at_sampled_states(lagrange_accelerations):
    rng = np.random.default_rng(1)
    for _ in range(60):
        z, p = DOUBLE_PENDULUM.sample(rng)
        got = double_pendulum_rhs(0.0, z, p)
        assert got.shape == (4,) and got.dtype == float
        np.testing.assert_array_equal(got[:2], z[2:])
        np.testing.assert_allclose(got[2:], lagrange_accelerations(*_args(z, p)), rtol=1e-10, atol=1e-10)


def test_each_bob_obeys_newton_with_forces_only_along_its_rods():
    # Free-body diagrams: bob 2 feels gravity and the pull of rod 2 (along rod 2); bob 1 feels gravity,
    # rod 1 (along rod 1) and the reaction of rod 2.  So m2 (a2 - g) is parallel to rod 2, and
    # m1 (a1 - g) + m2 (a2 - g) -- the total force minus gravity on both -- is parallel to rod 1.
    rng = np.random.default_rng(2)
    for _ in range(40):
        z, p = DOUBLE_PENDULUM.sample(rng)
        th1, th2, w1, w2 = z
        _, _, al1, al2 = double_pendulum_rhs(0.0, z, p)
        e1 = np.array([math.sin(th1), -math.cos(th1)])
        e2 = np.array([math.sin(th2), -math.cos(th2)])
        n1, n2 = np.array([math.cos(th1), math.sin(th1)]), np.array([math.cos(th2), math.sin(th2)])
        acc1 = p["l1"] * (al1 * n1 - w1**2 * e1)
        acc2 = acc1 + p["l2"] * (al2 * n2 - w2**2 * e2)
        gvec = np.array([0.0, -p["g"]])
        f2 = p["m2"] * (acc2 - gvec)
        f_total = p["m1"] * (acc1 - gvec) + f2
        scale = p["m1"] * p["g"] + p["m2"] * p["g"]
        assert abs(f2[0] * e2[1] - f2[1] * e2[0]) < 1e-10 * scale
        assert abs(f_total[0] * e1[1] - f_total[1] * e1[0]) < 1e-10 * scale


def test_energy_is_conserved_along_simulate():
    rng = np.random.default_rng(3)
    for _ in range(4):
        z0, p = DOUBLE_PENDULUM.sample(rng)
        run = simulate(double_pendulum_rhs, (0.0, 10.0), z0, p, t_eval=np.linspace(0.0, 10.0, 201),
                       method="DOP853", rtol=1e-11, atol=1e-12)
        energy = DOUBLE_PENDULUM.invariant_values(run.z, p)["energy"]
        scale = (p["m1"] + p["m2"]) * p["g"] * (p["l1"] + p["l2"])
        assert np.ptp(energy) < 1e-8 * scale


def test_energy_hand_values():
    # Hanging at rest: both bobs below the pivot, V = -(m1 + m2) g l1 - m2 g l2.
    assert double_pendulum_energy([0, 0, 0, 0], P) == pytest.approx(-3 * 9.81)
    # Both rods straight up, at rest: V = +3 g.
    assert double_pendulum_energy([math.pi, math.pi, 0, 0], P) == pytest.approx(3 * 9.81)
    # Folded straight out, rotating rigidly at w: the second bob at radius 2 moves at 2 w.
    w = 1.3
    assert double_pendulum_energy([math.pi / 2, math.pi / 2, w, w], P) == pytest.approx(0.5 * w**2 * (1 + 4))
    # Moving in opposite senses from the straight-down position: v2 = l1 w - l2 w = 0.
    assert double_pendulum_energy([0, 0, w, -w], P) == pytest.approx(0.5 * w**2 - 3 * 9.81)


def test_energy_equals_the_cartesian_energy_of_the_two_bobs():
    rng = np.random.default_rng(4)
    for _ in range(20):
        z, p = DOUBLE_PENDULUM.sample(rng)
        h = 1e-6  # velocities by central differences of the positions along the straight-line motion
        plus = double_pendulum_positions(np.r_[z[:2] + h * z[2:], 0, 0], p)
        minus = double_pendulum_positions(np.r_[z[:2] - h * z[2:], 0, 0], p)
        vx1, vy1, vx2, vy2 = ((a - b) / (2 * h) for a, b in zip(plus, minus, strict=True))
        _, y1, _, y2 = double_pendulum_positions(z, p)
        cartesian = (0.5 * p["m1"] * (vx1**2 + vy1**2) + 0.5 * p["m2"] * (vx2**2 + vy2**2)
                     + p["g"] * (p["m1"] * y1 + p["m2"] * y2))
        assert double_pendulum_energy(z, p) == pytest.approx(cartesian, rel=1e-8, abs=1e-8)


def test_massless_second_bob_leaves_the_first_a_simple_pendulum():
    rng = np.random.default_rng(5)
    for _ in range(20):
        z, p = DOUBLE_PENDULUM.sample(rng)
        p["m2"] = 0.0
        single = pendulum_rhs(0.0, [z[0], z[2]], {"g": p["g"], "l": p["l1"]})
        assert double_pendulum_rhs(0.0, z, p)[2] == pytest.approx(single[1], rel=1e-12, abs=1e-12)
        # And a light one nearly so: the limit is continuous.
        p["m2"] = 1e-9 * p["m1"]
        assert double_pendulum_rhs(0.0, z, p)[2] == pytest.approx(single[1], rel=1e-7, abs=1e-7)


def test_small_oscillations_have_the_textbook_normal_mode_frequencies():
    # Equal masses and rods: omega^2 = (g/l) (2 -+ sqrt 2).  Linearise the rhs at rest by central differences.
    h = 1e-6
    jac = np.column_stack([(double_pendulum_rhs(0, h * e, P) - double_pendulum_rhs(0, -h * e, P)) / (2 * h)
                           for e in np.eye(4)])
    omegas = np.sort(np.abs(np.linalg.eigvals(jac).imag))[::2]
    np.testing.assert_allclose(omegas, np.sqrt(9.81 * np.array([2 - math.sqrt(2), 2 + math.sqrt(2)])), rtol=1e-6)


def test_nearby_starts_separate_exponentially():
    # Chaos at the energy of a release from theta1 = theta2 = 120 degrees: 1e-9 rad apart at t = 0, the two
    # runs differ by order one within 20 s, and the growth is steady on a log scale (not a solver artefact:
    # a tighter tolerance gives the same separation curve over the first 10 s).
    z0 = np.radians([120.0, 120.0, 0.0, 0.0]).astype(float)
    t = np.linspace(0.0, 20.0, 401)
    runs = {}
    for rtol in (1e-11, 1e-12):
        a = simulate(double_pendulum_rhs, (0, 20), z0, P, t_eval=t, method="DOP853", rtol=rtol, atol=1e-13)
        b = simulate(double_pendulum_rhs, (0, 20), z0 + [1e-9, 0, 0, 0], P, t_eval=t, method="DOP853",
                     rtol=rtol, atol=1e-13)
        runs[rtol] = np.linalg.norm(a.z[:, :2] - b.z[:, :2], axis=1)
    sep = runs[1e-12]
    assert sep[0] == pytest.approx(1e-9)
    assert sep[-100:].max() > 0.1
    early = t <= 10.0
    np.testing.assert_allclose(np.log10(runs[1e-11][early][1:]), np.log10(sep[early][1:]), atol=0.3)


def test_model_description_is_consistent():
    assert DOUBLE_PENDULUM.state_names == ("theta1", "theta2", "omega1", "omega2")
    assert set(DOUBLE_PENDULUM.parameter_names) == {"m1", "m2", "l1", "l2", "g"}
    assert "m2" in DOUBLE_PENDULUM.sketch and DOUBLE_PENDULUM.params() == P
    with pytest.raises(ValueError, match="l2"):
        double_pendulum_rhs(0.0, [0, 0, 0, 0], {**P, "l2": 0.0})
    with pytest.raises(ValueError, match="4 components"):
        double_pendulum_energy([0, 0, 0], P)

"""Principal moments and the torque-free Euler equations: hand-checked bodies, closed forms, invariants."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from scipy.special import ellipj

from autograder.misconceptions import ch05_euler_equations as catalogue
from course.rigid_body import RIGID_BODY, euler_rhs, principal_moments
from dyncourse.simulate import simulate


def _run(w0, p, t_end, **kw):
    return simulate(euler_rhs, (0.0, t_end), w0, p, method="DOP853", rtol=1e-12, atol=1e-12, **kw)


def _assert_same_axis(u, v):
    assert abs(abs(np.dot(u, v)) - 1.0) < 1e-10, (u, v)


def test_principal_moments_of_a_hand_checked_matrix():
    # [[3, -1, 0], [-1, 3, 0], [0, 0, 5]]: (1, 1, 0) gives 2, (1, -1, 0) gives 4, z gives 5.
    moments, axes = principal_moments([[3.0, -1.0, 0.0], [-1.0, 3.0, 0.0], [0.0, 0.0, 5.0]])
    np.testing.assert_allclose(moments, [2.0, 4.0, 5.0], rtol=1e-14)
    _assert_same_axis(axes[:, 0], np.array([1.0, 1.0, 0.0]) / math.sqrt(2))
    _assert_same_axis(axes[:, 1], np.array([1.0, -1.0, 0.0]) / math.sqrt(2))
    _assert_same_axis(axes[:, 2], [0.0, 0.0, 1.0])


def test_principal_moments_of_a_rotated_box():
    # A 12 kg box with sides 1, 2, 3 m along its own x, y, z: I = m/12 (b^2 + c^2, ...) = (13, 10, 5).
    rng = np.random.default_rng(7)
    for _ in range(10):
        Q = Rotation.random(random_state=rng).as_matrix()  # columns: the box's axes in the given frame
        moments, axes = principal_moments(Q @ np.diag([13.0, 10.0, 5.0]) @ Q.T)
        np.testing.assert_allclose(moments, [5.0, 10.0, 13.0], rtol=1e-13)
        for k, col in enumerate((2, 1, 0)):
            _assert_same_axis(axes[:, k], Q[:, col])
        np.testing.assert_allclose(axes.T @ axes, np.eye(3), atol=1e-13)
        assert np.linalg.det(axes) == pytest.approx(1.0, abs=1e-13)


def _point_mass_inertia(masses, points, seed_sign=False):
    """Inertia about the origin by definition; ``seed_sign`` puts +sum(m x y) off the diagonal."""
    I = np.zeros((3, 3))
    for m, r in zip(masses, points, strict=True):
        off = m * np.outer(r, r)
        I += m * np.dot(r, r) * np.eye(3) - off
        if seed_sign:
            I += 2.0 * (off - np.diag(np.diag(off)))  # flips the sign of the products only
    return I


def test_products_of_inertia_enter_with_a_minus_sign():
    # The moment about a unit axis n is sum m d^2, d the distance from the axis: n.I.n only with -sum(m x y).
    rng = np.random.default_rng(8)
    masses = rng.uniform(0.5, 2.0, size=6)
    points = rng.uniform(-1.0, 1.0, size=(6, 3))
    right = _point_mass_inertia(masses, points)
    seed = _point_mass_inertia(masses, points, seed_sign=True)
    for n in Rotation.random(5, random_state=rng).apply([1.0, 0.0, 0.0]):
        by_definition = sum(m * np.linalg.norm(np.cross(r, n)) ** 2
                            for m, r in zip(masses, points, strict=True))
        assert n @ right @ n == pytest.approx(by_definition, rel=1e-12)
        assert n @ seed @ n != pytest.approx(by_definition, rel=1e-3)
    # Principal moments are the extreme moments about any axis: the seed's matrix gets them wrong.
    moments, _ = principal_moments(right)
    assert not np.allclose(np.linalg.eigvalsh(seed), moments, rtol=1e-3)


@pytest.mark.parametrize(
    ("I", "match"),
    [
        ([[1.0, 0.2, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], "symmetric"),
        (np.diag([-1.0, 2.0, 2.0]), "positive definite"),
        (np.diag([0.0, 2.0, 2.0]), "positive definite"),
        (np.diag([1.0, 1.0, 3.0]), "triangle|real body"),
        (np.eye(2), "3x3"),
        ([[1.0, 0.0, 0.0], [0.0, np.nan, 0.0], [0.0, 0.0, 1.0]], "finite"),
    ],
)
def test_principal_moments_rejects_bad_matrices(I, match):
    with pytest.raises(ValueError, match=match):
        principal_moments(I)


def test_torque_free_energy_and_angular_momentum_are_conserved():
    rng = np.random.default_rng(9)
    for _ in range(4):
        w0, p = RIGID_BODY.sample(rng)
        res = _run(w0, p, 20.0)
        for name, values in RIGID_BODY.invariant_values(res.z, p).items():
            drift = np.max(np.abs(values - values[0])) / abs(values[0])
            assert drift < 1e-9, (name, drift)
        # and they are the textbook expressions
        T = 0.5 * sum(p[f"I{i + 1}"] * w0[i] ** 2 for i in range(3))
        H2 = sum((p[f"I{i + 1}"] * w0[i]) ** 2 for i in range(3))
        assert RIGID_BODY.invariant_values(w0, p) == pytest.approx({"kinetic_energy": T, "H_squared": H2})


def test_axisymmetric_body_precesses_at_the_analytic_rate():
    # I1 = I2: w3 is constant and (w1, w2) turns at lambda = (I3 - I1) / I1 * w3.
    p = {"I1": 1.2, "I2": 1.2, "I3": 2.0}
    w0 = [0.3, -0.1, 4.0]
    lam = (p["I3"] - p["I1"]) / p["I1"] * w0[2]
    t = np.linspace(0.0, 10.0, 101)
    res = _run(w0, p, 10.0, t_eval=t)
    np.testing.assert_allclose(res["z0"], w0[0] * np.cos(lam * t) - w0[1] * np.sin(lam * t), atol=1e-9)
    np.testing.assert_allclose(res["z1"], w0[0] * np.sin(lam * t) + w0[1] * np.cos(lam * t), atol=1e-9)
    np.testing.assert_allclose(res["z2"], w0[2], atol=1e-12)


def test_asymmetric_body_follows_the_jacobi_elliptic_solution():
    # I1 < I2 < I3 and |H|^2 > 2 T I2 (spin near the major axis): with w2(0) = 0,
    #   w1 = A1 cn(tau), w2 = A2 sn(tau), w3 = A3 dn(tau), tau = t sqrt((I3 - I2)(H^2 - 2 T I1) / (I1 I2 I3)).
    I1, I2, I3 = 1.0, 2.0, 3.0
    p = {"I1": I1, "I2": I2, "I3": I3}
    w0 = np.array([0.8, 0.0, 1.5])
    T2 = I1 * w0[0] ** 2 + I2 * w0[1] ** 2 + I3 * w0[2] ** 2  # 2 T
    H2 = (I1 * w0[0]) ** 2 + (I2 * w0[1]) ** 2 + (I3 * w0[2]) ** 2
    assert H2 > T2 * I2
    A1 = math.sqrt((T2 * I3 - H2) / (I1 * (I3 - I1)))
    A2 = math.sqrt((T2 * I3 - H2) / (I2 * (I3 - I2)))
    A3 = math.sqrt((H2 - T2 * I1) / (I3 * (I3 - I1)))
    rate = math.sqrt((I3 - I2) * (H2 - T2 * I1) / (I1 * I2 * I3))
    k2 = (I2 - I1) * (T2 * I3 - H2) / ((I3 - I2) * (H2 - T2 * I1))
    t = np.linspace(0.0, 15.0, 151)
    sn, cn, dn, _ = ellipj(rate * t, k2)
    res = _run(w0, p, 15.0, t_eval=t)
    np.testing.assert_allclose(res.z, np.column_stack([A1 * cn, A2 * sn, A3 * dn]), atol=1e-8)


def test_intermediate_axis_is_unstable():
    # The tennis-racket (Dzhanibekov) effect: a tiny wobble about the middle axis grows until the spin
    # reverses; the same wobble about the largest or smallest axis stays tiny.
    p = {"I1": 1.0, "I2": 2.0, "I3": 3.0}
    eps = 1e-3
    middle = _run([eps, 1.0, eps], p, 30.0)
    assert middle["z1"].min() < -0.9
    for w0 in ([1.0, eps, eps], [eps, eps, 1.0]):
        res = _run(w0, p, 30.0)
        spin_axis = int(np.argmax(w0))
        assert res.z[:, spin_axis].min() > 0.99
        others = np.delete(res.z, spin_axis, axis=1)
        assert np.abs(others).max() < 5 * eps


def test_euler_rhs_hand_value():
    # (I2 - I3) w2 w3 / I1 etc. at w = (1, 2, 3), I = (1, 2, 4): (-12, 9/2, -1/2).
    np.testing.assert_allclose(euler_rhs(0.0, [1.0, 2.0, 3.0], {"I1": 1.0, "I2": 2.0, "I3": 4.0}),
                               [-12.0, 4.5, -0.5], rtol=1e-15)


def test_euler_rhs_rejects_bad_input():
    with pytest.raises(ValueError, match="'I2'"):
        euler_rhs(0.0, [1.0, 2.0, 3.0], {"I1": 1.0, "I2": -2.0, "I3": 3.0})
    with pytest.raises(ValueError, match="'I3' is missing"):
        euler_rhs(0.0, [1.0, 2.0, 3.0], {"I1": 1.0, "I2": 2.0})
    with pytest.raises(ValueError, match="3 components"):
        euler_rhs(0.0, [1.0, 2.0], {"I1": 1.0, "I2": 2.0, "I3": 3.0})


def test_catalogued_misconceptions_are_wrong():
    rng = np.random.default_rng(10)
    functions = {"principal_moments", "euler_rhs"}
    found = [v for v in vars(catalogue).values() if hasattr(v, "implementation") and v.function in functions]
    assert {m.function for m in found} == functions
    Q = Rotation.random(random_state=rng).as_matrix()
    I = Q @ np.diag([13.0, 10.0, 5.0]) @ Q.T
    w, p = RIGID_BODY.sample(rng)
    for m in found:
        if m.function == "euler_rhs":
            assert not np.allclose(m(0.0, w, p), euler_rhs(0.0, w, p), atol=1e-6), m.name
        else:
            got_moments, got_axes = m(I)
            moments, axes = principal_moments(I)
            # wrong however the signs of the axes are chosen
            same_axes = all(abs(abs(np.dot(got_axes[:, k], axes[:, k])) - 1) < 1e-9 for k in range(3))
            assert not (np.allclose(got_moments, moments) and same_axes), m.name

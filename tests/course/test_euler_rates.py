"""Euler-rate equations against finite differences of scipy's rotation matrices."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from autograder.misconceptions import ch02_rotations as catalogue
from course.euler_rates import (
    ATTITUDE313,
    attitude313_rhs,
    euler313_rates,
    euler321_rates,
    omega313,
    omega321,
)
from dyncourse.simulate import simulate

SEQUENCES = {"313": "ZXZ", "321": "ZYX"}


def _frame_matrix(seq, angles):
    """Inertial-to-body matrix from scipy alone (the transpose of its active rotation)."""
    return Rotation.from_euler(SEQUENCES[seq], angles).as_matrix().T


def _body_omega_by_finite_differences(seq, angles, rates, h=1e-6):
    """Body angular velocity from dC/dt = -[omega x] C, with C differentiated numerically."""
    angles, rates = np.asarray(angles), np.asarray(rates)
    C = _frame_matrix(seq, angles)
    Cdot = (_frame_matrix(seq, angles + h * rates) - _frame_matrix(seq, angles - h * rates)) / (2 * h)
    W = -Cdot @ C.T
    assert np.allclose(W, -W.T, atol=1e-8)  # skew, as it must be
    return np.array([W[2, 1], W[0, 2], W[1, 0]])


def _random_cases(rng, seq, n=40):
    for _ in range(n):
        angles = rng.uniform(-math.pi, math.pi, size=3)
        if seq == "313":
            angles[1] = rng.uniform(0.15, math.pi - 0.15)
        else:
            angles[1] = rng.uniform(-1.4, 1.4)
        yield angles, rng.uniform(-3.0, 3.0, size=3)


def test_313_rates_match_finite_differences():
    rng = np.random.default_rng(1)
    for angles, rates in _random_cases(rng, "313"):
        omega = _body_omega_by_finite_differences("313", angles, rates)
        np.testing.assert_allclose(euler313_rates(angles, omega), rates, rtol=1e-7, atol=1e-7)
        np.testing.assert_allclose(omega313(angles, rates), omega, rtol=1e-7, atol=1e-7)


def test_321_rates_match_finite_differences():
    rng = np.random.default_rng(2)
    for angles, rates in _random_cases(rng, "321"):
        omega = _body_omega_by_finite_differences("321", angles, rates)
        np.testing.assert_allclose(euler321_rates(angles, omega), rates, rtol=1e-7, atol=1e-7)
        np.testing.assert_allclose(omega321(angles, rates), omega, rtol=1e-7, atol=1e-7)


def test_spin_about_body_axis_3_only_moves_psi():
    # Hand check: w = (0, 0, w3) turns the body about b3 = e3'', which is what psidot does.
    np.testing.assert_allclose(euler313_rates([0.3, 1.0, -0.4], [0, 0, 2.0]), [0, 0, 2.0], atol=1e-15)
    # and w = w1 b1 at psi = 0 is a pure nutation rate about the line of nodes.
    np.testing.assert_allclose(euler313_rates([0.3, 1.0, 0.0], [0.7, 0, 0]), [0, 0.7, 0], atol=1e-15)


@pytest.mark.parametrize("theta", [0.0, math.pi, 1e-12])
def test_313_gimbal_lock(theta):
    with pytest.raises(ValueError, match="gimbal lock"):
        euler313_rates([0.1, theta, 0.2], [1.0, 0.0, 0.0])


@pytest.mark.parametrize("theta", [math.pi / 2, -math.pi / 2])
def test_321_gimbal_lock(theta):
    with pytest.raises(ValueError, match="gimbal lock"):
        euler321_rates([0.1, theta, 0.2], [1.0, 0.0, 0.0])


def test_bad_inputs_are_named():
    with pytest.raises(ValueError, match="phi, theta, psi"):
        euler313_rates([0.1, 0.2], [1, 2, 3])
    with pytest.raises(ValueError, match="omega"):
        euler313_rates([0.1, 0.2, 0.3], [1, 2])
    with pytest.raises(ValueError, match="psi, theta, phi"):
        euler321_rates([0.1, 0.2, 0.3, 0.4], [1, 2, 3])
    with pytest.raises(ValueError, match="'w3'"):
        attitude313_rhs(0.0, [0.1, 1.0, 0.2], {"w1": 1.0, "w2": 0.0})


def test_attitude_at_constant_body_rate_is_a_turn_about_a_fixed_body_axis():
    # dC/dt = -[w x] C with w constant: C(t) = exp(-[w x] t) C0, the frame turned by |w| t about w.
    rng = np.random.default_rng(3)
    for _ in range(3):
        z0, p = ATTITUDE313.sample(rng)
        w = np.array([p["w1"], p["w2"], p["w3"]])
        t_eval = np.linspace(0.0, 1.0, 11)
        res = simulate(attitude313_rhs, (0.0, 1.0), z0, p, t_eval=t_eval, method="DOP853", rtol=1e-11,
                       atol=1e-12)
        C0 = _frame_matrix("313", z0)
        for t, z in zip(res.t, res.z, strict=True):
            truth = Rotation.from_rotvec(w * t).as_matrix().T @ C0
            np.testing.assert_allclose(_frame_matrix("313", z), truth, atol=1e-9)


def test_attitude_model_invariants_and_sampler():
    rng = np.random.default_rng(4)
    for _ in range(20):
        z, p = ATTITUDE313.sample(rng)
        assert abs(math.sin(z[1])) > 0.19
        # the inertial components of w, computed with scipy, are what the model calls its invariants
        w_n = Rotation.from_euler("ZXZ", z).apply([p["w1"], p["w2"], p["w3"]])
        np.testing.assert_allclose(list(ATTITUDE313.invariant_values(z, p).values()), w_n, atol=1e-14)


def test_catalogued_misconceptions_are_wrong():
    rng = np.random.default_rng(5)
    refs = {"euler313_rates": euler313_rates, "euler321_rates": euler321_rates,
            "attitude313_rhs": attitude313_rhs}
    found = [v for v in vars(catalogue).values() if hasattr(v, "implementation") and v.function in refs]
    assert {m.function for m in found} == set(refs)
    for m in found:
        z, p = ATTITUDE313.sample(rng)
        if m.function == "attitude313_rhs":
            args = (0.0, z, p)
        elif m.function == "euler321_rates":
            args = ([z[0], 0.5, z[2]], [p["w1"], p["w2"], p["w3"]])
        else:
            args = (z, [p["w1"], p["w2"], p["w3"]])
        assert not np.allclose(m(*args), refs[m.function](*args), atol=1e-6), m.name

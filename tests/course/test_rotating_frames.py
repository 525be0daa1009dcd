"""Rotating-frame kinematics against finite differences of explicitly rotating positions.

The truth is built without the formulas under test: an inertial position r_abs(t) = r_O(t) + R(t) r_body(t),
with R(t) made by scipy's Rotation, differentiated numerically; the frame's angular velocity is read off
dR/dt R^T, also numerically.
"""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from autograder.misconceptions import Misconception
from autograder.misconceptions import ch04_rotating_frames as catalogue
from course.rotating_frames import (
    absolute_acceleration,
    absolute_angular_acceleration,
    absolute_velocity,
    propeller_tip_acceleration,
    propeller_tip_velocity,
    rotating_table_reaction,
)

H = 1e-3


def d1(f, t, h=H):
    """Five-point first derivative."""
    return (f(t - 2 * h) - 8 * f(t - h) + 8 * f(t + h) - f(t + 2 * h)) / (12 * h)


def d2(f, t, h=H):
    """Five-point second derivative."""
    return (-f(t - 2 * h) + 16 * f(t - h) - 30 * f(t) + 16 * f(t + h) - f(t + 2 * h)) / (12 * h * h)


N1 = np.array([0.0, 0.0, 1.0])
N2 = np.array([1.0, 2.0, -0.5]) / np.linalg.norm([1.0, 2.0, -0.5])


def frame(t):
    """A frame turning about a changing axis: rotation about N1, then about the turned N2."""
    r1 = Rotation.from_rotvec((0.7 * t + 0.2 * t**2) * N1)
    r2 = Rotation.from_rotvec(1.3 * math.sin(t) * N2)
    return (r1 * r2).as_matrix()


def omega_of(R_fn, h=H):
    """Angular velocity from the skew matrix dR/dt R^T (finite differences)."""
    def w(t):
        W = d1(R_fn, t, h) @ R_fn(t).T
        return np.array([W[2, 1], W[0, 2], W[1, 0]])
    return w


def r_O(t):
    return np.array([t**2, math.sin(t), 0.5 * t**3])


def r_body(t):
    return np.array([1.0 + 0.3 * t, 0.5 * t**2, math.cos(2 * t)])


def r_abs(t):
    return r_O(t) + frame(t) @ r_body(t)


def test_numerical_omega_obeys_the_addition_theorem():
    """Sanity check of the truth itself: omega = a1' N1 + a2' R1 N2."""
    w = omega_of(frame)
    for t in (0.3, 1.1, 2.0):
        R1 = Rotation.from_rotvec((0.7 * t + 0.2 * t**2) * N1).as_matrix()
        expect = (0.7 + 0.4 * t) * N1 + 1.3 * math.cos(t) * (R1 @ N2)
        np.testing.assert_allclose(w(t), expect, atol=1e-10)


@pytest.mark.parametrize("t", [0.0, 0.4, 1.3, 2.2])
def test_absolute_velocity_matches_finite_differences(t):
    R = frame(t)
    got = absolute_velocity(d1(r_O, t), omega_of(frame)(t), R @ r_body(t), R @ d1(r_body, t))
    np.testing.assert_allclose(got, d1(r_abs, t), rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("t", [0.0, 0.4, 1.3, 2.2])
def test_absolute_acceleration_matches_finite_differences(t):
    R = frame(t)
    w = omega_of(frame)
    got = absolute_acceleration(d2(r_O, t), w(t), d1(w, t, h=1e-2), R @ r_body(t), R @ d1(r_body, t),
                                R @ d2(r_body, t))
    np.testing.assert_allclose(got, d2(r_abs, t), rtol=1e-6, atol=1e-6)


def _table_position(r, Omega, v):
    """The mass: at angle v t / r on the track, on a table turned by Omega t."""
    def pos(t):
        rel = np.array([r * math.cos(v * t / r), r * math.sin(v * t / r), 0.0])
        return Rotation.from_rotvec(Omega * t * N1).as_matrix() @ rel
    return pos


@pytest.mark.parametrize("m, r, Omega, v", [(2.0, 0.8, 1.5, 0.6), (0.5, 1.2, 2.0, -0.9),
                                            (1.0, 0.5, -0.7, 0.4), (3.0, 1.0, 0.0, 2.0),
                                            (1.0, 0.6, 2.0, -1.2)])
def test_table_reaction_is_m_times_the_inertial_acceleration(m, r, Omega, v):
    pos = _table_position(r, Omega, v)
    for t in (0.0, 0.9):
        p = pos(t)
        e_r = p / np.linalg.norm(p)
        e_t = np.cross(N1, e_r)
        a = d2(pos, t)
        truth = m * np.array([a @ e_r, a @ e_t, a @ N1])
        np.testing.assert_allclose(rotating_table_reaction(m, r, Omega, v), truth,
                                   atol=1e-6 * (1 + abs(truth[0])))
    # The guide's 6.3 result: magnitude m r (Omega + v/r)^2, toward the centre (negative, outward positive).
    assert rotating_table_reaction(m, r, Omega, v)[0] == pytest.approx(-m * r * (Omega + v / r) ** 2)


def test_table_reaction_agrees_with_the_rotating_frame_formula():
    """Table frame: omega = Omega k, alpha = 0; relative motion round the track: v_rel = v e_t,
    a_rel = -(v^2/r) e_r.  The Coriolis part 2 m Omega v is what the track adds beyond the two
    centripetal parts."""
    m, r, Omega, v = 1.3, 0.7, 2.1, 0.9
    e_r, e_t = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    a = absolute_acceleration([0, 0, 0], Omega * N1, [0, 0, 0], r * e_r, v * e_t, -(v**2) / r * e_r)
    np.testing.assert_allclose(rotating_table_reaction(m, r, Omega, v), m * a, rtol=1e-14)
    radial = -m * (r * Omega**2 + 2 * Omega * v + v**2 / r)
    assert rotating_table_reaction(m, r, Omega, v)[0] == pytest.approx(radial, rel=1e-14)


def test_mass_at_rest_in_the_inertial_frame_needs_no_force():
    """Running backwards at v = -Omega r the mass stands still in the room."""
    np.testing.assert_allclose(rotating_table_reaction(2.0, 0.5, 3.0, -1.5), 0.0, atol=1e-14)


FUSELAGE_SPIN = (np.array([0.1, 0.4, 1.0]), np.array([0.8, -0.3, 0.2]))
PROP_AXIS = np.array([1.0, 0.0, 0.0])  # propeller axis along the fuselage's x axis
HUB_BODY = np.array([2.0, 0.0, 0.3])
TIP_BODY = np.array([0.0, 0.9, 0.0])


def plane(t):
    a, b = FUSELAGE_SPIN
    return (Rotation.from_rotvec(0.5 * t * a) * Rotation.from_rotvec(0.3 * math.sin(2 * t) * b)).as_matrix()


def propeller(t):
    """Propeller attitude: the plane's, then a fast spin about the propeller axis."""
    return plane(t) @ Rotation.from_rotvec((40.0 * t + 3.0 * t**2) * PROP_AXIS).as_matrix()


def plane_origin(t):
    return np.array([60.0 * t, 5.0 * math.sin(t), 2.0 * t**2])


def tip(t):
    return plane_origin(t) + plane(t) @ HUB_BODY + propeller(t) @ TIP_BODY


@pytest.mark.parametrize("t", [0.0, 0.7, 1.9])
def test_propeller_tip_velocity_matches_finite_differences(t):
    w_plane = omega_of(plane, h=1e-5)(t)
    w_prop = omega_of(propeller, h=1e-5)(t) - w_plane  # relative to the fuselage, inertial components
    r_hub = plane(t) @ HUB_BODY
    r_tip = propeller(t) @ TIP_BODY
    got = propeller_tip_velocity(d1(plane_origin, t), w_plane, r_hub, w_prop, r_tip)
    np.testing.assert_allclose(got, d1(tip, t, h=1e-4), rtol=1e-7, atol=1e-7)
    # The relative spin is along the propeller axis, at the rate 40 + 6 t.
    np.testing.assert_allclose(w_prop, (40.0 + 6.0 * t) * (plane(t) @ PROP_AXIS), rtol=1e-7, atol=1e-7)


def _spin_rate(t):
    return 40.0 + 6.0 * t  # d/dt of the propeller's angle 40 t + 3 t^2


@pytest.mark.parametrize("t", [0.0, 0.7, 1.9])
def test_absolute_angular_acceleration_matches_finite_differences(t):
    """alpha = d/dt of the propeller's angular velocity, read off its rotation matrices (scipy Rotation)."""
    w_plane_fn = omega_of(plane, h=1e-5)
    w_prop_fn = omega_of(propeller, h=1e-5)
    # The relative rates, from the construction: a spin about the propeller axis, fixed in the fuselage.
    omega_rel = _spin_rate(t) * (plane(t) @ PROP_AXIS)
    alpha_rel = 6.0 * (plane(t) @ PROP_AXIS)  # rate of change of omega_rel *as seen in the fuselage*
    got = absolute_angular_acceleration(d1(w_plane_fn, t, h=1e-3), w_plane_fn(t), omega_rel, alpha_rel)
    truth = d1(w_prop_fn, t, h=1e-3)
    np.testing.assert_allclose(got, truth, rtol=1e-6, atol=1e-5)
    # The cross term is what turns the propeller's axis with the plane: without it the answer is wrong.
    plain = d1(w_plane_fn, t, h=1e-3) + alpha_rel
    assert np.linalg.norm(plain - truth) > 1.0


def test_alpha_rel_is_the_rate_seen_in_the_fuselage():
    """Differentiating the fuselage components of omega_rel and turning them back gives alpha_rel."""
    t = 0.7

    def rel_in_fuselage(s):
        return plane(s).T @ (omega_of(propeller, h=1e-5)(s) - omega_of(plane, h=1e-5)(s))

    np.testing.assert_allclose(plane(t) @ d1(rel_in_fuselage, t, h=1e-3), 6.0 * (plane(t) @ PROP_AXIS), atol=1e-5)


@pytest.mark.parametrize("t", [0.0, 0.7, 1.9])
def test_propeller_tip_acceleration_matches_finite_differences(t):
    w_plane_fn = omega_of(plane, h=1e-5)
    w_plane = w_plane_fn(t)
    w_prop = omega_of(propeller, h=1e-5)(t) - w_plane
    alpha_prop = 6.0 * (plane(t) @ PROP_AXIS)
    r_hub, r_tip = plane(t) @ HUB_BODY, propeller(t) @ TIP_BODY
    got = propeller_tip_acceleration(d2(plane_origin, t), w_plane, d1(w_plane_fn, t, h=1e-3), r_hub, w_prop,
                                     alpha_prop, r_tip)
    truth = d2(tip, t, h=1e-3)  # |a| ~ 40^2 * 0.9 m/s^2
    np.testing.assert_allclose(got, truth, rtol=1e-6, atol=1e-3)
    # The same from the fuselage frame, with the tip moving in it (absolute_acceleration): the Coriolis part
    # 2 w_plane x (w_prop x r_tip) is the term a chain-of-frames derivation must not lose.
    v_rel = np.cross(w_prop, r_tip)
    a_rel = np.cross(alpha_prop, r_tip) + np.cross(w_prop, v_rel)
    via_fuselage = absolute_acceleration(d2(plane_origin, t), w_plane, d1(w_plane_fn, t, h=1e-3), r_hub + r_tip,
                                         v_rel, a_rel)
    np.testing.assert_allclose(via_fuselage, truth, rtol=1e-6, atol=1e-3)


def test_propeller_tip_acceleration_hand_values():
    # Straight, level, steady: the tip's centripetal acceleration, |w|^2 r toward the hub.
    w = 250.0
    np.testing.assert_allclose(propeller_tip_acceleration([0, 0, 0], [0, 0, 0], [0, 0, 0], [3, 0, 0], [w, 0, 0],
                                                          [0, 0, 0], [0, 1, 0]), [0, -w**2, 0], rtol=1e-14)
    # Steady level turn at W about z, propeller along x, blade up (z), by hand: the hub circles (-3 W^2 along x);
    # the blade's angular acceleration W w (y) gives W w along x, and the centripetal part of the combined rate
    # (w, 0, W) another W w along x and -w^2 along z.  Seen from the fuselage the 2 W w is the Coriolis term.
    W = 0.2
    a = propeller_tip_acceleration([0, 0, 0], [0, 0, W], [0, 0, 0], [3, 0, 0], [w, 0, 0], [0, 0, 0], [0, 0, 1])
    np.testing.assert_allclose(a, [-3 * W**2 + 2 * W * w, 0.0, -(w**2)], rtol=1e-14, atol=1e-12)


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: absolute_velocity([0, 0], [0, 0, 1], [1, 0, 0], [0, 0, 0]), "v_O"),
        (lambda: absolute_velocity([0, 0, 0], [0, 0, np.nan], [1, 0, 0], [0, 0, 0]), "omega"),
        (lambda: absolute_acceleration([0, 0, 0], [0, 0, 1], [0, 0], [1, 0, 0], [0, 0, 0], [0, 0, 0]),
         "alpha"),
        (lambda: absolute_acceleration([0, 0, 0], [0, 0, 1], [0, 0, 0], [1, 0, 0], [0, 0, 0], [0, np.inf, 0]),
         "a_rel"),
        (lambda: rotating_table_reaction(-1.0, 0.5, 1.0, 0.2), "m"),
        (lambda: rotating_table_reaction(1.0, 0.0, 1.0, 0.2), "r"),
        (lambda: propeller_tip_velocity([0, 0, 0], [0, 0, 1], [1, 0, 0], [1, 0, 0], [0, 1]), "r_tip"),
        (lambda: absolute_angular_acceleration([0, 0, 0], [0, 0, 1], [1, 0], [0, 0, 0]), "omega_rel"),
        (lambda: propeller_tip_acceleration([0, 0, 0], [0, 0, 1], [0, 0, 0], [1, 0, 0], [1, 0, 0],
                                            [0, np.nan, 0], [0, 1, 0]), "alpha_prop"),
    ],
)
def test_bad_input_names_the_parameter(call, name):
    with pytest.raises(ValueError, match=name):
        call()


# --- errata: one test per entry of course/errata/ch04_rotating_frames.md ----------------------------


def test_errata_propeller_velocity_uses_first_derivatives():
    """6.4: the tip velocity starts from the first derivative of r_O, not d^2 r_O/dt^2 (and no
    centripetal terms): only the first-derivative form matches the finite-difference velocity."""
    t = 0.7
    w_plane = omega_of(plane, h=1e-5)(t)
    w_prop = omega_of(propeller, h=1e-5)(t) - w_plane
    r_hub, r_tip = plane(t) @ HUB_BODY, propeller(t) @ TIP_BODY
    truth = d1(tip, t, h=1e-4)
    right = propeller_tip_velocity(d1(plane_origin, t), w_plane, r_hub, w_prop, r_tip)
    seed = propeller_tip_velocity(d2(plane_origin, t), w_plane, r_hub, w_prop, r_tip)
    second = catalogue.propeller_second_derivatives(d1(plane_origin, t), w_plane, r_hub, w_prop, r_tip)
    assert np.linalg.norm(right - truth) < 1e-6
    assert np.linalg.norm(seed - truth) > 1.0
    assert np.linalg.norm(second - truth) > 1.0


# --- every catalogued misconception is told apart from the right answer ------------------------------


def test_misconceptions_are_wrong():
    found = [m for m in vars(catalogue).values() if isinstance(m, Misconception) and m.function != "hoop_rhs"]
    reference = {"absolute_velocity": absolute_velocity, "absolute_acceleration": absolute_acceleration,
                 "rotating_table_reaction": rotating_table_reaction,
                 "propeller_tip_velocity": propeller_tip_velocity,
                 "absolute_angular_acceleration": absolute_angular_acceleration,
                 "propeller_tip_acceleration": propeller_tip_acceleration}
    n_args = {"absolute_velocity": 4, "propeller_tip_velocity": 5, "absolute_acceleration": 6,
              "absolute_angular_acceleration": 4, "propeller_tip_acceleration": 7}
    assert {m.function for m in found} == set(reference)
    rng = np.random.default_rng(12)
    for m in found:
        if m.function == "rotating_table_reaction":
            args = (1.5, 0.8, 2.0, 0.7)
        else:
            args = tuple(rng.normal(size=3) for _ in range(n_args[m.function]))
        right = reference[m.function](*args)
        wrong = np.asarray(m(*args), dtype=float)
        assert np.max(np.abs(wrong - right)) > 1e-2 * np.max(np.abs(right)), m.name

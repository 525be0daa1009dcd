"""Wrong answers to the exercises of 05-euler-equations that feedback can name: principal moments and Euler's
equations (``course/rigid_body.py``); the heavy symmetric top, most of them the guide's own
(``course/heavy_top.py``).

The guide's gyroscope program (sections 6.5 and 7.2) writes the body-frame Euler equations in the frame
that follows the axis but not the spin, and gives gravity the sign of a top hanging below its pivot.
"""

from __future__ import annotations

import math

import numpy as np

from . import misconception

# --- principal moments and Euler's equations (course/rigid_body.py) -----------------------------------------


@misconception("principal_moments", "moments sorted in descending order (they must ascend, with the axes "
               "in the same order)")
def principal_moments_descending(I):
    moments, axes = np.linalg.eigh(np.asarray(I, dtype=float))
    axes = axes[:, ::-1].copy()
    if np.linalg.det(axes) < 0:
        axes[:, 2] = -axes[:, 2]
    return moments[::-1], axes


@misconception("principal_moments", "the principal axes returned as rows: each axis is a column, "
               "axes[:, k] belongs to moments[k]")
def principal_moments_axes_as_rows(I):
    moments, axes = np.linalg.eigh(np.asarray(I, dtype=float))
    if np.linalg.det(axes) < 0:
        axes[:, 2] = -axes[:, 2]
    return moments, axes.T


@misconception("euler_rhs", "the cyclic order is broken: I1 w1' = (I3 - I2) w2 w3 and likewise, the sign "
               "of every gyroscopic term flipped")
def euler_rhs_sign_flipped(t, w, p):
    w1, w2, w3 = w
    I1, I2, I3 = p["I1"], p["I2"], p["I3"]
    return [(I3 - I2) * w2 * w3 / I1, (I1 - I3) * w3 * w1 / I2, (I2 - I1) * w1 * w2 / I3]


@misconception("euler_rhs", "not divided by the moment of inertia: w1' = (I2 - I3) w2 w3 gives I1 w1', "
               "not w1'")
def euler_rhs_not_divided(t, w, p):
    w1, w2, w3 = w
    I1, I2, I3 = p["I1"], p["I2"], p["I3"]
    return [(I2 - I3) * w2 * w3, (I3 - I1) * w3 * w1, (I1 - I2) * w1 * w2]


# --- the heavy symmetric top, most of them the guide's own (course/heavy_top.py) ----------------------------


def _rates(theta, w1, w2, w3):
    st, ct = math.sin(theta), math.cos(theta)
    return w2 / st, w1, w3 - w2 * ct / st


@misconception("top_rhs", "the guide's gyroscope program: body-frame Euler equations used in the "
               "axis-following frame (w2 w3 and -w3 w1 where w2^2 cot(theta) and -w1 w2 cot(theta) belong) "
               "and gravity with the sign of a hanging top", errata="ch05:2")
def top_rhs_seed_program(t, z, p):
    _, theta, _, w1, w2, w3 = z
    I1, I3 = p["I1"], p["I3"]
    mgl_over_I1 = p["m"] * p["g"] * p["l"] / I1
    return [*_rates(theta, w1, w2, w3),
            (1.0 - I3 / I1) * w2 * w3 - mgl_over_I1 * math.sin(theta),
            (I3 / I1 - 1.0) * w3 * w1,
            0.0]


@misconception("top_rhs", "the body-frame Euler equations used in the frame that does not spin: that "
               "frame turns at (w1, w2, w2 cot(theta)), not (w1, w2, w3), so w2^2 cot(theta) and "
               "-w1 w2 cot(theta) appear as w2 w3 and -w3 w1", errata="ch05:2")
def top_rhs_body_frame_equations(t, z, p):
    _, theta, _, w1, w2, w3 = z
    I1, I3 = p["I1"], p["I3"]
    mgl = p["m"] * p["g"] * p["l"]
    return [*_rates(theta, w1, w2, w3),
            (1.0 - I3 / I1) * w2 * w3 + mgl * math.sin(theta) / I1,
            (I3 / I1 - 1.0) * w3 * w1,
            0.0]


@misconception("top_rhs", "gravity has the wrong sign: with the centre of mass above the pivot its moment "
               "m g l sin(theta) tips the axis away from the vertical (this is the hanging top)",
               errata="ch05:3")
def top_rhs_gravity_sign(t, z, p):
    _, theta, _, w1, w2, w3 = z
    I1, I3 = p["I1"], p["I3"]
    st, ct = math.sin(theta), math.cos(theta)
    mgl = p["m"] * p["g"] * p["l"]
    return [*_rates(theta, w1, w2, w3),
            (-mgl * st - I3 * w2 * w3 + I1 * w2 * w2 * ct / st) / I1,
            (I3 * w3 - I1 * w2 * ct / st) * w1 / I1,
            0.0]


@misconception("top_rhs", "psidot taken as w3: w3 is the total spin phidot cos(theta) + psidot, so "
               "psidot = w3 - w2 cot(theta)")
def top_rhs_psidot_is_w3(t, z, p):
    _, theta, _, w1, w2, w3 = z
    I1, I3 = p["I1"], p["I3"]
    st, ct = math.sin(theta), math.cos(theta)
    mgl = p["m"] * p["g"] * p["l"]
    return [w2 / st, w1, w3,
            (mgl * st - I3 * w2 * w3 + I1 * w2 * w2 * ct / st) / I1,
            (I3 * w3 - I1 * w2 * ct / st) * w1 / I1,
            0.0]


@misconception("top_initial_state", "w3 set to psidot0: the spin about the axis also has the part "
               "phidot0 cos(theta0) of the precession")
def top_initial_state_w3_is_psidot(phi0, theta0, psi0, phidot0, thetadot0, psidot0):
    return [phi0, theta0, psi0, thetadot0, phidot0 * math.sin(theta0), psidot0]


@misconception("top_initial_state", "w2 set to phidot0: only the part phidot0 sin(theta0) of the "
               "precession is perpendicular to the axis")
def top_initial_state_w2_is_phidot(phi0, theta0, psi0, phidot0, thetadot0, psidot0):
    return [phi0, theta0, psi0, thetadot0, phidot0, phidot0 * math.cos(theta0) + psidot0]


@misconception("top_invariants", "potential energy with the sign of a hanging top: the centre of mass is "
               "l cos(theta) ABOVE the pivot, so V = +m g l cos(theta)", errata="ch05:3")
def top_invariants_hanging_potential(z, p):
    _, theta, _, w1, w2, w3 = z
    I1, I3 = p["I1"], p["I3"]
    st, ct = math.sin(theta), math.cos(theta)
    energy = 0.5 * I1 * (w1**2 + w2**2) + 0.5 * I3 * w3**2 - p["m"] * p["g"] * p["l"] * ct
    return [energy, I1 * w2 * st + I3 * w3 * ct, I3 * w3]


@misconception("top_invariants", "the vertical angular momentum counts only the spin, I3 w3 cos(theta): "
               "the transverse part I1 w2 sin(theta) is missing")
def top_invariants_vertical_spin_only(z, p):
    _, theta, _, w1, w2, w3 = z
    I1, I3 = p["I1"], p["I3"]
    ct = math.cos(theta)
    energy = 0.5 * I1 * (w1**2 + w2**2) + 0.5 * I3 * w3**2 + p["m"] * p["g"] * p["l"] * ct
    return [energy, I3 * w3 * ct, I3 * w3]

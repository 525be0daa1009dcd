"""Wrong answers to the exercises of 02-rotations that feedback can name: single-axis and Euler-angle rotation
matrices (``course/rotations.py``); the Euler-angle rate equations (``course/euler_rates.py``).
"""

from __future__ import annotations

import math

import numpy as np

from . import misconception

# --- single-axis and Euler-angle rotation matrices (course/rotations.py) ------------------------------------


def _r1(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])


def _r2(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def _r3(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


@misconception("rot3", "the active matrix (it turns vectors by +angle) was given: a frame rotation is its "
               "transpose, [[c, s, 0], [-s, c, 0], [0, 0, 1]]")
def rot3_active(angle):
    return _r3(angle).T


@misconception("rot1", "the active matrix (it turns vectors by +angle) was given: a frame rotation is its "
               "transpose, [[1, 0, 0], [0, c, s], [0, -s, c]]")
def rot1_active(angle):
    return _r1(angle).T


@misconception("rot2", "the sines of rot2 copied from rot1/rot3: about y the cyclic order is z -> x, so the "
               "frame rotation is [[c, 0, -s], [0, 1, 0], [s, 0, c]]")
def rot2_pattern_of_rot1(angle):
    return _r2(angle).T


@misconception("R313", "the rotations multiplied in the order they happen, rot3(phi) @ rot1(theta) @ "
               "rot3(psi): the first turn must act first on the components, so it goes on the right")
def R313_reversed(phi, theta, psi):
    return _r3(phi) @ _r1(theta) @ _r3(psi)


@misconception("R313", "the transpose (body to inertial) was given instead of inertial to body")
def R313_transposed(phi, theta, psi):
    return (_r3(psi) @ _r1(theta) @ _r3(phi)).T


@misconception("R321", "the rotations multiplied in the order they happen, rot3(psi) @ rot2(theta) @ "
               "rot1(phi): the yaw acts first on the components, so it goes on the right")
def R321_reversed(psi, theta, phi):
    return _r3(psi) @ _r2(theta) @ _r1(phi)


@misconception("R321", "the transpose was given: the guide prints R321 itself under the label R321^-1, "
               "so transposing its matrix gives body to inertial", errata="ch02:1")
def R321_transposed(psi, theta, phi):
    return (_r1(phi) @ _r2(theta) @ _r3(psi)).T


# --- the Euler-angle rate equations (course/euler_rates.py) -------------------------------------------------


@misconception("euler313_rates", "sin(psi) and cos(psi) swapped: phidot = (w1 sin(psi) + w2 cos(psi)) / "
               "sin(theta) and thetadot = w1 cos(psi) - w2 sin(psi)")
def euler313_sin_cos_swapped(angles, omega):
    _, theta, psi = angles
    w1, w2, w3 = omega
    st, ct, sp, cp = math.sin(theta), math.cos(theta), math.sin(psi), math.cos(psi)
    a = w1 * cp + w2 * sp
    return [a / st, w1 * sp - w2 * cp, w3 - a * ct / st]


@misconception("euler313_rates", "the forward relation (Euler rates to body angular velocity) was used "
               "where its inverse belongs")
def euler313_forward(angles, omega):
    _, theta, psi = angles
    r1, r2, r3 = omega
    st, ct, sp, cp = math.sin(theta), math.cos(theta), math.sin(psi), math.cos(psi)
    return [r1 * st * sp + r2 * cp, r1 * st * cp - r2 * sp, r1 * ct + r3]


@misconception("euler313_rates", "psidot has the wrong sign on its cot(theta) term: psidot = w3 - "
               "(w1 sin(psi) + w2 cos(psi)) cos(theta) / sin(theta)")
def euler313_psidot_sign(angles, omega):
    _, theta, psi = angles
    w1, w2, w3 = omega
    st, ct, sp, cp = math.sin(theta), math.cos(theta), math.sin(psi), math.cos(psi)
    a = w1 * sp + w2 * cp
    return [a / st, w1 * cp - w2 * sp, w3 + a * ct / st]


@misconception("euler321_rates", "sin(phi) and cos(phi) swapped: psidot = (w2 sin(phi) + w3 cos(phi)) / "
               "cos(theta) and thetadot = w2 cos(phi) - w3 sin(phi)")
def euler321_sin_cos_swapped(angles, omega):
    _, theta, phi = angles
    w1, w2, w3 = omega
    st, ct, sf, cf = math.sin(theta), math.cos(theta), math.sin(phi), math.cos(phi)
    a = w2 * cf + w3 * sf
    return [a / ct, w2 * sf - w3 * cf, w1 + a * st / ct]


@misconception("euler321_rates", "the forward relation (Euler rates to body angular velocity) was used "
               "where its inverse belongs")
def euler321_forward(angles, omega):
    _, theta, phi = angles
    psidot, thetadot, phidot = omega
    st, ct, sf, cf = math.sin(theta), math.cos(theta), math.sin(phi), math.cos(phi)
    return [phidot - psidot * st, thetadot * cf + psidot * ct * sf, -thetadot * sf + psidot * ct * cf]


@misconception("euler321_rates", "phidot has the wrong sign on its tan(theta) term: phidot = w1 + "
               "(w2 sin(phi) + w3 cos(phi)) tan(theta)")
def euler321_phidot_sign(angles, omega):
    _, theta, phi = angles
    w1, w2, w3 = omega
    st, ct, sf, cf = math.sin(theta), math.cos(theta), math.sin(phi), math.cos(phi)
    a = w2 * sf + w3 * cf
    return [a / ct, w2 * cf - w3 * sf, w1 - a * st / ct]


@misconception("attitude313_rhs", "sin(psi) and cos(psi) swapped in the 3-1-3 rate equations")
def attitude313_sin_cos_swapped(t, z, p):
    return euler313_sin_cos_swapped.implementation(z, (p["w1"], p["w2"], p["w3"]))


@misconception("attitude313_rhs", "the forward relation (Euler rates to body angular velocity) was used "
               "where its inverse belongs")
def attitude313_forward(t, z, p):
    return euler313_forward.implementation(z, (p["w1"], p["w2"], p["w3"]))

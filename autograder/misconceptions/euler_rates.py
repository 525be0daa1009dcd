"""Wrong answers to the Euler-angle rate equations (chapter 02-rotations)."""

from __future__ import annotations

import math

from ..misconception import misconception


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

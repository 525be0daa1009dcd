"""Wrong answers to ``bowl_rhs`` (particle on the inside of a spherical bowl)."""

from __future__ import annotations

import math

from ..misconception import misconception


@misconception("bowl_rhs", "phiddot is missing the thetadot^2*sin(phi)*cos(phi) term (the centripetal "
               "effect of going round the vertical)")
def bowl_no_azimuthal_term(t, z, p):
    phi, _, phidot, thetadot = z
    s, c = math.sin(phi), math.cos(phi)
    return [phidot, thetadot, -p["g"] / p["R"] * s, -2 * phidot * thetadot * c / s]


@misconception("bowl_rhs", "thetaddot set to zero: the azimuthal rate is not constant, only "
               "R^2*sin(phi)^2*thetadot is")
def bowl_constant_thetadot(t, z, p):
    phi, _, phidot, thetadot = z
    s, c = math.sin(phi), math.cos(phi)
    return [phidot, thetadot, s * c * thetadot**2 - p["g"] / p["R"] * s, 0.0]


@misconception("bowl_rhs", "thetaddot lacks the factor 2: -phidot*thetadot*cos(phi)/sin(phi)")
def bowl_thetaddot_half(t, z, p):
    phi, _, phidot, thetadot = z
    s, c = math.sin(phi), math.cos(phi)
    return [phidot, thetadot, s * c * thetadot**2 - p["g"] / p["R"] * s, -phidot * thetadot * c / s]


@misconception("bowl_rhs", "phi treated as the polar angle from the upward vertical: the gravity term has "
               "the wrong sign")
def bowl_polar_angle_gravity(t, z, p):
    phi, _, phidot, thetadot = z
    s, c = math.sin(phi), math.cos(phi)
    return [phidot, thetadot, s * c * thetadot**2 + p["g"] / p["R"] * s, -2 * phidot * thetadot * c / s]

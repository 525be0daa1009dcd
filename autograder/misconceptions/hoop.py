"""Wrong answers to ``hoop_rhs`` (bead on a hoop spinning about its vertical diameter)."""

from __future__ import annotations

import math

from ..misconception import misconception


@misconception("hoop_rhs", "the centrifugal term Omega^2*sin(theta)*cos(theta) is missing: that is a hoop "
               "at rest (a pendulum)")
def hoop_no_centrifugal(t, z, p):
    theta, thetadot = z
    return [thetadot, -p["g"] / p["R"] * math.sin(theta)]


@misconception("hoop_rhs", "centrifugal term written Omega^2*sin(theta): the centrifugal force "
               "m*Omega^2*R*sin(theta) is horizontal, only its cos(theta) share lies along the hoop")
def hoop_centrifugal_not_projected(t, z, p):
    theta, thetadot = z
    return [thetadot, p["Omega"] ** 2 * math.sin(theta) - p["g"] / p["R"] * math.sin(theta)]


@misconception("hoop_rhs", "gravity with the wrong sign (theta taken from the top of the hoop)")
def hoop_gravity_sign(t, z, p):
    theta, thetadot = z
    return [thetadot, math.sin(theta) * (p["Omega"] ** 2 * math.cos(theta) + p["g"] / p["R"])]


@misconception("hoop_rhs", "centrifugal term with Omega instead of Omega^2")
def hoop_omega_not_squared(t, z, p):
    theta, thetadot = z
    return [thetadot, math.sin(theta) * (p["Omega"] * math.cos(theta) - p["g"] / p["R"])]

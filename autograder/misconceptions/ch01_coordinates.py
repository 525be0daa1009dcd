"""Wrong answers to the exercises of 01-coordinates that feedback can name: cylindrical, spherical and path
coordinates (``course/coordinates.py``); the particle in a spherical bowl (``course/bowl.py``).
"""

from __future__ import annotations

import math

from . import misconception

# --- cylindrical, spherical and path coordinates (course/coordinates.py) ------------------------------------


@misconception("cylindrical_acceleration", "the Coriolis term 2*rdot*thetadot is missing from a_theta")
def cylindrical_no_coriolis(r, rdot, rddot, thetadot, thetaddot, zddot):
    return [rddot - r * thetadot**2, r * thetaddot, zddot]


@misconception("cylindrical_acceleration",
               "the centripetal term has the wrong sign: a_r = rddot + r*thetadot^2 "
               "(it points toward the axis)")
def cylindrical_centripetal_sign(r, rdot, rddot, thetadot, thetaddot, zddot):
    return [rddot + r * thetadot**2, r * thetaddot + 2 * rdot * thetadot, zddot]


@misconception("cylindrical_acceleration", "the Coriolis term lacks its factor 2: rdot*thetadot instead of "
               "2*rdot*thetadot (one comes from d(e_r)/dt, the other from d(r thetadot)/dt)")
def cylindrical_coriolis_half(r, rdot, rddot, thetadot, thetaddot, zddot):
    return [rddot - r * thetadot**2, r * thetaddot + rdot * thetadot, zddot]


@misconception("spherical_acceleration",
               "a_rho is missing the -rho*thetadot^2*sin(phi)^2 term of the azimuthal motion")
def spherical_no_azimuthal_centripetal(rho, rhodot, rhoddot, phi, phidot, phiddot, thetadot, thetaddot):
    s, c = math.sin(phi), math.cos(phi)
    return [rhoddot - rho * phidot**2,
            rho * phiddot + 2 * rhodot * phidot - rho * thetadot**2 * s * c,
            rho * thetaddot * s + 2 * rhodot * thetadot * s + 2 * rho * phidot * thetadot * c]


@misconception("spherical_acceleration", "a_phi is missing the -rho*thetadot^2*sin(phi)*cos(phi) term")
def spherical_no_phi_centripetal(rho, rhodot, rhoddot, phi, phidot, phiddot, thetadot, thetaddot):
    s, c = math.sin(phi), math.cos(phi)
    return [rhoddot - rho * phidot**2 - rho * thetadot**2 * s**2,
            rho * phiddot + 2 * rhodot * phidot,
            rho * thetaddot * s + 2 * rhodot * thetadot * s + 2 * rho * phidot * thetadot * c]


@misconception("spherical_acceleration", "a_theta is missing the 2*rho*phidot*thetadot*cos(phi) term")
def spherical_no_theta_coriolis(rho, rhodot, rhoddot, phi, phidot, phiddot, thetadot, thetaddot):
    s, c = math.sin(phi), math.cos(phi)
    return [rhoddot - rho * phidot**2 - rho * thetadot**2 * s**2,
            rho * phiddot + 2 * rhodot * phidot - rho * thetadot**2 * s * c,
            rho * thetaddot * s + 2 * rhodot * thetadot * s]


@misconception("spherical_acceleration", "phi treated as the elevation from the xy-plane (MATLAB's sph2cart) "
               "instead of the polar angle from +z: sin and cos of phi swapped", errata="ch01:3")
def spherical_elevation_convention(rho, rhodot, rhoddot, phi, phidot, phiddot, thetadot, thetaddot):
    s, c = math.cos(phi), math.sin(phi)
    return [rhoddot - rho * phidot**2 - rho * thetadot**2 * s**2,
            rho * phiddot + 2 * rhodot * phidot - rho * thetadot**2 * s * c,
            rho * thetaddot * s + 2 * rhodot * thetadot * s + 2 * rho * phidot * thetadot * c]


@misconception("radius_of_curvature", "returned the curvature |y''|/(1+y'^2)^(3/2), not its reciprocal")
def curvature_not_radius(dydx, d2ydx2):
    return abs(d2ydx2) / (1 + dydx**2) ** 1.5


@misconception("radius_of_curvature", "the slope factor (1+y'^2)^(3/2) is left out: 1/|y''| holds only where "
               "the path is level")
def radius_without_slope(dydx, d2ydx2):
    return math.inf if d2ydx2 == 0 else 1 / abs(d2ydx2)


@misconception("radius_of_curvature", "the radius carries the sign of y'' (it is a length; the sign only "
               "says which side the centre is on)")
def radius_signed(dydx, d2ydx2):
    return math.inf if d2ydx2 == 0 else (1 + dydx**2) ** 1.5 / d2ydx2


@misconception("intrinsic_acceleration", "normal part written sdot^2 * rho instead of sdot^2 / rho")
def intrinsic_normal_times_rho(sdot, sddot, rho):
    return [sddot, sdot**2 * rho]


@misconception("intrinsic_acceleration", "normal part written sdot / rho (the speed is squared)")
def intrinsic_normal_not_squared(sdot, sddot, rho):
    return [sddot, sdot / rho]


@misconception("intrinsic_acceleration", "components in the wrong order: [a_n, a_t]")
def intrinsic_swapped(sdot, sddot, rho):
    return [sdot**2 / rho, sddot]


# --- the particle in a spherical bowl (course/bowl.py) ------------------------------------------------------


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

"""Wrong answers to the exercises of 04-rotating-frames that feedback can name: velocities and accelerations
in rotating frames (``course/rotating_frames.py``); the bead on a spinning hoop (``course/hoop.py``).
"""

from __future__ import annotations

import math

import numpy as np

from . import misconception

# --- velocities and accelerations in rotating frames (course/rotating_frames.py) ----------------------------


def _v(x):
    return np.asarray(x, dtype=float)


@misconception("absolute_velocity", "the transport term omega x r is missing: a point at rest in a turning "
               "frame still moves")
def velocity_no_transport(v_O, omega, r, v_rel):
    return _v(v_O) + _v(v_rel)


@misconception("absolute_velocity", "cross product in the wrong order: r x omega instead of omega x r")
def velocity_cross_reversed(v_O, omega, r, v_rel):
    return _v(v_O) + np.cross(_v(r), _v(omega)) + _v(v_rel)


@misconception("absolute_acceleration", "the Coriolis term 2 omega x v_rel is missing")
def acceleration_no_coriolis(a_O, omega, alpha, r, v_rel, a_rel):
    w, r = _v(omega), _v(r)
    return _v(a_O) + np.cross(_v(alpha), r) + np.cross(w, np.cross(w, r)) + _v(a_rel)


@misconception("absolute_acceleration", "the Coriolis term lacks its factor 2: omega x v_rel")
def acceleration_coriolis_half(a_O, omega, alpha, r, v_rel, a_rel):
    w, r = _v(omega), _v(r)
    return (_v(a_O) + np.cross(_v(alpha), r) + np.cross(w, np.cross(w, r)) + np.cross(w, _v(v_rel))
            + _v(a_rel))


@misconception("absolute_acceleration", "the centripetal term omega x (omega x r) is missing")
def acceleration_no_centripetal(a_O, omega, alpha, r, v_rel, a_rel):
    w, r = _v(omega), _v(r)
    return _v(a_O) + np.cross(_v(alpha), r) + 2 * np.cross(w, _v(v_rel)) + _v(a_rel)


@misconception("absolute_acceleration", "the angular-acceleration (Euler) term alpha x r is missing")
def acceleration_no_euler(a_O, omega, alpha, r, v_rel, a_rel):
    w, r = _v(omega), _v(r)
    return _v(a_O) + np.cross(w, np.cross(w, r)) + 2 * np.cross(w, _v(v_rel)) + _v(a_rel)


@misconception("rotating_table_reaction", "only the table's centripetal part m r Omega^2: the mass's own "
               "motion on the track (Coriolis 2 m Omega v and m v^2/r) is forgotten")
def table_only_omega(m, r, Omega, v):
    return [-m * r * Omega**2, 0.0, 0.0]


@misconception("rotating_table_reaction", "added the two centripetal parts m (r Omega^2 + v^2/r) but left "
               "out the Coriolis part 2 m Omega v")
def table_no_coriolis(m, r, Omega, v):
    return [-m * (r * Omega**2 + v**2 / r), 0.0, 0.0]


@misconception("rotating_table_reaction", "the reaction points outward: the track must pull the mass toward "
               "the centre (radial component negative)")
def table_outward(m, r, Omega, v):
    return [m * r * (Omega + v / r) ** 2, 0.0, 0.0]


@misconception("propeller_tip_velocity", "second derivatives (centripetal terms) used for a velocity: "
               "omega x (omega x r) in place of omega x r", errata="ch04:1")
def propeller_second_derivatives(v_O, omega_plane, r_hub, omega_prop, r_tip):
    wp, wt = _v(omega_plane), _v(omega_plane) + _v(omega_prop)
    return _v(v_O) + np.cross(wp, np.cross(wp, _v(r_hub))) + np.cross(wt, np.cross(wt, _v(r_tip)))


@misconception("propeller_tip_velocity", "the plane's rate is not added to the propeller's: the tip turns at "
               "omega_plane + omega_prop")
def propeller_rates_not_added(v_O, omega_plane, r_hub, omega_prop, r_tip):
    return _v(v_O) + np.cross(_v(omega_plane), _v(r_hub)) + np.cross(_v(omega_prop), _v(r_tip))


@misconception("propeller_tip_velocity", "the hub's motion omega_plane x r_hub is left out")
def propeller_no_hub_term(v_O, omega_plane, r_hub, omega_prop, r_tip):
    return _v(v_O) + np.cross(_v(omega_plane) + _v(omega_prop), _v(r_tip))


@misconception("absolute_angular_acceleration", "angular accelerations added like angular velocities: the term "
               "omega_plane x omega_rel (the fuselage carrying the propeller's axis round) is missing")
def angular_acceleration_no_cross(alpha_plane, omega_plane, omega_rel, alpha_rel):
    return _v(alpha_plane) + _v(alpha_rel)


@misconception("absolute_angular_acceleration", "cross product in the wrong order: omega_rel x omega_plane "
               "instead of omega_plane x omega_rel")
def angular_acceleration_cross_reversed(alpha_plane, omega_plane, omega_rel, alpha_rel):
    return _v(alpha_plane) + _v(alpha_rel) + np.cross(_v(omega_rel), _v(omega_plane))


@misconception("absolute_angular_acceleration", "a Coriolis-like factor 2 on omega_plane x omega_rel: the "
               "factor 2 belongs to a point's acceleration, not to an angular acceleration")
def angular_acceleration_factor_two(alpha_plane, omega_plane, omega_rel, alpha_rel):
    return _v(alpha_plane) + _v(alpha_rel) + 2.0 * np.cross(_v(omega_plane), _v(omega_rel))


def _tip(a_O, omega_plane, alpha_plane, r_hub, omega_prop, alpha_prop, r_tip, *, cross=True, add_rates=True,
         hub=True):
    w_p, a_p, r_hub, w_r, a_r, r_tip = (_v(x) for x in (omega_plane, alpha_plane, r_hub, omega_prop, alpha_prop,
                                                       r_tip))
    a_hub = np.cross(a_p, r_hub) + np.cross(w_p, np.cross(w_p, r_hub)) if hub else 0.0
    w = w_p + w_r if add_rates else w_r
    alpha = (a_p if add_rates else 0.0) + a_r + (np.cross(w_p, w_r) if cross else 0.0)
    return _v(a_O) + a_hub + np.cross(alpha, r_tip) + np.cross(w, np.cross(w, r_tip))


@misconception("propeller_tip_acceleration", "the propeller's angular acceleration taken as alpha_plane + "
               "alpha_prop: the term omega_plane x omega_prop is missing")
def tip_acceleration_no_cross(a_O, omega_plane, alpha_plane, r_hub, omega_prop, alpha_prop, r_tip):
    return _tip(a_O, omega_plane, alpha_plane, r_hub, omega_prop, alpha_prop, r_tip, cross=False)


@misconception("propeller_tip_acceleration", "the tip turns with the propeller's relative rate only: its "
               "angular velocity is omega_plane + omega_prop")
def tip_acceleration_rates_not_added(a_O, omega_plane, alpha_plane, r_hub, omega_prop, alpha_prop, r_tip):
    return _tip(a_O, omega_plane, alpha_plane, r_hub, omega_prop, alpha_prop, r_tip, add_rates=False)


@misconception("propeller_tip_acceleration", "the hub's acceleration alpha_plane x r_hub + omega_plane x "
               "(omega_plane x r_hub) is left out")
def tip_acceleration_no_hub(a_O, omega_plane, alpha_plane, r_hub, omega_prop, alpha_prop, r_tip):
    return _tip(a_O, omega_plane, alpha_plane, r_hub, omega_prop, alpha_prop, r_tip, hub=False)


@misconception("propeller_tip_acceleration", "the tip described in the fuselage frame without the Coriolis "
               "term 2 omega_plane x (omega_prop x r_tip)")
def tip_acceleration_no_coriolis(a_O, omega_plane, alpha_plane, r_hub, omega_prop, alpha_prop, r_tip):
    w_p, a_p, w_r, a_r, r_tip = (_v(x) for x in (omega_plane, alpha_plane, omega_prop, alpha_prop, r_tip))
    r = _v(r_hub) + r_tip
    a_rel = np.cross(a_r, r_tip) + np.cross(w_r, np.cross(w_r, r_tip))
    return _v(a_O) + np.cross(a_p, r) + np.cross(w_p, np.cross(w_p, r)) + a_rel


# --- the bead on a spinning hoop (course/hoop.py) -----------------------------------------------------------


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

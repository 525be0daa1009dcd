"""Wrong answers to the chapter 04 rotating-frame functions."""

from __future__ import annotations

import numpy as np

from ..misconception import misconception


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
               "omega x (omega x r) in place of omega x r", errata="rotating_frames:1")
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

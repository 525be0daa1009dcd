"""Absolute velocity and acceleration with a rotating reference frame (the guide's 2.5, 2.6, 6.3, 6.4).

A frame B has its origin O moving with velocity ``v_O`` and acceleration ``a_O`` and turns with angular
velocity ``omega`` and angular acceleration ``alpha``.  A point P is at ``r`` from O and moves relative to B
with ``v_rel`` and ``a_rel`` (the rates an observer riding on B measures).  Then::

    v_P = v_O + omega x r + v_rel
    a_P = a_O + alpha x r + omega x (omega x r) + 2 omega x v_rel + a_rel
                 Euler      centripetal           Coriolis

Every vector here is given in *inertial* components (whatever the frame it is measured in), length 3.
"""

from __future__ import annotations

import numpy as np

from dyncourse.validation import as_vector, require_finite, require_positive

__all__ = [
    "absolute_acceleration",
    "absolute_angular_acceleration",
    "absolute_velocity",
    "propeller_tip_acceleration",
    "propeller_tip_velocity",
    "rotating_table_reaction",
]

SKETCH_TABLE = r"""
   Top view: the table turns at Omega about O; the mass m runs round a concentric track of radius r
   at constant speed v relative to the table.

                 . - ~ ~ - .            e_theta (tangential, counter-clockwise)
             .'      Omega   '.             ^
            /       ___        \            |
           |       (_O_)--r-----m  -->  e_r (radial, outward)
            \       \__/       /
             '.              .'        inertial angular rate of m: Omega + v / r
                 ' - ~ ~ - '
"""

SKETCH_PROPELLER = r"""
            omega_prop (relative to the fuselage)
              <-.
           ___|__|__________________
   tip *--|hub|         fuselage    \____ O: the plane's reference point, velocity v_O,
          |___|____________O________/     angular velocity omega_plane
              r_tip     <-- r_hub --
"""


def absolute_velocity(v_O, omega, r, v_rel):
    """Inertial velocity of a point described in a moving, rotating frame: ``v_O + omega x r + v_rel``.

    Parameters
    ----------
    v_O : array_like, shape (3,)
        Velocity of the frame's origin O, m/s.
    omega : array_like, shape (3,)
        Angular velocity of the frame, rad/s.
    r : array_like, shape (3,)
        Position of the point from O, m.
    v_rel : array_like, shape (3,)
        Velocity of the point relative to the frame, m/s.

    Returns
    -------
    ndarray, shape (3,)
    """
    v_O, omega, r, v_rel = (as_vector(n, x, 3) for n, x in
                            (("v_O", v_O), ("omega", omega), ("r", r), ("v_rel", v_rel)))
    return v_O + np.cross(omega, r) + v_rel


def absolute_acceleration(a_O, omega, alpha, r, v_rel, a_rel):
    """Inertial acceleration of a point described in a rotating frame.

    ``a_O + alpha x r + omega x (omega x r) + 2 omega x v_rel + a_rel``.

    Parameters
    ----------
    a_O : array_like, shape (3,)
        Acceleration of the frame's origin, m/s^2.
    omega, alpha : array_like, shape (3,)
        Angular velocity (rad/s) and angular acceleration (rad/s^2) of the frame.
    r : array_like, shape (3,)
        Position of the point from O, m.
    v_rel, a_rel : array_like, shape (3,)
        Velocity and acceleration of the point relative to the frame, m/s and m/s^2.

    Returns
    -------
    ndarray, shape (3,)
    """
    a_O, omega, alpha, r, v_rel, a_rel = (
        as_vector(n, x, 3) for n, x in (("a_O", a_O), ("omega", omega), ("alpha", alpha), ("r", r),
                                        ("v_rel", v_rel), ("a_rel", a_rel)))
    return (a_O + np.cross(alpha, r) + np.cross(omega, np.cross(omega, r))
            + 2.0 * np.cross(omega, v_rel) + a_rel)


def rotating_table_reaction(m, r, Omega, v):
    """Force the track exerts on a mass running round a concentric track on a turning table.

    The table turns at the constant rate ``Omega`` and the mass moves at the constant speed ``v`` relative
    to it (positive in the sense of the table's rotation), so in the inertial frame it goes round a circle
    of radius ``r`` at the constant rate ``Omega + v / r``.  Its acceleration is purely centripetal, so
    the track must push it toward the centre with ``m r (Omega + v/r)^2 = m (r Omega^2 + 2 Omega v + v^2/r)``:
    the table's centripetal part, the Coriolis part and the relative motion's own centripetal part.
    Gravity and the table's normal force balance and are left out.

    Parameters
    ----------
    m : float
        Mass, kg (> 0).
    r : float
        Radius of the track, m (> 0).
    Omega : float
        Angular velocity of the table, rad/s (counter-clockwise positive).
    v : float
        Speed of the mass relative to the table, m/s, positive in the sense of Omega.

    Returns
    -------
    ndarray, shape (3,)
        ``[radial (outward positive), tangential (along e_theta, counter-clockwise seen from above, the
        sense of positive Omega), vertical (up)]``, N.
    """
    m = require_positive("m", m)
    r = require_positive("r", r)
    Omega = require_finite("Omega", Omega)
    v = require_finite("v", v)
    return np.array([-m * r * (Omega + v / r) ** 2, 0.0, 0.0])


def propeller_tip_velocity(v_O, omega_plane, r_hub, omega_prop, r_tip):
    """Inertial velocity of a propeller tip: ``v_O + w_plane x r_hub + (w_plane + w_prop) x r_tip``.

    The hub is fixed in the fuselage, so it moves with the plane's rotation; the tip is fixed in the
    propeller, which turns at ``omega_plane + omega_prop`` (angular velocities add).  Only first
    derivatives of positions appear: this is a velocity.

    Parameters
    ----------
    v_O : array_like, shape (3,)
        Velocity of the plane's reference point, m/s.
    omega_plane : array_like, shape (3,)
        Angular velocity of the fuselage, rad/s.
    r_hub : array_like, shape (3,)
        Position of the hub from the reference point, m.
    omega_prop : array_like, shape (3,)
        Angular velocity of the propeller *relative to the fuselage*, rad/s.
    r_tip : array_like, shape (3,)
        Position of the tip from the hub, m.

    Returns
    -------
    ndarray, shape (3,)
    """
    v_O, w_plane, r_hub, w_prop, r_tip = (
        as_vector(n, x, 3) for n, x in (("v_O", v_O), ("omega_plane", omega_plane), ("r_hub", r_hub),
                                        ("omega_prop", omega_prop), ("r_tip", r_tip)))
    return v_O + np.cross(w_plane, r_hub) + np.cross(w_plane + w_prop, r_tip)


def absolute_angular_acceleration(alpha_plane, omega_plane, omega_rel, alpha_rel):
    """Angular acceleration of a body turning relative to a turning frame: a chain of two frames.

    The body (a propeller) turns at ``omega_rel`` relative to a frame (the fuselage) that turns at
    ``omega_plane``, so its angular velocity is ``omega_plane + omega_rel``.  Differentiating in the
    inertial frame, ``omega_rel`` changes both because it changes as seen in the fuselage (``alpha_rel``)
    and because the fuselage carries it round (``omega_plane x omega_rel``)::

        alpha = alpha_plane + alpha_rel + omega_plane x omega_rel

    Parameters
    ----------
    alpha_plane : array_like, shape (3,)
        Angular acceleration of the frame, rad/s^2.
    omega_plane : array_like, shape (3,)
        Angular velocity of the frame, rad/s.
    omega_rel : array_like, shape (3,)
        Angular velocity of the body relative to the frame, rad/s.
    alpha_rel : array_like, shape (3,)
        Rate of change of ``omega_rel`` as seen in the frame, rad/s^2.

    Returns
    -------
    ndarray, shape (3,)
        All vectors are in inertial components.
    """
    a_p, w_p, w_r, a_r = (as_vector(n, x, 3) for n, x in (("alpha_plane", alpha_plane), ("omega_plane", omega_plane),
                                                          ("omega_rel", omega_rel), ("alpha_rel", alpha_rel)))
    return a_p + a_r + np.cross(w_p, w_r)


def propeller_tip_acceleration(a_O, omega_plane, alpha_plane, r_hub, omega_prop, alpha_prop, r_tip):
    """Inertial acceleration of a propeller tip: the hub rides on the fuselage, the tip on the propeller.

    The hub is fixed in the fuselage, a rigid body turning at ``omega_plane``; the tip is fixed in the
    propeller, a rigid body turning at ``omega = omega_plane + omega_prop`` with the angular acceleration
    of :func:`absolute_angular_acceleration`.  Each fixed point of a rigid body accelerates like
    ``a_base + alpha x r + omega x (omega x r)``, applied once per link of the chain.

    Parameters
    ----------
    a_O : array_like, shape (3,)
        Acceleration of the plane's reference point, m/s^2.
    omega_plane, alpha_plane : array_like, shape (3,)
        Angular velocity (rad/s) and angular acceleration (rad/s^2) of the fuselage.
    r_hub : array_like, shape (3,)
        Position of the hub from the reference point (fixed in the fuselage), m.
    omega_prop, alpha_prop : array_like, shape (3,)
        Angular velocity of the propeller relative to the fuselage (rad/s) and its rate of change as
        seen in the fuselage (rad/s^2).
    r_tip : array_like, shape (3,)
        Position of the tip from the hub (fixed in the propeller), m.

    Returns
    -------
    ndarray, shape (3,)
        All vectors are in inertial components.
    """
    a_O, w_p, a_p, r_hub, w_r, a_r, r_tip = (
        as_vector(n, x, 3) for n, x in (("a_O", a_O), ("omega_plane", omega_plane), ("alpha_plane", alpha_plane),
                                        ("r_hub", r_hub), ("omega_prop", omega_prop), ("alpha_prop", alpha_prop),
                                        ("r_tip", r_tip)))
    a_hub = a_O + np.cross(a_p, r_hub) + np.cross(w_p, np.cross(w_p, r_hub))
    w = w_p + w_r
    alpha = a_p + a_r + np.cross(w_p, w_r)
    return a_hub + np.cross(alpha, r_tip) + np.cross(w, np.cross(w, r_tip))

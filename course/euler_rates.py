"""Euler-angle rate equations: from body angular velocity to angle rates (chapter 02-rotations).

A body's angular velocity is the sum of the three turning rates, each about its own axis:

* 3-1-3 ``(phi, theta, psi)``: ``omega = phidot n3 + thetadot a1 + psidot b3`` (``a1`` the line of nodes).
  In body components (apply the later turns to each axis)::

      w1 = phidot sin(theta) sin(psi) + thetadot cos(psi)
      w2 = phidot sin(theta) cos(psi) - thetadot sin(psi)
      w3 = phidot cos(theta)          + psidot

  and solving for the rates::

      phidot   = (w1 sin(psi) + w2 cos(psi)) / sin(theta)
      thetadot =  w1 cos(psi) - w2 sin(psi)
      psidot   =  w3 - (w1 sin(psi) + w2 cos(psi)) cos(theta) / sin(theta)

* 3-2-1 ``(psi, theta, phi)``: ``omega = psidot n3 + thetadot a2 + phidot b1``, so::

      w1 = phidot - psidot sin(theta)
      w2 = thetadot cos(phi) + psidot cos(theta) sin(phi)
      w3 = -thetadot sin(phi) + psidot cos(theta) cos(phi)

      psidot   = (w2 sin(phi) + w3 cos(phi)) / cos(theta)
      thetadot =  w2 cos(phi) - w3 sin(phi)
      phidot   =  w1 + (w2 sin(phi) + w3 cos(phi)) tan(theta)

Each set has a singular orientation where the first and third turning axes line up and the rates are
no longer determined (gimbal lock): ``sin(theta) = 0`` for 3-1-3, ``cos(theta) = 0`` for 3-2-1.
"""

from __future__ import annotations

import math

import numpy as np

from dyncourse.model import Model, Parameter, State
from dyncourse.validation import as_state, as_vector, require_params

from .rotations import R313

__all__ = [
    "ATTITUDE313",
    "GIMBAL_LOCK_TOL",
    "attitude313_rhs",
    "euler313_rates",
    "euler321_rates",
    "omega313",
    "omega321",
]

GIMBAL_LOCK_TOL = 1e-9
"""``|sin(theta)|`` (3-1-3) or ``|cos(theta)|`` (3-2-1) below which the rates are refused as singular."""

ANGLES_313 = ("phi", "theta", "psi")
ANGLES_321 = ("psi", "theta", "phi")


def _gimbal_check(value: float, what: str, theta: float) -> None:
    if abs(value) < GIMBAL_LOCK_TOL:
        raise ValueError(
            f"gimbal lock: {what} = {value:.3g} at theta = {theta!r}; the rates are undefined there "
            "(the first and third rotation axes coincide)"
        )


def euler313_rates(angles, omega):
    """3-1-3 Euler-angle rates from the body components of the angular velocity.

    Parameters
    ----------
    angles : array_like, shape (3,)
        ``[phi, theta, psi]`` [rad].
    omega : array_like, shape (3,)
        ``[w1, w2, w3]``, the angular velocity in body components [rad/s].

    Returns
    -------
    ndarray, shape (3,)
        ``[phidot, thetadot, psidot]`` [rad/s].

    Raises
    ------
    ValueError
        At gimbal lock, ``sin(theta) = 0``.
    """
    _, theta, psi = as_state(angles, ANGLES_313)
    w1, w2, w3 = as_vector("omega", omega, 3)
    st, ct = math.sin(theta), math.cos(theta)
    _gimbal_check(st, "sin(theta)", theta)
    sp, cp = math.sin(psi), math.cos(psi)
    a = w1 * sp + w2 * cp  # the angular velocity's component along n3 x a1, times sin(theta)
    return np.array([a / st, w1 * cp - w2 * sp, w3 - a * ct / st])


def euler321_rates(angles, omega):
    """3-2-1 (yaw, pitch, roll) rates from the body components of the angular velocity.

    Parameters
    ----------
    angles : array_like, shape (3,)
        ``[psi, theta, phi]`` (yaw, pitch, roll) [rad].
    omega : array_like, shape (3,)
        ``[w1, w2, w3]`` in body components [rad/s].

    Returns
    -------
    ndarray, shape (3,)
        ``[psidot, thetadot, phidot]`` [rad/s].

    Raises
    ------
    ValueError
        At gimbal lock, ``cos(theta) = 0`` (pitch of +-90 degrees).
    """
    _, theta, phi = as_state(angles, ANGLES_321)
    w1, w2, w3 = as_vector("omega", omega, 3)
    st, ct = math.sin(theta), math.cos(theta)
    _gimbal_check(ct, "cos(theta)", theta)
    sf, cf = math.sin(phi), math.cos(phi)
    a = w2 * sf + w3 * cf
    return np.array([a / ct, w2 * cf - w3 * sf, w1 + a * st / ct])


def omega313(angles, rates):
    """Body components of the angular velocity from 3-1-3 angles and rates (the forward relation).

    Parameters
    ----------
    angles : array_like, shape (3,)
        ``[phi, theta, psi]`` [rad].
    rates : array_like, shape (3,)
        ``[phidot, thetadot, psidot]`` [rad/s].

    Returns
    -------
    ndarray, shape (3,)
        ``[w1, w2, w3]`` [rad/s]; defined at every orientation, gimbal lock included.
    """
    _, theta, psi = as_state(angles, ANGLES_313)
    phidot, thetadot, psidot = as_vector("rates", rates, 3)
    st, ct, sp, cp = math.sin(theta), math.cos(theta), math.sin(psi), math.cos(psi)
    return np.array([
        phidot * st * sp + thetadot * cp,
        phidot * st * cp - thetadot * sp,
        phidot * ct + psidot,
    ])


def omega321(angles, rates):
    """Body components of the angular velocity from 3-2-1 angles and rates (the forward relation).

    Parameters
    ----------
    angles : array_like, shape (3,)
        ``[psi, theta, phi]`` [rad].
    rates : array_like, shape (3,)
        ``[psidot, thetadot, phidot]`` [rad/s].

    Returns
    -------
    ndarray, shape (3,)
        ``[w1, w2, w3]`` [rad/s].
    """
    _, theta, phi = as_state(angles, ANGLES_321)
    psidot, thetadot, phidot = as_vector("rates", rates, 3)
    st, ct, sf, cf = math.sin(theta), math.cos(theta), math.sin(phi), math.cos(phi)
    return np.array([
        phidot - psidot * st,
        thetadot * cf + psidot * ct * sf,
        -thetadot * sf + psidot * ct * cf,
    ])


def attitude313_rhs(t, z, p):
    """Attitude of a body turning at a constant body angular velocity, in 3-1-3 angles.

    Parameters
    ----------
    t : float
        Time [s] (unused).
    z : array_like, shape (3,)
        ``[phi, theta, psi]`` [rad].
    p : dict
        ``{"w1", "w2", "w3"}``: the constant body components of the angular velocity [rad/s].

    Returns
    -------
    ndarray, shape (3,)
        ``[phidot, thetadot, psidot]`` from :func:`euler313_rates`.
    """
    q = require_params(p, ("w1", "w2", "w3"))
    return euler313_rates(z, (q["w1"], q["w2"], q["w3"]))


def _omega_inertial(i: int):
    def invariant(z, p):
        return float((R313(*z).T @ np.array([p["w1"], p["w2"], p["w3"]]))[i])

    invariant.__name__ = f"omega_n{i + 1}"
    invariant.__doc__ = (
        f"Inertial component n{i + 1} of the angular velocity: a body whose angular velocity is constant "
        "in body components turns about an axis fixed in space, at a constant rate."
    )
    return invariant


def _sample_attitude(rng, p):
    # Away from gimbal lock: sin(theta) >= sin(0.2) ~ 0.2.
    return np.array([rng.uniform(-math.pi, math.pi), rng.uniform(0.2, 2.9), rng.uniform(-math.pi, math.pi)])


SKETCH = r"""
            n3
            |   b3  (body axis 3, tilted by theta from n3)
            |  /
            | /  theta
            |/_________ n2        phi: precession of the line of nodes a1 about n3
           / \                    theta: nutation about a1
          /   \  a1 (line of nodes, at angle phi from n1)
         n1                       psi: spin about b3
"""

ATTITUDE313 = Model(
    name="attitude313",
    rhs=attitude313_rhs,
    states=(
        State("phi", "rad", "3-1-3 precession angle"),
        State("theta", "rad", "3-1-3 nutation angle (singular at 0 and pi)"),
        State("psi", "rad", "3-1-3 spin angle"),
    ),
    parameters=(
        Parameter("w1", 0.3, "rad/s", -1.0, 1.0, "body angular velocity, component 1"),
        Parameter("w2", -0.2, "rad/s", -1.0, 1.0, "body angular velocity, component 2"),
        Parameter("w3", 1.0, "rad/s", -1.0, 1.0, "body angular velocity, component 3"),
    ),
    sample_state=_sample_attitude,
    invariants={f"omega_n{i + 1}": _omega_inertial(i) for i in range(3)},
    sketch=SKETCH,
)
"""3-1-3 attitude kinematics at constant body angular velocity; invariants: its inertial components.

::

""" + "\n".join("    " + line for line in SKETCH.strip("\n").splitlines())

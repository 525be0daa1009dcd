"""The simple pendulum (chapter 00-simulation; the guide's in-class problem 6.2).

A point mass ``m`` on a massless, inextensible string of length ``l``, swinging in a vertical plane.
``theta`` is measured from the downward vertical, positive counter-clockwise.  Newton's second law in
polar components (``e_r`` along the string, away from the pivot; ``e_theta`` along the motion):

* tangential: ``m l thetaddot = -m g sin(theta)``, so ``thetaddot = -(g / l) sin(theta)``;
* radial: ``-T + m g cos(theta) = -m l thetadot**2``, so ``T = m g cos(theta) + m l thetadot**2``.

The tangential equation is the equation of motion; the radial one only tells the tension.  The energy
``E = m l**2 thetadot**2 / 2 - m g l cos(theta)`` is conserved.  ``SKETCH`` below draws the system.
"""

from __future__ import annotations

import math

import numpy as np

from dyncourse import systems
from dyncourse.simulate import Event, simulate
from dyncourse.validation import as_state, require_finite, require_params

__all__ = [
    "PENDULUM",
    "STATE_NAMES",
    "pendulum_energy",
    "pendulum_jacobian",
    "pendulum_period",
    "pendulum_rhs",
    "pendulum_tension",
]

STATE_NAMES = ("theta", "thetadot")

SKETCH = r"""
      pivot O
  ///////o///////
         |\
         | \
         |  \  l  (string in tension T)
         |th \
         |    \
         :     (m)      theta from the downward vertical,
         :              positive counter-clockwise
         v  g
"""


def pendulum_rhs(t, z, p):
    """Right-hand side of the pendulum's equation of motion.

    Parameters
    ----------
    t : float
        Time [s] (unused: the pendulum is autonomous).
    z : array_like, shape (2,)
        ``[theta, thetadot]``: angle from the downward vertical [rad] and its rate [rad/s].
    p : dict
        ``{"g": gravity [m/s^2], "l": string length [m]}``; both positive.

    Returns
    -------
    ndarray, shape (2,)
        ``[thetadot, -(g / l) sin(theta)]``.
    """
    theta, thetadot = as_state(z, STATE_NAMES)
    q = require_params(p, ("g", "l"), positive=("g", "l"))
    return np.array([thetadot, -q["g"] / q["l"] * math.sin(theta)])


def pendulum_jacobian(t, z, p):
    """Jacobian ``d(rhs)/dz`` of :func:`pendulum_rhs` (for implicit solvers and linearisation)."""
    theta, _ = as_state(z, STATE_NAMES)
    q = require_params(p, ("g", "l"), positive=("g", "l"))
    return np.array([[0.0, 1.0], [-q["g"] / q["l"] * math.cos(theta), 0.0]])


def pendulum_tension(z, p):
    """Tension in the string at state ``z``.

    Parameters
    ----------
    z : array_like, shape (2,)
        ``[theta, thetadot]`` [rad, rad/s].
    p : dict
        ``{"m": mass [kg], "g": gravity [m/s^2], "l": length [m]}``; all positive.

    Returns
    -------
    float
        ``T = m g cos(theta) + m l thetadot**2`` [N]: the string's pull balances the radial part of
        gravity and supplies the centripetal force.  A negative value means the string would go slack.
    """
    theta, thetadot = as_state(z, STATE_NAMES)
    q = require_params(p, ("m", "g", "l"), positive=("m", "g", "l"))
    return q["m"] * q["g"] * math.cos(theta) + q["m"] * q["l"] * thetadot**2


def pendulum_energy(z, p):
    """Total mechanical energy ``m l**2 thetadot**2 / 2 - m g l cos(theta)`` [J] (zero level at the pivot)."""
    theta, thetadot = as_state(z, STATE_NAMES)
    q = require_params(p, ("m", "g", "l"), positive=("m", "g", "l"))
    m, g, l = q["m"], q["g"], q["l"]
    return 0.5 * m * l**2 * thetadot**2 - m * g * l * math.cos(theta)


def _thetadot_upcrossing(t, z, p):
    return z[1]


def pendulum_period(theta0, p, *, rtol=1e-11, atol=1e-12):
    """Period of the pendulum released from rest at ``theta0``, found by simulation.

    Released from rest at ``|theta0|``, the pendulum swings down with ``thetadot < 0`` and comes to rest
    again at ``-|theta0|`` half a period later, where ``thetadot`` crosses zero *upwards*.  Looking only
    for upward crossings (``direction=+1``) keeps the solver from reporting the rest state at ``t = 0``.
    By symmetry the period depends on ``|theta0|`` only.

    Parameters
    ----------
    theta0 : float
        Release angle [rad], ``0 < |theta0| < pi``.
    p : dict
        ``{"g": ..., "l": ...}``, positive.
    rtol, atol : float
        Solver tolerances (tight by default: the result is compared with the elliptic-integral period).

    Returns
    -------
    float
        The period [s].
    """
    theta0 = require_finite("theta0", theta0)
    if not 0.0 < abs(theta0) < math.pi:
        raise ValueError(
            f"theta0 must satisfy 0 < |theta0| < pi (nothing swings from 0 or from pi), got {theta0}"
        )
    q = require_params(p, ("g", "l"), positive=("g", "l"))
    # An upper bound on the half period, from K(m) <= (pi/2) / sqrt(1 - m) with m = sin^2(theta0/2); the
    # run stops at the event long before it.
    t_max = 2.0 * math.pi * math.sqrt(q["l"] / q["g"]) / math.cos(abs(theta0) / 2.0)
    res = simulate(
        pendulum_rhs,
        (0.0, t_max),
        [abs(theta0), 0.0],
        q,
        events=Event(_thetadot_upcrossing, terminal=True, direction=1.0, name="at_rest"),
        method="DOP853",
        rtol=rtol,
        atol=atol,
    )
    if res.terminated_by != "at_rest":
        raise RuntimeError(f"the pendulum did not come back to rest before t = {t_max:g} s: {res.message}")
    return 2.0 * float(res.t_events["at_rest"][0])


def _sample_state(rng, p):
    # Angles short of the inverted position; rates up to a little more than a release from the horizontal
    # reaches at the bottom (sqrt(2 g / l)).
    omega = math.sqrt(p["g"] / p["l"])
    return np.array([rng.uniform(-3.0, 3.0), rng.uniform(-1.5 * omega, 1.5 * omega)])


PENDULUM = systems.PENDULUM.model(
    rhs=pendulum_rhs,
    sample_state=_sample_state,
    invariants={"energy": pendulum_energy},
    jacobian=pendulum_jacobian,
    sketch=SKETCH,
)
"""The pendulum model with the guide's values g = 9.81 m/s^2, l = 1 m, m = 0.3 kg (sketch in ``SKETCH``)."""

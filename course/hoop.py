r"""A bead sliding without friction on a hoop spun at a constant rate about its vertical diameter.

::

              ^ Omega (held constant by a motor)
              |
           .--+--.           theta: angle of the bead from the bottom of the hoop,
         /    |    \                 measured at the centre C
        |     |     |        R:     radius of the hoop
        |     C     |        gravity g straight down
        |     |\    |
        |     |th\  |
         \    |    * bead
           '--+--'
              |

In the frame turning with the hoop the bead moves on a fixed circle, pushed by gravity and by the
centrifugal force ``m Omega^2 R sin(theta)`` away from the axis (the Coriolis force is normal to the hoop's
plane and is taken by the hoop).  Along the hoop::

    thetaddot = sin(theta) (Omega^2 cos(theta) - g / R)

Equilibria: the bottom (stable while ``Omega^2 < g / R``, with small oscillations at
``sqrt(g/R - Omega^2)``), the top (always unstable) and, once ``Omega^2 > g / R``, a pair at
``cos(theta) = g / (R Omega^2)``, stable, oscillating at ``Omega sin(theta)``.

Energy is *not* conserved.  To hold Omega constant while the bead moves in and out, the motor must apply a
torque (the bead's angular momentum about the axis, ``m R^2 sin^2(theta) Omega``, changes); the hoop's
sideways push on the bead does work at the rate ``P = 2 m R^2 Omega^2 sin(theta) cos(theta) thetadot``.
What is conserved is the Jacobi integral, the energy seen in the rotating frame with the centrifugal
potential ``-m Omega^2 R^2 sin^2(theta) / 2``.
"""

from __future__ import annotations

import math

import numpy as np

from dyncourse import systems
from dyncourse.validation import as_state, require_params

__all__ = ["HOOP", "hoop_energy", "hoop_equilibria", "hoop_jacobi", "hoop_jacobian", "hoop_power", "hoop_rhs"]

STATE_NAMES = ("theta", "thetadot")

SKETCH = r"""
              ^ Omega (held constant)
              |
           .--+--.
         /    |    \
        |     |     |       theta from the bottom, at the centre C
        |     C     |       bead pushed out by m Omega^2 R sin(theta)
        |     |\    |       and pulled down by m g
        |     |th\  |
         \    |    * bead
           '--+--'
              |
"""


def _unpack(z, p):
    z = as_state(z, STATE_NAMES)
    q = require_params(p, ("g", "R", "Omega"), positive=("R",), nonnegative=("g",))
    return z, q


def hoop_rhs(t, z, p):
    """Right-hand side of the bead-on-a-spinning-hoop equation.

    Parameters
    ----------
    t : float
        Time, s (unused).
    z : array_like, shape (2,)
        ``[theta, thetadot]``: angle from the bottom of the hoop (rad) and its rate (rad/s).
    p : dict
        ``{"g": gravity m/s^2, "R": hoop radius m, "Omega": spin rate rad/s}``.

    Returns
    -------
    ndarray, shape (2,)
        ``[thetadot, sin(theta) (Omega^2 cos(theta) - g/R)]``.
    """
    z, q = _unpack(z, p)
    theta, thetadot = z
    return np.array([thetadot, math.sin(theta) * (q["Omega"] ** 2 * math.cos(theta) - q["g"] / q["R"])])


def hoop_jacobian(t, z, p):
    """Jacobian of :func:`hoop_rhs`: ``[[0, 1], [Omega^2 cos(2 theta) - (g/R) cos(theta), 0]]``."""
    z, q = _unpack(z, p)
    theta = z[0]
    d_thetaddot = q["Omega"] ** 2 * math.cos(2 * theta) - q["g"] / q["R"] * math.cos(theta)
    return np.array([[0.0, 1.0], [d_thetaddot, 0.0]])


def hoop_jacobi(z, p):
    """Jacobi integral per unit mass, J/kg (conserved).

    ``R^2 thetadot^2 / 2 - Omega^2 R^2 sin^2(theta) / 2 - g R cos(theta)``: kinetic energy relative to the
    hoop plus the gravitational and centrifugal potentials.
    """
    z, q = _unpack(z, p)
    theta, thetadot = z
    R = q["R"]
    return 0.5 * R**2 * (thetadot**2 - q["Omega"] ** 2 * math.sin(theta) ** 2) - q["g"] * R * math.cos(theta)


def hoop_energy(z, p):
    """Mechanical energy per unit mass, J/kg, in the inertial frame (not conserved; see the module notes).

    ``R^2 (thetadot^2 + Omega^2 sin^2(theta)) / 2 - g R cos(theta)``: the hoop's spin adds the kinetic energy
    of the bead's motion round the axis.
    """
    z, q = _unpack(z, p)
    theta, thetadot = z
    R = q["R"]
    return 0.5 * R**2 * (thetadot**2 + q["Omega"] ** 2 * math.sin(theta) ** 2) - q["g"] * R * math.cos(theta)


def hoop_power(z, p):
    """Power per unit mass the hoop delivers to the bead, W/kg.

    ``2 R^2 Omega^2 sin(theta) cos(theta) thetadot`` = ``d(hoop_energy)/dt`` along the motion.
    """
    z, q = _unpack(z, p)
    theta, thetadot = z
    return 2.0 * q["R"] ** 2 * q["Omega"] ** 2 * math.sin(theta) * math.cos(theta) * thetadot


def hoop_equilibria(p):
    """Equilibrium angles in [0, pi] and their stability.

    Returns
    -------
    list of (float, bool)
        ``(theta, stable)`` for the bottom, the top and, when ``Omega^2 > g/R``, the off-axis angle
        ``arccos(g / (R Omega^2))`` (its mirror image ``-theta`` is an equilibrium too).  At exactly
        ``Omega^2 = g/R`` the bottom is neutrally stable to first order and reported as stable.
    """
    q = require_params(p, ("g", "R", "Omega"), positive=("R",), nonnegative=("g",))
    w2, g_R = q["Omega"] ** 2, q["g"] / q["R"]
    out = [(0.0, w2 <= g_R), (math.pi, False)]
    if w2 > g_R:
        out.append((math.acos(g_R / w2), True))
    return out


def _sample_state(rng, p):
    return np.array([rng.uniform(-3.0, 3.0), rng.uniform(-1.0, 1.0) * math.sqrt(p["g"] / p["R"])])


HOOP = systems.HOOP.model(
    rhs=hoop_rhs,
    sample_state=_sample_state,
    invariants={"jacobi": hoop_jacobi},
    jacobian=hoop_jacobian,
    sketch=SKETCH,
)

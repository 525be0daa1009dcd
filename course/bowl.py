"""A particle sliding without friction on the inside of a spherical bowl (the guide's marble in a bowl, 5.1).

The particle stays on the sphere of radius R about the bowl's centre O, so two angles describe it:
``phi`` from the downward vertical through O (``phi = 0`` at the bottom) and the azimuth ``theta``.
Its position from O is ``R (sin(phi) cos(theta), sin(phi) sin(theta), -cos(phi))``.

The equations come from the spherical acceleration with ``rho = R`` fixed, written for an angle measured
from the bottom (``phi_polar = pi - phi``)::

    phiddot   = sin(phi) cos(phi) thetadot^2 - (g / R) sin(phi)
    thetaddot = -2 phidot thetadot cos(phi) / sin(phi)

The second line is conservation of ``R^2 sin^2(phi) thetadot`` (no torque about the vertical: gravity is
vertical and the normal force passes through O).  It divides by ``sin(phi)``: at the bottom the azimuth is
undefined and the equations are singular there.  A run with non-zero angular momentum never reaches the
bottom; a run with none (a plane swing) passes through it and must be done as a pendulum instead.

The model assumes that the particle presses on the bowl (:func:`bowl_normal_force` > 0) and, for a
hemispherical bowl, that it stays below the rim (``phi < pi/2``); both depend on the initial conditions.
The guide's marble *rolls*; a rolling solid ball also stores rotational energy (its translational inertia is
effectively 7/5 of its mass), which this sliding model leaves out.
"""

from __future__ import annotations

import math

import numpy as np

from dyncourse.model import Model, Parameter, State
from dyncourse.validation import as_state, require_params

__all__ = ["BOWL", "bowl_angular_momentum", "bowl_energy", "bowl_normal_force", "bowl_position", "bowl_rhs"]

STATE_NAMES = ("phi", "theta", "phidot", "thetadot")

SKETCH = r"""
      rim  ________O________  rim        O: centre of the sphere, radius R
           \       |       /             phi: angle from the downward vertical
            \      |      /              theta: azimuth about the vertical through O
             \     |phi  /
              \    |   * m               gravity g straight down
               \   |  /  R
                `--+--'
                 bottom (phi = 0, singular)
"""


def _unpack(z, p):
    z = as_state(z, STATE_NAMES)
    q = require_params(p, ("g", "R"), positive=("R",), nonnegative=("g",))
    return z, q


def bowl_rhs(t, z, p):
    """Right-hand side of the bowl's equations of motion.

    Parameters
    ----------
    t : float
        Time, s (unused: the system is autonomous).
    z : array_like, shape (4,)
        ``[phi, theta, phidot, thetadot]``: angle from the bottom, azimuth (rad) and their rates (rad/s).
    p : dict
        ``{"g": gravity m/s^2, "R": bowl radius m}``.

    Returns
    -------
    ndarray, shape (4,)
        ``[phidot, thetadot, phiddot, thetaddot]``.

    Raises
    ------
    ValueError
        At the bottom of the bowl (``sin(phi) = 0``), where the azimuth is undefined; and for a bad state
        or parameters.
    """
    z, q = _unpack(z, p)
    phi, _, phidot, thetadot = z
    s, c = math.sin(phi), math.cos(phi)
    if abs(s) < 1e-12:
        raise ValueError(
            f"bowl_rhs is singular at phi = {phi!r}: sin(phi) = 0 is the bottom (or top) of the sphere, "
            "where the azimuth theta is undefined; start off the bottom with thetadot != 0, "
            "or treat a swing through the bottom as a pendulum"
        )
    phiddot = s * c * thetadot**2 - q["g"] / q["R"] * s
    thetaddot = -2.0 * phidot * thetadot * c / s
    return np.array([phidot, thetadot, phiddot, thetaddot])


def bowl_energy(z, p):
    """Mechanical energy per unit mass, J/kg: ``R^2 (phidot^2 + sin^2(phi) thetadot^2) / 2 - g R cos(phi)``.

    Zero of potential energy at the height of the centre O.
    """
    z, q = _unpack(z, p)
    phi, _, phidot, thetadot = z
    R = q["R"]
    return 0.5 * R**2 * (phidot**2 + math.sin(phi) ** 2 * thetadot**2) - q["g"] * R * math.cos(phi)


def bowl_angular_momentum(z, p):
    """Angular momentum per unit mass about the vertical through O, m^2/s: ``R^2 sin^2(phi) thetadot``."""
    z, q = _unpack(z, p)
    return q["R"] ** 2 * math.sin(z[0]) ** 2 * z[3]


def bowl_normal_force(z, p):
    """Normal force per unit mass the bowl exerts on the particle, N/kg (toward O when positive).

    ``N/m = R (phidot^2 + sin^2(phi) thetadot^2) + g cos(phi)``: the radial part of ``F = m a``.  The
    frictionless-contact model holds while it is positive; a negative value means the particle would leave
    the surface.
    """
    z, q = _unpack(z, p)
    phi, _, phidot, thetadot = z
    return q["R"] * (phidot**2 + math.sin(phi) ** 2 * thetadot**2) + q["g"] * math.cos(phi)


def bowl_position(z, p):
    """Cartesian position ``[x, y, z]`` from O (z up) of a state or of a trajectory (rows = times).

    This is what MATLAB's ``sph2cart`` was used for in the guide; note that ``phi`` is measured from the
    downward vertical, so ``z = -R cos(phi)``.
    """
    arr = np.asarray(z, dtype=float)
    q = require_params(p, ("R",), positive=("R",))
    rows = arr[None, :] if arr.ndim == 1 else arr
    if rows.ndim != 2 or rows.shape[1] != 4:
        raise ValueError(f"z must have shape (4,) or (N, 4) [{', '.join(STATE_NAMES)}], got {arr.shape}")
    phi, theta = rows[:, 0], rows[:, 1]
    xyz = q["R"] * np.column_stack([np.sin(phi) * np.cos(theta), np.sin(phi) * np.sin(theta), -np.cos(phi)])
    return xyz[0] if arr.ndim == 1 else xyz


def _sample_state(rng, p):
    # Between the bottom and the rim, with a non-zero azimuthal rate so the run keeps off the bottom.
    phi = rng.uniform(0.2, 1.3)
    thetadot = rng.choice([-1.0, 1.0]) * rng.uniform(0.5, 1.5) * math.sqrt(p["g"] / p["R"])
    phidot = rng.uniform(-0.5, 0.5) * math.sqrt(p["g"] / p["R"])
    return np.array([phi, rng.uniform(-math.pi, math.pi), phidot, thetadot])


BOWL = Model(
    name="bowl",
    rhs=bowl_rhs,
    states=(
        State("phi", "rad", "angle from the downward vertical (0 at the bottom)"),
        State("theta", "rad", "azimuth about the vertical"),
        State("phidot", "rad/s", "rate of phi"),
        State("thetadot", "rad/s", "rate of theta"),
    ),
    parameters=(
        Parameter("g", 9.81, "m/s^2", 1.0, 20.0, "gravitational acceleration"),
        Parameter("R", 0.5, "m", 0.1, 5.0, "radius of the bowl"),
    ),
    sample_state=_sample_state,
    invariants={"energy": bowl_energy, "angular_momentum_z": bowl_angular_momentum},
    sketch=SKETCH,
)

r"""The heavy symmetric top on a fixed pivot (chapter 05-euler-equations; the guide's sections 6.5 and 7.2).

``SKETCH`` below draws the top; ``HEAVY_TOP``'s docstring shows it too.

Coordinates and frames
----------------------
3-1-3 Euler angles ``(phi, theta, psi)`` take the inertial frame ``N`` (``n3`` up) to the body frame
``B``.  Stopping after the first two turns gives the frame ``E`` (Resal's frame, the guide's "psi = 0"
frame): ``e3 = b3`` is the symmetry axis and ``e1`` the line of nodes, but ``E`` does not spin with the
body.  Its angular velocity is ``Omega = phidot n3 + thetadot e1`` and that of the body is
``omega = Omega + psidot e3``; with ``n3 = sin(theta) e2 + cos(theta) e3``, in ``E`` components::

    omega = (w1, w2, w3) = (thetadot, phidot sin(theta), phidot cos(theta) + psidot)
    Omega = (w1, w2, w2 cot(theta))

Equations of motion
-------------------
Because the top is symmetric, its inertia about the pivot is ``diag(I1, I1, I3)`` in ``E`` as well as in
``B``, so ``H_O = (I1 w1, I1 w2, I3 w3)``.  Gravity ``-m g n3`` acting at ``l e3`` has the moment
``M_O = l e3 x (-m g n3) = m g l sin(theta) e1``.  Differentiating ``H_O`` in the turning frame ``E``,
``dH/dt|_E + Omega x H = M``, gives::

    I1 w1' = m g l sin(theta) - I3 w2 w3 + I1 w2^2 cot(theta)
    I1 w2' = I3 w3 w1 - I1 w1 w2 cot(theta)
    I3 w3' = 0
    phidot = w2 / sin(theta),  thetadot = w1,  psidot = w3 - w2 cot(theta)

The ``cot(theta)`` terms are what the frame's own rate ``Omega_3 = w2 cot(theta)`` puts into ``Omega x H``.
The body-frame Euler equations assume the frame turns with the body, at ``omega``, and so put ``w3`` where
``w2 cot(theta)`` belongs: ``I1 w2 w3`` for ``I1 w2^2 cot(theta)`` and ``-I1 w3 w1`` for ``-I1 w1 w2 cot(theta)``.

Integrals of the motion: the energy ``I1 (w1^2 + w2^2) / 2 + I3 w3^2 / 2 + m g l cos(theta)``, the
angular momentum about the vertical ``H_z = I1 w2 sin(theta) + I3 w3 cos(theta)`` (gravity has no moment
about ``n3``) and about the symmetry axis ``H_3 = I3 w3``.  With ``u = cos(theta)`` they leave one
equation, ``udot^2 = f(u)`` with ``f`` a cubic (see :func:`nutation_bounds`): ``theta`` nods between two
roots of ``f``.

Default values
--------------
The guide's gyroscope: ``I1 = 2.5 kg m^2`` (about the pivot), ``I3 = 1.0 kg m^2``, started at ``theta0 =
30 deg`` with ``phidot0 = 3 rad/s``, ``thetadot0 = 0`` and ``psidot0 = 100 rad/s``.  Its ``m``, ``l`` and
``g`` do not go with those moments (see the errata), so the course uses a body that does: a uniform thin
disc of ``m = 8 kg`` and radius ``0.5 m`` whose centre is ``l = 0.5 m`` from the pivot, with ``g = 9.81
m/s^2``.  Then ``I3 = m r^2 / 2 = 1.0`` and ``I1 = m r^2 / 4 + m l^2 = 2.5``.  From the guide's start this
top nods between about 26.3 and 30 degrees about 6.5 times a second while precessing slowly
(about 0.38 rad/s).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from dyncourse import systems
from dyncourse.validation import as_state, require_finite, require_params

from .euler_rates import GIMBAL_LOCK_TOL

__all__ = [
    "GYROSCOPE_Z0",
    "HEAVY_TOP",
    "STATE_NAMES",
    "NutationBounds",
    "nutation_bounds",
    "steady_precession_rates",
    "symmetry_axis",
    "top_euler_rates",
    "top_initial_state",
    "top_invariants",
    "top_rhs",
]

STATE_NAMES = ("phi", "theta", "psi", "w1", "w2", "w3")
PARAMETER_NAMES = ("I1", "I3", "m", "g", "l")


def _params(p) -> dict[str, float]:
    return require_params(p, PARAMETER_NAMES, positive=("I1", "I3"), nonnegative=("m", "g", "l"))


def _sin_theta(theta: float, name: str = "theta") -> float:
    st = math.sin(theta)
    if abs(st) < GIMBAL_LOCK_TOL:
        raise ValueError(
            f"{name} = {theta!r} puts the symmetry axis on the vertical (sin(theta) = 0): gimbal lock of the "
            "3-1-3 angles, where phi and psi and the frame that follows the axis are undefined"
        )
    return st


def top_rhs(t, z, p):
    """Right-hand side of the heavy symmetric top's equations of motion.

    Parameters
    ----------
    t : float
        Time [s] (unused: the top is autonomous).
    z : array_like, shape (6,)
        ``[phi, theta, psi, w1, w2, w3]``: 3-1-3 Euler angles [rad] (``theta`` from the upward vertical)
        and the body's angular velocity in the frame that follows the symmetry axis but not the spin
        [rad/s]: ``w1 = thetadot``, ``w2 = phidot sin(theta)``, ``w3 = phidot cos(theta) + psidot``.
    p : dict
        ``{"I1": transverse moment about the pivot, "I3": axial moment [kg m^2] (both > 0), "m": mass
        [kg], "g": gravity [m/s^2], "l": pivot to centre of mass, upward along the axis [m]}`` (``m``,
        ``g``, ``l`` >= 0).

    Returns
    -------
    ndarray, shape (6,)
        ``[phidot, thetadot, psidot, w1dot, w2dot, w3dot]``.

    Raises
    ------
    ValueError
        For a malformed state or parameters, or at ``sin(theta) = 0`` where the angles are singular.
    """
    _, theta, _, w1, w2, w3 = as_state(z, STATE_NAMES)
    q = _params(p)
    I1, I3 = q["I1"], q["I3"]
    st = _sin_theta(theta)
    cot = math.cos(theta) / st
    mgl = q["m"] * q["g"] * q["l"]
    return np.array([
        w2 / st,
        w1,
        w3 - w2 * cot,
        (mgl * st - I3 * w2 * w3 + I1 * w2 * w2 * cot) / I1,
        (I3 * w3 - I1 * w2 * cot) * w1 / I1,
        0.0,
    ])


def top_initial_state(phi0, theta0, psi0, phidot0, thetadot0, psidot0):
    """State vector for :func:`top_rhs` from Euler angles and Euler-angle rates.

    Parameters
    ----------
    phi0, theta0, psi0 : float
        3-1-3 Euler angles [rad]; ``sin(theta0)`` must not be zero.
    phidot0, thetadot0, psidot0 : float
        Their rates [rad/s].

    Returns
    -------
    ndarray, shape (6,)
        ``[phi0, theta0, psi0, thetadot0, phidot0 sin(theta0), phidot0 cos(theta0) + psidot0]``.
    """
    names = ("phi0", "theta0", "psi0", "phidot0", "thetadot0", "psidot0")
    values = [require_finite(n, v) for n, v in zip(names, (phi0, theta0, psi0, phidot0, thetadot0, psidot0),
                                                   strict=True)]
    phi0, theta0, psi0, phidot0, thetadot0, psidot0 = values
    st = _sin_theta(theta0, "theta0")
    return np.array([phi0, theta0, psi0, thetadot0, phidot0 * st, phidot0 * math.cos(theta0) + psidot0])


def top_invariants(z, p):
    """The top's three integrals of motion at state ``z``.

    Parameters
    ----------
    z : array_like, shape (6,)
        State as for :func:`top_rhs`.
    p : dict
        Parameters as for :func:`top_rhs`.

    Returns
    -------
    ndarray, shape (3,)
        ``[E, H_z, H_3]``: the energy ``I1 (w1^2 + w2^2)/2 + I3 w3^2/2 + m g l cos(theta)`` [J] (zero of
        potential at the pivot's height), the angular momentum about the upward vertical through the
        pivot ``I1 w2 sin(theta) + I3 w3 cos(theta)`` and about the symmetry axis ``I3 w3`` [kg m^2/s].
    """
    _, theta, _, w1, w2, w3 = as_state(z, STATE_NAMES)
    q = _params(p)
    I1, I3 = q["I1"], q["I3"]
    st, ct = math.sin(theta), math.cos(theta)
    energy = 0.5 * I1 * (w1 * w1 + w2 * w2) + 0.5 * I3 * w3 * w3 + q["m"] * q["g"] * q["l"] * ct
    return np.array([energy, I1 * w2 * st + I3 * w3 * ct, I3 * w3])


def top_euler_rates(z):
    """Euler-angle rates ``[phidot, thetadot, psidot]`` [rad/s] at state ``z`` (singular at sin(theta)=0)."""
    _, theta, _, w1, w2, w3 = as_state(z, STATE_NAMES)
    st = _sin_theta(theta)
    return np.array([w2 / st, w1, w3 - w2 * math.cos(theta) / st])


def symmetry_axis(phi, theta):
    """Unit vector along the top's symmetry axis, in inertial components (``n3`` up).

    Parameters
    ----------
    phi, theta : float
        Precession and tilt angles [rad]; the spin angle does not move the axis.

    Returns
    -------
    ndarray, shape (3,)
        ``[sin(theta) sin(phi), -sin(theta) cos(phi), cos(theta)]`` (the third row of ``R313``).
    """
    phi = require_finite("phi", phi)
    theta = require_finite("theta", theta)
    st = math.sin(theta)
    return np.array([st * math.sin(phi), -st * math.cos(phi), math.cos(theta)])


class NutationBounds(NamedTuple):
    """The band in which the top's axis nods: ``u = cos(theta)`` stays in ``[u_low, u_high]``."""

    u_low: float
    u_high: float
    theta_min: float
    theta_max: float


def _nutation_cubic(z0, p) -> tuple[np.ndarray, float]:
    _, theta, _, w1, w2, w3 = as_state(z0, STATE_NAMES)
    q = _params(p)
    I1, I3 = q["I1"], q["I3"]
    energy, h_z, h_3 = top_invariants(z0, q)
    alpha = (2.0 * energy - I3 * w3 * w3) / I1  # 2 (E - I3 w3^2/2) / I1: what is left for tilt and precession
    beta = 2.0 * q["m"] * q["g"] * q["l"] / I1
    a, b = h_z / I1, h_3 / I1
    # f(u) = (alpha - beta u)(1 - u^2) - (a - b u)^2, expanded, highest power first.
    coeffs = np.array([beta, -(alpha + b * b), 2.0 * a * b - beta, alpha - a * a])
    return coeffs, math.cos(theta)


def nutation_bounds(z0, p):
    """Limits of the nutation from the state ``z0``: the roots of the cubic in ``u = cos(theta)``.

    The energy and the two angular momenta give ``I1 phidot sin^2(theta) = H_z - H_3 u`` and, with
    ``udot = -sin(theta) thetadot``, ``udot^2 = f(u) = (alpha - beta u)(1 - u^2) - (a - b u)^2`` where
    ``alpha = 2 (E - H_3^2 / (2 I3)) / I1``, ``beta = 2 m g l / I1``, ``a = H_z / I1`` and ``b = H_3 / I1``.
    The motion keeps ``f(u) >= 0``; ``f(-1)`` and ``f(1)`` are ``<= 0``, so ``u`` stays between the two
    roots of ``f`` that bracket ``cos(theta0)`` (the third root lies beyond ``u = 1``).

    Parameters
    ----------
    z0 : array_like, shape (6,)
        State as for :func:`top_rhs`.
    p : dict
        Parameters as for :func:`top_rhs`.

    Returns
    -------
    NutationBounds
        ``(u_low, u_high, theta_min, theta_max)`` with ``theta_min = arccos(u_high)``; the two coincide
        for steady precession.
    """
    coeffs, u0 = _nutation_cubic(z0, p)
    scale = float(np.max(np.abs(coeffs)))
    if scale == 0.0:  # a top at rest with no gravity stays where it is
        return NutationBounds(u0, u0, math.acos(u0), math.acos(u0))
    roots = np.roots(coeffs / scale)
    # Roots near a double root may come out as a complex pair with a tiny imaginary part.
    real = [float(r.real) for r in roots if abs(r.imag) <= 1e-7 * (1.0 + abs(r.real)) and -1.0 < r.real < 1.0]
    breaks = sorted({-1.0, 1.0, *real})
    f = np.poly1d(coeffs)
    lo, hi = u0, u0
    # u0 lies in (or, when it is itself a turning point, at the edge of) the interval where f >= 0.  A
    # root computed at u0 can land a rounding error on either side of it, so take the allowed interval
    # nearest to u0 rather than one that must contain it to a fixed tolerance.
    allowed = [(left, right) for left, right in zip(breaks[:-1], breaks[1:], strict=True)
               if right > left and f(0.5 * (left + right)) > 0.0]
    if allowed:
        lo, hi = min(allowed, key=lambda iv: max(iv[0] - u0, u0 - iv[1], 0.0))
    lo, hi = min(lo, u0), max(hi, u0)
    return NutationBounds(lo, hi, math.acos(hi), math.acos(lo))


def steady_precession_rates(theta, spin, p, *, spin_is="w3"):
    """The two precession rates at which the top turns steadily at a fixed tilt ``theta``.

    Steady precession (``theta`` constant, ``w1 = 0``) needs ``w1' = 0`` in :func:`top_rhs`:
    ``I1 cos(theta) phidot^2 - I3 w3 phidot + m g l = 0``, or with ``w3 = phidot cos(theta) + psidot``,
    ``(I1 - I3) cos(theta) phidot^2 - I3 psidot phidot + m g l = 0``.

    Parameters
    ----------
    theta : float
        Tilt of the axis from the upward vertical [rad], ``sin(theta) != 0``.
    spin : float
        ``w3``, the body's angular velocity about the axis (``spin_is="w3"``), or the relative spin rate
        ``psidot`` (``spin_is="psidot"``) [rad/s].
    p : dict
        Parameters as for :func:`top_rhs`.
    spin_is : {"w3", "psidot"}
        Which spin ``spin`` is.

    Returns
    -------
    (slow, fast) : tuple of float
        The two roots ``phidot`` [rad/s], smaller magnitude first.  For a fast top ``slow ~ m g l /
        (I3 w3)`` and ``fast ~ I3 w3 / (I1 cos(theta))``; ``fast`` is infinite where the quadratic term
        vanishes (``theta = pi/2``).

    Raises
    ------
    ValueError
        If the top spins too slowly for steady precession at this tilt (no real root).
    """
    theta = require_finite("theta", theta)
    spin = require_finite("spin", spin)
    _sin_theta(theta)
    q = _params(p)
    I1, I3, mgl = q["I1"], q["I3"], q["m"] * q["g"] * q["l"]
    if spin_is == "w3":
        a = I1 * math.cos(theta)
    elif spin_is == "psidot":
        a = (I1 - I3) * math.cos(theta)
    else:
        raise ValueError(f"spin_is must be 'w3' or 'psidot', got {spin_is!r}")
    b, c = -I3 * spin, mgl
    disc = b * b - 4.0 * a * c
    if disc < 0.0:
        raise ValueError(
            f"no steady precession at theta = {theta:g} rad with {spin_is} = {spin:g} rad/s: the top "
            f"spins too slowly; it needs (I3 {spin_is})^2 >= {4.0 * a * c:g} (kg m^2/s)^2"
        )
    # The cancellation-free pair of quadratic roots: c/q and q/a.
    qq = -0.5 * (b + math.copysign(math.sqrt(disc), b))
    small = c / qq if qq != 0.0 else 0.0
    large = qq / a if a != 0.0 else math.copysign(math.inf, qq)
    return (small, large) if abs(small) <= abs(large) else (large, small)


def _sample_state(rng, p):
    # theta in [0.2, 2.9] keeps sin(theta) >= 0.2; modest rates keep a short reference run cheap.
    return np.array([
        rng.uniform(-math.pi, math.pi),
        rng.uniform(0.2, 2.9),
        rng.uniform(-math.pi, math.pi),
        rng.uniform(-2.0, 2.0),
        rng.uniform(-2.0, 2.0),
        rng.uniform(-20.0, 20.0),
    ])


def _invariant(i: int, name: str, doc: str):
    def invariant(z, p):
        return float(top_invariants(z, p)[i])

    invariant.__name__ = name
    invariant.__doc__ = doc
    return invariant


SKETCH = r"""
            n3 (up)
            |          b3 = e3 (symmetry axis)
            | theta   /
            |<------>/
            |      (G)   centre of mass, l from O along b3;
            |      /|    the body spins (psidot) about b3
            |     / | m g
            |    /  v
            |   /
            |  /
   ---------O------------ pivot, fixed
           /
          e1  line of nodes, at angle phi from n1 (precession about n3)
"""

GYROSCOPE_Z0 = top_initial_state(0.0, math.radians(30.0), 0.0, 3.0, 0.0, 100.0)
"""The guide's initial condition: theta0 = 30 deg, phidot0 = 3 rad/s, psidot0 = 100 rad/s, the rest zero."""

HEAVY_TOP = systems.HEAVY_TOP.model(
    rhs=top_rhs,
    sample_state=_sample_state,
    invariants={
        "energy": _invariant(0, "energy", "Kinetic plus potential energy [J]."),
        "H_vertical": _invariant(1, "H_vertical", "Angular momentum about the upward vertical [kg m^2/s]."),
        "H_axis": _invariant(2, "H_axis", "Angular momentum about the symmetry axis [kg m^2/s]."),
    },
    sketch=SKETCH,
)
"""The heavy symmetric top with the guide's moments and a consistent disc (m = 8 kg, l = 0.5 m, g = 9.81).

::

""" + "\n".join("    " + line for line in SKETCH.strip("\n").splitlines())

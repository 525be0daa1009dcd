"""Model of the top animator: trajectories of the heavy symmetric top, ready to be played back.

:func:`top_trajectory` integrates ``top_rhs`` (the course's reference, or a student's own function with
the same signature) with :func:`dyncourse.simulate.simulate` from the guide's kind of start: tilt
``theta0``, precession rate ``phidot0``, spin rate ``psidot0``, no initial nodding (``thetadot0 = 0``).
It returns a :class:`TopTrajectory` with the Euler angles, the body axes in inertial components (for
drawing), the three integrals of motion along the run, and what kind of nutation to expect.

Kinds of nutation (the path of the axis tip on the unit sphere).  With ``u = cos(theta)`` the precession
rate is ``phidot = (H_z - H_3 u) / (I1 sin^2(theta))``; ``theta`` nods between the two roots of the
energy cubic (``course.heavy_top.nutation_bounds``).  Evaluating ``H_z - H_3 u`` at both ends tells:

* same sign at both ends: **monotonic** (wavy) precession, the tip never turns back;
* opposite signs: **looping**, ``phidot`` reverses every nod and the tip draws loops;
* zero at one end: **cusped**, the tip stops there (this is the top released with ``phidot0 = 0``);
* both ends together: **steady precession**.

A run stops early (with a message) if the axis comes within half a degree of the vertical, where the
3-1-3 angles are singular and ``top_rhs`` refuses to go on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from course.heavy_top import (
    HEAVY_TOP,
    STATE_NAMES,
    nutation_bounds,
    steady_precession_rates,
    top_initial_state,
    top_invariants,
    top_rhs,
)
from dyncourse.simulate import Event, simulate
from dyncourse.validation import require_finite, require_positive

__all__ = [
    "PRESETS",
    "axis_deviation",
    "TopTrajectory",
    "body_axes",
    "nutation_kind",
    "preset",
    "top_trajectory",
]

SIN_LIMIT = math.sin(math.radians(0.5))
"""A run stops when ``|sin(theta)|`` falls below this (half a degree from the vertical)."""

PRESETS = ("cusped", "looping", "monotonic", "steady precession", "guide's gyroscope")


def preset(name: str, p=None) -> dict[str, float]:
    """Initial conditions showing each kind of nutation, for parameters ``p`` (default ``HEAVY_TOP``).

    All but the guide's gyroscope start at 30 degrees with ``psidot0 = 30 rad/s``, fast enough to
    precess steadily there, and ``phidot0`` a fraction of the slow steady rate ``Omega_s``: 0 (cusps),
    ``-Omega_s / 2`` (loops), ``+Omega_s / 2`` (waves), ``Omega_s`` (no nutation).  The guide's
    gyroscope is its own example: ``psidot0 = 100 rad/s``, ``phidot0 = 3 rad/s`` at 30 degrees.

    Returns
    -------
    dict
        ``{"spin": psidot0 [rad/s], "precession": phidot0 [rad/s], "tilt": theta0 [deg], "duration": [s]}``.
    """
    p = HEAVY_TOP.defaults() if p is None else p
    if name == "guide's gyroscope":
        return {"spin": 100.0, "precession": 3.0, "tilt": 30.0, "duration": 10.0}
    spin, tilt = 30.0, 30.0
    slow, _ = steady_precession_rates(math.radians(tilt), spin, p, spin_is="psidot")
    factor = {"cusped": 0.0, "looping": -0.5, "monotonic": 0.5, "steady precession": 1.0}
    if name not in factor:
        raise ValueError(f"unknown preset {name!r}; presets: {', '.join(PRESETS)}")
    return {"spin": spin, "precession": factor[name] * slow, "tilt": tilt, "duration": 5.0}


def nutation_kind(z0, p) -> str:
    """``"monotonic"``, ``"looping"``, ``"cusped"`` or ``"steady precession"`` for a start ``z0``.

    Decided from the integrals alone (see the module docstring), not from a simulation.
    """
    bounds = nutation_bounds(z0, p)
    return _kind_of_band(z0, p, bounds.theta_min, bounds.theta_max)


def _kind_of_band(z0, p, theta_min: float, theta_max: float) -> str:
    _, h_z, h_3 = top_invariants(z0, p)
    scale = abs(h_z) + abs(h_3) + 1e-300
    # A double root of the cubic comes out split by ~sqrt(machine epsilon) in u; 2e-6 rad is 1e-4 deg.
    if theta_max - theta_min <= 2e-6:
        return "steady precession"
    g_low, g_high = h_z - h_3 * math.cos(theta_max), h_z - h_3 * math.cos(theta_min)
    if min(abs(g_low), abs(g_high)) <= 1e-6 * scale:
        return "cusped"
    return "monotonic" if g_low * g_high > 0 else "looping"


def body_axes(phi, theta, psi) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Body axes ``b1, b2, b3`` in inertial components for 3-1-3 angles (arrays of shape (N, 3)).

    Uses scipy's rotations: ``Rotation.from_euler("ZXZ", [phi, theta, psi])`` turns inertial axes into
    body axes (intrinsic z, then the new x, then the new z), so its matrix's columns are ``b1, b2, b3``.
    """
    angles = np.column_stack([np.atleast_1d(phi), np.atleast_1d(theta), np.atleast_1d(psi)])
    m = Rotation.from_euler("ZXZ", angles).as_matrix()
    return m[:, :, 0], m[:, :, 1], m[:, :, 2]


@dataclass(frozen=True)
class TopTrajectory:
    """A run of the heavy top, sampled at evenly spaced frames.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Frame times [s].
    z : ndarray, shape (N, 6)
        States ``[phi, theta, psi, w1, w2, w3]`` (radians, rad/s).
    params : dict
        ``I1, I3, m, g, l``.
    spin, precession, tilt : float
        ``psidot0``, ``phidot0`` [rad/s] and ``theta0`` [rad] of the start.
    axis : ndarray, shape (N, 3)
        Unit symmetry axis ``b3`` in inertial components (``z`` up); ``b1`` likewise, for drawing the spin.
    invariants : ndarray, shape (N, 3)
        Energy [J], ``H_z`` and ``H_3`` [kg m^2/s] at each frame (from ``course.heavy_top.top_invariants``).
    kind : str
        The nutation expected from the start (:func:`nutation_kind`).
    theta_range : (float, float)
        ``theta_min, theta_max`` predicted by ``nutation_bounds`` [rad].
    source : str
        Which right-hand side made it (``"reference top_rhs"`` or the student function's name).
    message : str
        Why the run stopped early or failed ("" if it did not).
    """

    t: np.ndarray
    z: np.ndarray
    params: dict
    spin: float
    precession: float
    tilt: float
    axis: np.ndarray
    b1: np.ndarray
    invariants: np.ndarray
    kind: str
    theta_range: tuple
    source: str
    message: str = ""

    @property
    def phi(self) -> np.ndarray:
        return self.z[:, 0]

    @property
    def theta(self) -> np.ndarray:
        return self.z[:, 1]

    @property
    def psi(self) -> np.ndarray:
        return self.z[:, 2]

    @property
    def drift(self) -> np.ndarray:
        """Largest change of each invariant over the run, relative to its size (or to the energy scale)."""
        inv = self.invariants
        if inv.shape[0] < 2:
            return np.zeros(3)
        change = np.max(np.abs(inv - inv[0]), axis=0)
        p = self.params
        energy_scale = abs(inv[0, 0]) + p["m"] * p["g"] * p["l"] + 1e-300
        momentum_scale = abs(inv[0, 1]) + abs(inv[0, 2]) + 1e-300
        return change / np.array([energy_scale, momentum_scale, momentum_scale])

    def frames(self) -> np.ndarray:
        """Per-frame records ``[t, phi, theta, psi, b1 (3), b3 (3)]`` as float32, shape (N, 10)."""
        return np.column_stack([self.t, self.z[:, :3], self.b1, self.axis]).astype(np.float32)


def _checked(rhs, source: str):
    """Wrap a student's ``rhs`` so that a wrong shape or a NaN stops the run with a clear message.

    (A NaN derivative would otherwise send scipy's step-size control into an endless loop.)
    """

    def checked(t, z, p):
        out = np.asarray(rhs(t, z.copy(), dict(p)), dtype=float)
        if out.shape != (6,):
            raise ValueError(f"{source} returned shape {out.shape}; expected 6 derivatives "
                             "[phidot, thetadot, psidot, w1dot, w2dot, w3dot]")
        if not np.all(np.isfinite(out)):
            raise ValueError(f"{source} returned non-finite values {out} at t = {t:.4g} s, z = {np.round(z, 4)}")
        return out

    return checked


def _near_vertical(t, z, p):
    return math.sin(z[1]) ** 2 - SIN_LIMIT**2


def _through_vertical(t, z, p):
    return math.sin(z[1])


# The band event catches an approach; the sign change of sin(theta) catches a fast pass straight through,
# which a solver step can jump over the narrow band in.
_VERTICAL_EVENTS = [
    Event(_near_vertical, terminal=True, direction=-1, name="near_vertical"),
    Event(_through_vertical, terminal=True, direction=0, name="through_vertical"),
]


def top_trajectory(spin=30.0, precession=0.0, tilt=math.pi / 6, *, duration=5.0, params=None,
                   rhs=None, n_frames=None, rtol=1e-9, atol=1e-9) -> TopTrajectory:
    """Simulate the heavy top from ``theta0 = tilt``, ``phidot0 = precession``, ``psidot0 = spin``.

    Parameters
    ----------
    spin, precession : float
        ``psidot0`` and ``phidot0`` [rad/s].
    tilt : float
        ``theta0`` [rad], from the upward vertical; ``sin(tilt)`` at least ``sin(0.5 deg)``.
    duration : float
        Length of the run [s], > 0.
    params : dict, optional
        ``I1, I3, m, g, l`` (default ``HEAVY_TOP.defaults()``; overrides are range-checked).
    rhs : callable, optional
        A right-hand side with ``top_rhs``'s signature and state (default: the reference ``top_rhs``).
    n_frames : int, optional
        Number of frames (default: about 30 per nutation period and at least 60 per second, at most 6000).
    rtol, atol : float
        Solver tolerances (DOP853).

    Returns
    -------
    TopTrajectory
        If ``rhs`` raises, returns something of the wrong shape or the solver fails, the trajectory
        holds what was computed up to then (at least the start) and ``message`` says what happened.

    Raises
    ------
    ValueError
        For invalid initial conditions or parameters (the reference cannot start from them).
    """
    spin, precession = require_finite("spin", spin), require_finite("precession", precession)
    tilt = require_finite("tilt", tilt)
    duration = require_positive("duration", duration)
    if abs(math.sin(tilt)) < SIN_LIMIT:
        raise ValueError(f"tilt = {math.degrees(tilt):.3g} deg is too close to the vertical: the 3-1-3 angles "
                         "are singular there; tilt the top at least 0.5 deg")
    p = HEAVY_TOP.params(**(params or {}))
    z0 = top_initial_state(0.0, tilt, 0.0, precession, 0.0, spin)
    kind = nutation_kind(z0, p)
    bounds = nutation_bounds(z0, p)
    if n_frames is None:
        nutation_rate = abs(z0[5]) * p["I3"] / p["I1"]  # H_3 / I1: the fast top's nodding frequency
        per_second = max(60.0, 30.0 * nutation_rate / (2.0 * math.pi))
        n_frames = int(np.clip(math.ceil(duration * per_second) + 1, 120, 6000))
    t_eval = np.linspace(0.0, duration, int(n_frames))
    source = f"your {getattr(rhs, '__name__', 'rhs')}" if rhs is not None else "reference top_rhs"
    fn = _checked(rhs, source) if rhs is not None else top_rhs
    message = ""
    try:
        res = simulate(fn, (0.0, duration), z0, p, t_eval=t_eval, events=_VERTICAL_EVENTS,
                       method="DOP853", rtol=rtol, atol=atol, state_names=STATE_NAMES)
        t, z = res.t, res.z
        if res.terminated_by is not None:
            message = (f"stopped at t = {res.t_events[res.terminated_by][0]:.3g} s: the axis came within "
                       "0.5 deg of the vertical, where the 3-1-3 angles are singular")
        elif not res.success:
            message = f"the solver stopped early: {res.message}"
    except Exception as exc:  # a student's function may fail in any way; say how, keep the start
        t, z = t_eval[:1], z0[None, :]
        message = f"{source} failed: {type(exc).__name__}: {exc}"
    finite = np.all(np.isfinite(z), axis=1)
    if not np.all(finite):
        first_bad = int(np.argmin(finite))
        message = message or f"{source} produced non-finite values by t = {t[first_bad]:.3g} s"
        t, z = t[:first_bad], z[:first_bad]
    if z.shape[0] == 0:
        t, z = t_eval[:1], z0[None, :]
    if kind == "steady precession" and z.shape[0] > 2 and np.ptp(z[:, 1]) > 1e-5:
        # The predicted band collapsed (its two roots lie within rounding of each other and of cos(theta0))
        # yet the run nods: judge by the band the run itself covers.
        kind = _kind_of_band(z0, p, float(np.min(z[:, 1])), float(np.max(z[:, 1])))
    b1, _, b3 = body_axes(z[:, 0], z[:, 1], z[:, 2])
    invariants = np.array([top_invariants(row, p) for row in z])
    return TopTrajectory(
        t=np.asarray(t, dtype=float), z=np.asarray(z, dtype=float), params=p, spin=spin,
        precession=precession, tilt=tilt, axis=b3, b1=b1, invariants=invariants, kind=kind,
        theta_range=(bounds.theta_min, bounds.theta_max), source=source, message=message,
    )


def axis_deviation(a: TopTrajectory, b: TopTrajectory) -> float:
    """Largest angle [rad] between the symmetry axes of two runs over their common frames."""
    n = min(a.axis.shape[0], b.axis.shape[0])
    cos = np.clip(np.sum(a.axis[:n] * b.axis[:n], axis=1), -1.0, 1.0)
    return float(np.max(np.arccos(cos))) if n else 0.0


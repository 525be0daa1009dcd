"""Model of the top animator: trajectories of the heavy symmetric top, ready to be played back.

How the reference run is made
-----------------------------
:func:`top_trajectory` does not integrate Euler angles.  It integrates the attitude of the body as a unit
quaternion ``q`` (scipy's scalar-last order ``[x, y, z, w]``; its rotation takes body components to
inertial ones, so the columns of its matrix are the body axes ``b1, b2, b3``) together with the body's
angular velocity ``omega`` in *body* components:

* kinematics: ``qdot = q (x) [omega, 0] / 2`` (quaternion product with the body rate);
* dynamics, the body-frame Euler equations ``I omega' + omega x (I omega) = M`` with ``I = diag(I1, I1,
  I3)`` about the pivot and the gravity moment ``M = l e3 x (-m g n)``, where ``n`` is the upward
  vertical in body components (the third row of the attitude matrix).

Nothing in it is singular: the attitude is never split into angles while integrating.  The angles the
view plots, ``(phi, theta, psi)`` of the 3-1-3 sequence, are read from each frame's attitude afterwards
(``Rotation.as_euler("ZXZ")``, made continuous across frames), and ``w1, w2, w3`` are the body rate
turned back by ``psi`` into the frame that follows the axis but not the spin, so a
:class:`TopTrajectory` holds the same state ``[phi, theta, psi, w1, w2, w3]`` as ever.

A student's own ``top_rhs`` (``rhs=``) is integrated as it stands, with :func:`dyncourse.simulate.simulate`,
in its own 3-1-3 state.

Kinds of nutation (the path of the axis tip on the unit sphere).  The energy and the angular momenta
``H_z`` (about the vertical) and ``H_3`` (about the axis) are kept; with ``u = cos(theta)`` the precession
rate is ``phidot = (H_z - H_3 u) / (I1 sin^2(theta))`` and ``u`` nods between two roots of a cubic that
these integrals fix.  Evaluating ``H_z - H_3 u`` at both ends tells:

* same sign at both ends: **monotonic** (wavy) precession, the tip never turns back;
* opposite signs: **looping**, ``phidot`` reverses every nod and the tip draws loops;
* zero at one end: **cusped**, the tip stops there (this is the top released with ``phidot0 = 0``);
* both ends together: **steady precession**.

A run stops early (with a message) if the axis comes within half a degree of the vertical, where the
3-1-3 angles that the view plots (and that a student's ``top_rhs`` integrates) are singular.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq
from scipy.spatial.transform import Rotation

from dyncourse.simulate import Event, simulate
from dyncourse.systems import HEAVY_TOP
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

STATE_NAMES = tuple(s.name for s in HEAVY_TOP.states)
_ATTITUDE_NAMES = ("qx", "qy", "qz", "qw", "wx", "wy", "wz")


# --- steady precession ---------------------------------------------------------------------------------------
def _steady_precession_rates(theta: float, psidot: float, p) -> tuple[float, float] | None:
    """The two precession rates ``phidot`` at which the top turns steadily at tilt ``theta``.

    In steady precession the axis keeps its tilt and turns about the vertical at ``phidot`` while the body
    spins at ``psidot`` relative to it: ``omega = phidot n + psidot b3``.  Then ``H = I omega`` turns rigidly
    with the axis, ``dH/dt = phidot n x H``, and that must be the gravity moment ``l b3 x (-m g n) = m g l
    n x b3`` (along the line of nodes).  Taking components along ``n x b3`` (``|n x b3| = sin(theta)``) leaves
    the quadratic ``(I1 - I3) cos(theta) phidot^2 - I3 psidot phidot + m g l = 0``.

    Returns ``(slow, fast)``, smaller magnitude first (``fast`` infinite where the quadratic term vanishes),
    or ``None`` when the top spins too slowly to precess steadily at this tilt (no real root).
    """
    a = (p["I1"] - p["I3"]) * math.cos(theta)
    b = -p["I3"] * psidot
    c = p["m"] * p["g"] * p["l"]
    disc = b * b - 4.0 * a * c
    if disc < 0.0:
        return None
    # The pair of roots c/k and k/a, free of cancellation.
    k = -0.5 * (b + math.copysign(math.sqrt(disc), b))
    small = c / k if k != 0.0 else 0.0
    large = k / a if a != 0.0 else math.copysign(math.inf, k)
    return (small, large) if abs(small) <= abs(large) else (large, small)


def preset(name: str, p=None) -> dict[str, float]:
    """Initial conditions showing each kind of nutation, for parameters ``p`` (default ``HEAVY_TOP``).

    All but the guide's gyroscope start at 30 degrees with ``psidot0 = 30 rad/s``, fast enough to
    precess steadily there, and ``phidot0`` a fraction of the slow steady rate ``Omega_s``: 0 (cusps),
    ``-Omega_s / 2`` (loops), ``+Omega_s / 2`` (waves), ``Omega_s`` (no nutation).  The guide's
    gyroscope is its own example: ``psidot0 = 100 rad/s``, ``phidot0 = 3 rad/s`` at 30 degrees.

    Parameters
    ----------
    name : str
        One of :data:`PRESETS`.
    p : dict, optional
        Parameters ``I1, I3, m, g, l``, all or some (the rest from ``HEAVY_TOP.defaults()``).

    Returns
    -------
    dict
        ``{"spin": psidot0 [rad/s], "precession": phidot0 [rad/s], "tilt": theta0 [deg], "duration": [s]}``.

    Raises
    ------
    ValueError
        For an unknown name, or parameters with which the top cannot precess steadily at 30 degrees.
    """
    p = HEAVY_TOP.params(**(p or {}))
    if name == "guide's gyroscope":
        return {"spin": 100.0, "precession": 3.0, "tilt": 30.0, "duration": 10.0}
    factor = {"cusped": 0.0, "looping": -0.5, "monotonic": 0.5, "steady precession": 1.0}
    if name not in factor:
        raise ValueError(f"unknown preset {name!r}; presets: {', '.join(PRESETS)}")
    spin, tilt = 30.0, 30.0
    rates = _steady_precession_rates(math.radians(tilt), spin, p)
    if rates is None:
        raise ValueError(f"with these parameters the top cannot precess steadily at {tilt:g} deg "
                         f"with psidot = {spin:g} rad/s")
    return {"spin": spin, "precession": factor[name] * rates[0], "tilt": tilt, "duration": 5.0}


# --- attitude, body rates and the integrals of motion -------------------------------------------------------
def _vertical_in_body(q: np.ndarray) -> np.ndarray:
    """The upward vertical ``n`` in body components (third row of the attitude matrix), for quaternions
    ``q`` of shape (..., 4) that need not be exactly of unit length."""
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    s = x * x + y * y + z * z + w * w
    return np.stack([2.0 * (x * z - w * y), 2.0 * (y * z + w * x), (w * w + z * z - x * x - y * y)], axis=-1) / s[
        ..., None]


def _integrals(q: np.ndarray, omega: np.ndarray, p) -> np.ndarray:
    """``[E, H_z, H_3]`` for attitudes ``q`` (N, 4) and body rates ``omega`` (N, 3): shape (N, 3).

    ``E = omega . I omega / 2 + m g l (b3 . n)``, ``H_z = n . (I omega)`` and ``H_3 = b3 . (I omega)``, all
    in body components (``n`` the vertical, ``b3 = e3`` the axis).
    """
    inertia = np.array([p["I1"], p["I1"], p["I3"]])
    h = omega * inertia
    n = _vertical_in_body(q)
    energy = 0.5 * np.sum(omega * h, axis=1) + p["m"] * p["g"] * p["l"] * n[:, 2]
    return np.column_stack([energy, np.sum(n * h, axis=1), h[:, 2]])


def _attitude_of_angles(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Quaternions (N, 4) and body rates (N, 3) of 3-1-3 states ``z`` (N, 6) (a student's run, a start).

    ``w1, w2, w3`` are components in the frame that follows the axis, which the spin ``psi`` about ``b3``
    turns into the body frame.
    """
    z = np.atleast_2d(np.asarray(z, dtype=float))
    q = Rotation.from_euler("ZXZ", z[:, :3]).as_quat()
    omega = Rotation.from_rotvec(np.outer(-z[:, 2], [0.0, 0.0, 1.0])).apply(z[:, 3:6])
    return q, np.atleast_2d(omega)


# --- the energy cubic: where the axis nods ------------------------------------------------------------------
def _nutation_band(energy: float, h_z: float, h_3: float, u0: float, p) -> tuple[float, float]:
    """``(theta_min, theta_max)`` between which the axis nods, from the three integrals and ``u0 = cos(theta0)``.

    With ``u = cos(theta)``, ``I1 sin^2(theta) phidot = H_z - H_3 u`` and the energy give
    ``udot^2 = f(u) = (alpha - beta u)(1 - u^2) - (a - b u)^2`` with ``alpha = (2 E - H_3^2 / I3) / I1``,
    ``beta = 2 m g l / I1``, ``a = H_z / I1``, ``b = H_3 / I1``.  The motion keeps ``f(u) >= 0``; ``u`` stays
    in the interval of ``[-1, 1]`` where ``f > 0`` next to ``u0`` (bounded by two roots, or one at a turning
    start).
    """
    I1 = p["I1"]
    alpha = (2.0 * energy - h_3 * h_3 / p["I3"]) / I1
    beta = 2.0 * p["m"] * p["g"] * p["l"] / I1
    a, b = h_z / I1, h_3 / I1
    coeffs = np.array([beta, -(alpha + b * b), 2.0 * a * b - beta, alpha - a * a])  # highest power first
    scale = float(np.max(np.abs(coeffs)))
    lo = hi = u0
    if scale > 0.0:  # (a top at rest without gravity stays where it is)
        roots = np.roots(coeffs / scale)
        # Near a double root the pair may come out complex with a tiny imaginary part.
        real = [float(r.real) for r in roots if abs(r.imag) <= 1e-7 * (1.0 + abs(r.real)) and -1.0 < r.real < 1.0]
        edges = sorted({-1.0, 1.0, *real})
        f = np.poly1d(coeffs)
        allowed = [(left, right) for left, right in zip(edges[:-1], edges[1:], strict=True)
                   if right > left and f(0.5 * (left + right)) > 0.0]
        if allowed:
            # u0 lies in or at the edge of one of them, up to rounding: take the nearest.
            lo, hi = min(allowed, key=lambda iv: max(iv[0] - u0, u0 - iv[1], 0.0))
    lo, hi = min(lo, u0), max(hi, u0)
    return math.acos(max(-1.0, min(1.0, hi))), math.acos(max(-1.0, min(1.0, lo)))


def _kind_of_band(h_z: float, h_3: float, theta_min: float, theta_max: float) -> str:
    scale = abs(h_z) + abs(h_3) + 1e-300
    # A double root of the cubic comes out split by ~sqrt(machine epsilon) in u; 2e-6 rad is 1e-4 deg.
    if theta_max - theta_min <= 2e-6:
        return "steady precession"
    g_low, g_high = h_z - h_3 * math.cos(theta_max), h_z - h_3 * math.cos(theta_min)
    if min(abs(g_low), abs(g_high)) <= 1e-6 * scale:
        return "cusped"
    return "monotonic" if g_low * g_high > 0 else "looping"


def nutation_kind(z0, p) -> str:
    """``"monotonic"``, ``"looping"``, ``"cusped"`` or ``"steady precession"`` for a start ``z0``.

    Decided from the integrals alone (see the module docstring), not from a simulation.

    Parameters
    ----------
    z0 : array_like, shape (6,)
        A start ``[phi, theta, psi, w1, w2, w3]`` (3-1-3 angles and the rate in the axis-following frame).
    p : dict
        Parameters ``I1, I3, m, g, l``.

    Returns
    -------
    str
    """
    z0 = np.asarray(z0, dtype=float)
    q0, omega0 = _attitude_of_angles(z0)
    energy, h_z, h_3 = _integrals(q0, omega0, p)[0]
    theta_min, theta_max = _nutation_band(energy, h_z, h_3, math.cos(z0[1]), p)
    return _kind_of_band(h_z, h_3, theta_min, theta_max)


def body_axes(phi, theta, psi) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Body axes ``b1, b2, b3`` in inertial components for 3-1-3 angles (arrays of shape (N, 3)).

    Uses scipy's rotations: ``Rotation.from_euler("ZXZ", [phi, theta, psi])`` turns inertial axes into
    body axes (intrinsic z, then the new x, then the new z), so its matrix's columns are ``b1, b2, b3``.

    Parameters
    ----------
    phi, theta, psi : float or array_like, shape (N,)
        Precession, tilt and spin angles [rad].

    Returns
    -------
    b1, b2, b3 : ndarray, shape (N, 3)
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
        States ``[phi, theta, psi, w1, w2, w3]`` (radians, rad/s): continuous 3-1-3 angles and the body's
        angular velocity in the frame that follows the axis but not the spin.
    params : dict
        ``I1, I3, m, g, l``.
    spin, precession, tilt : float
        ``psidot0``, ``phidot0`` [rad/s] and ``theta0`` [rad] of the start.
    axis : ndarray, shape (N, 3)
        Unit symmetry axis ``b3`` in inertial components (``z`` up); ``b1`` likewise, for drawing the spin.
    invariants : ndarray, shape (N, 3)
        Energy [J], ``H_z`` and ``H_3`` [kg m^2/s] at each frame.
    kind : str
        The nutation expected from the start (:func:`nutation_kind`).
    theta_range : (float, float)
        ``theta_min, theta_max`` predicted by the energy cubic [rad].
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
        """Precession angle at each frame [rad]."""
        return self.z[:, 0]

    @property
    def theta(self) -> np.ndarray:
        """Tilt from the upward vertical at each frame [rad]."""
        return self.z[:, 1]

    @property
    def psi(self) -> np.ndarray:
        """Spin angle at each frame [rad]."""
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

    @property
    def steady_rates(self) -> tuple[float, float] | None:
        """The two steady precession rates ``(slow, fast)`` [rad/s] at the start's tilt and spin ``psidot0``.

        ``None`` when the top spins too slowly to precess steadily at that tilt.
        """
        return _steady_precession_rates(self.tilt, self.spin, self.params)

    def frames(self) -> np.ndarray:
        """Per-frame records ``[t, phi, theta, psi, b1 (3), b3 (3)]`` as float32, shape (N, 10)."""
        return np.column_stack([self.t, self.z[:, :3], self.b1, self.axis]).astype(np.float32)


# --- a student's top_rhs, integrated in its own 3-1-3 state -------------------------------------------------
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

_STOPPED = "the axis came within 0.5 deg of the vertical, where the 3-1-3 angles are singular"


def _student_run(rhs, source: str, z0, p, t_eval, rtol, atol):
    """``(t, z, message)`` of a student's ``rhs`` from ``z0``, whatever it does."""
    try:
        res = simulate(_checked(rhs, source), (0.0, float(t_eval[-1])), z0, p, t_eval=t_eval,
                       events=_VERTICAL_EVENTS, method="DOP853", rtol=rtol, atol=atol, state_names=STATE_NAMES)
    except Exception as exc:  # a student's function may fail in any way; say how, keep the start
        return t_eval[:1], z0[None, :], f"{source} failed: {type(exc).__name__}: {exc}"
    message = ""
    if res.terminated_by is not None:
        message = f"stopped at t = {res.t_events[res.terminated_by][0]:.3g} s: {_STOPPED}"
    elif not res.success:
        message = f"the solver stopped early: {res.message}"
    return res.t, res.z, message


# --- the reference: quaternion attitude and body-frame Euler equations ------------------------------------
def _attitude_rhs(t, y, p):
    """``d/dt [q, omega]`` of the heavy top: quaternion kinematics and the body-frame Euler equations."""
    x, yq, zq, w, o1, o2, o3 = y
    s = x * x + yq * yq + zq * zq + w * w
    n1 = 2.0 * (x * zq - w * yq) / s  # the upward vertical in body components (n3 not needed: M3 = 0)
    n2 = 2.0 * (yq * zq + w * x) / s
    I1, I3 = p["I1"], p["I3"]
    mgl = p["m"] * p["g"] * p["l"]
    # M = l e3 x (-m g n) = m g l (n2, -n1, 0);  I1 o1' = M1 - (I3 - I1) o2 o3,  I1 o2' = M2 - (I1 - I3) o3 o1
    return [
        0.5 * (w * o1 + yq * o3 - zq * o2),
        0.5 * (w * o2 + zq * o1 - x * o3),
        0.5 * (w * o3 + x * o2 - yq * o1),
        -0.5 * (x * o1 + yq * o2 + zq * o3),
        (mgl * n2 - (I3 - I1) * o2 * o3) / I1,
        (-mgl * n1 - (I1 - I3) * o3 * o1) / I1,
        0.0,
    ]


def _axis_height(y) -> float:
    """``b3 . n``, the height of the axis tip (cos(theta)), from a state ``[q, omega]``."""
    x, yq, zq, w = y[:4]
    return (w * w + zq * zq - x * x - yq * yq) / (x * x + yq * yq + zq * zq + w * w)


def _band(t, y, p):
    """``sin^2(theta) - sin^2(0.5 deg)``: negative within half a degree of the vertical."""
    c = _axis_height(y)
    return 1.0 - c * c - SIN_LIMIT**2


def _axis_turns(t, y, p):
    """``d(b3 . n)/dt = n . (omega x e3)``: zero where the axis stops rising or falling."""
    x, yq, zq, w = y[:4]
    n1, n2 = 2.0 * (x * zq - w * yq), 2.0 * (yq * zq + w * x)  # times |q|^2, which does not move the zero
    return n1 * y[5] - n2 * y[4]


_ATTITUDE_EVENTS = [
    Event(_band, terminal=True, direction=-1, name="near_vertical"),
    # A fast pass through the vertical can cross the thin band twice within one step, unseen; it is
    # still a turning point of the axis height, which the solver does see.
    Event(_axis_turns, terminal=False, direction=0, name="axis_turns"),
]


def _start(tilt: float, precession: float, spin: float) -> tuple[np.ndarray, np.ndarray]:
    """Attitude quaternion and body rate of the start: tilted by ``tilt`` about the inertial x axis (the
    line of nodes), turning at ``precession`` about the vertical and at ``spin`` about the axis relative
    to that, not nodding: ``omega = precession n + spin b3``."""
    rot = Rotation.from_euler("ZXZ", [0.0, tilt, 0.0])
    b3 = rot.as_matrix()[:, 2]
    omega = rot.inv().apply(precession * np.array([0.0, 0.0, 1.0]) + spin * b3)
    return rot.as_quat(), omega


def _stop_time(res) -> float | None:
    """When the run first came within half a degree of the vertical, or ``None``.

    The solver sees the band entered where a step ends inside it.  A step can also cross the thin band
    twice, in and out, unseen; then the turning point of the axis height between the two crossings (the
    closest approach) lies in the band, and the entry is found between it and the turning point before.
    """
    stop = float(res.t_events[res.terminated_by][0]) if res.terminated_by is not None else math.inf
    previous = 0.0
    for t_turn, y_turn in zip(res.t_events["axis_turns"], res.z_events["axis_turns"], strict=True):
        if t_turn >= stop:
            break
        if _band(t_turn, y_turn, None) < 0.0:
            # Between two turning points the height is monotonic: the band was entered once, after the last.
            def outside(t):
                return _band(t, res.sol(t), None)

            if previous < t_turn and outside(previous) > 0.0:
                return float(brentq(outside, previous, t_turn, xtol=1e-12))
            return float(t_turn)
        previous = float(t_turn)
    return None if math.isinf(stop) else stop


def _continuous_angles(res, t: np.ndarray, q: np.ndarray, tilt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """3-1-3 angles at the frames ``t`` (attitudes ``q``) of the run ``res``, continuous in time and on the
    start's branch.

    ``as_euler`` gives ``phi, psi`` wrapped to ``(-pi, pi]`` and ``theta`` in ``[0, pi]``; the start's
    ``(0, tilt, 0)`` may lie on the other branch ``(phi + pi, -theta, psi + pi)`` or ``2 pi`` away.  Frames
    can be far apart for a fast spin, so ``phi`` and ``psi`` are unwrapped on the frames merged with the
    solver's own steps (which resolve the rotation), with more points from the dense output wherever a
    step still turns either angle by more than a radian (near the vertical ``phi`` swings fast).
    """
    inside = (res.t > t[0]) & (res.t < t[-1])
    grid_t = np.concatenate([t, res.t[inside]])
    grid_q = np.concatenate([q, res.z[inside, :4]])
    is_frame = np.arange(grid_t.size) < t.size
    for _ in range(4):
        order = np.argsort(grid_t, kind="stable")
        grid_t, grid_q, is_frame = grid_t[order], grid_q[order], is_frame[order]
        angles = Rotation.from_quat(grid_q).as_euler("ZXZ")
        jumps = np.abs(np.angle(np.exp(1j * np.diff(angles[:, [0, 2]], axis=0)))).max(axis=1, initial=0.0)
        wide = np.nonzero(jumps > 1.0)[0]
        if wide.size == 0:
            break
        extra = np.linspace(grid_t[wide], grid_t[wide + 1], 9)[1:-1].ravel()
        grid_t = np.concatenate([grid_t, extra])
        grid_q = np.concatenate([grid_q, res.sol(extra).T[:, :4]])
        is_frame = np.concatenate([is_frame, np.zeros(extra.size, dtype=bool)])
    phi, theta, psi = np.unwrap(angles[:, 0])[is_frame], angles[is_frame, 1], np.unwrap(angles[:, 2])[is_frame]
    if math.sin(tilt) < 0.0:
        phi, theta, psi = phi + math.pi, -theta, psi + math.pi
    two_pi = 2.0 * math.pi
    return (phi - two_pi * round(phi[0] / two_pi), theta + two_pi * round((tilt - theta[0]) / two_pi),
            psi - two_pi * round(psi[0] / two_pi))


def _reference_run(tilt, precession, spin, p, t_eval, rtol, atol):
    """``(t, z, q, omega, message)`` of the reference run (see the module docstring)."""
    q0, omega0 = _start(tilt, precession, spin)
    y0 = np.concatenate([q0, omega0])
    res = simulate(_attitude_rhs, (0.0, float(t_eval[-1])), y0, p, events=_ATTITUDE_EVENTS, method="DOP853",
                   rtol=rtol, atol=atol, dense_output=True, state_names=_ATTITUDE_NAMES)
    message, end = "", float(res.t[-1])
    stop = _stop_time(res)
    if stop is not None:
        message, end = f"stopped at t = {stop:.3g} s: {_STOPPED}", stop
    elif not res.success:
        message = f"the solver stopped early: {res.message}"
    t = t_eval[t_eval <= end]
    if t.size == 0:
        t = t_eval[:1]
    y = res.sol(t).T
    y[0] = y0  # the start exactly, as given
    q = y[:, :4] / np.linalg.norm(y[:, :4], axis=1, keepdims=True)
    omega = y[:, 4:]
    phi, theta, psi = _continuous_angles(res, t, q, tilt)
    # The body rate in the frame that follows the axis: turned by psi about b3 (= e3).
    w_axis = Rotation.from_rotvec(np.outer(psi, [0.0, 0.0, 1.0])).apply(omega)
    z = np.column_stack([phi, theta, psi, np.atleast_2d(w_axis)])
    z[0] = [0.0, tilt, 0.0, *z[0, 3:]]
    return t, z, q, omega, message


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
        A right-hand side with ``top_rhs``'s signature and state ``[phi, theta, psi, w1, w2, w3]``, to be
        integrated as it is (default: the reference, a quaternion attitude with the body-frame Euler
        equations; see the module docstring).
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
    q0, omega0 = _start(tilt, precession, spin)
    energy, h_z, h_3 = _integrals(q0[None, :], omega0[None, :], p)[0]
    theta_range = _nutation_band(energy, h_z, h_3, math.cos(tilt), p)
    kind = _kind_of_band(h_z, h_3, *theta_range)
    if n_frames is None:
        nutation_rate = abs(omega0[2]) * p["I3"] / p["I1"]  # H_3 / I1: the fast top's nodding frequency
        per_second = max(60.0, 30.0 * nutation_rate / (2.0 * math.pi))
        n_frames = int(np.clip(math.ceil(duration * per_second) + 1, 120, 6000))
    t_eval = np.linspace(0.0, duration, int(n_frames))
    if rhs is None:
        source = "reference top_rhs"
        t, z, q, omega, message = _reference_run(tilt, precession, spin, p, t_eval, rtol, atol)
    else:
        source = f"your {getattr(rhs, '__name__', 'rhs')}"
        # The start in the student's state: angles (0, tilt, 0); with psi = 0 the body rate is w1, w2, w3.
        z0 = np.concatenate([[0.0, tilt, 0.0], omega0])
        t, z, message = _student_run(rhs, source, z0, p, t_eval, rtol, atol)
        finite = np.all(np.isfinite(z), axis=1)
        if not np.all(finite):
            first_bad = int(np.argmin(finite))
            message = message or f"{source} produced non-finite values by t = {t[first_bad]:.3g} s"
            t, z = t[:first_bad], z[:first_bad]
        if z.shape[0] == 0:
            t, z = t_eval[:1], z0[None, :]
        q, omega = _attitude_of_angles(z)
    if kind == "steady precession" and z.shape[0] > 2 and np.ptp(z[:, 1]) > 1e-5:
        # The predicted band collapsed (its two roots lie within rounding of each other and of cos(theta0))
        # yet the run nods: judge by the band the run itself covers.
        kind = _kind_of_band(h_z, h_3, float(np.min(z[:, 1])), float(np.max(z[:, 1])))
    axes = Rotation.from_quat(q).as_matrix()
    return TopTrajectory(
        t=np.asarray(t, dtype=float), z=np.asarray(z, dtype=float), params=p, spin=spin,
        precession=precession, tilt=tilt, axis=axes[:, :, 2], b1=axes[:, :, 0], invariants=_integrals(q, omega, p),
        kind=kind, theta_range=theta_range, source=source, message=message,
    )


def axis_deviation(a: TopTrajectory, b: TopTrajectory) -> float:
    """Largest angle [rad] between the symmetry axes of two runs over their common frames.

    Parameters
    ----------
    a, b : TopTrajectory

    Returns
    -------
    float
    """
    n = min(a.axis.shape[0], b.axis.shape[0])
    cos = np.clip(np.sum(a.axis[:n] * b.axis[:n], axis=1), -1.0, 1.0)
    return float(np.max(np.arccos(cos))) if n else 0.0

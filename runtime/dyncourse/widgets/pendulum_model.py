"""The pendulum explorer's model: one release from rest, simulated with a chosen solver and tolerance.

The chapter's exercise asks for the equation of motion in the angle ``theta``.  This module integrates the
same physics another way, so that it holds no drop-in answer to that exercise: the state is the bob's
position and velocity ``[x, y, vx, vy]`` (pivot at the origin, y up), and Newton's law for the bob has the
string tension ``T`` as its one unknown,

    m a = -T u + m g,        u = r / |r|  (from the pivot to the bob),

where ``T`` is whatever keeps the string length fixed: differentiating ``|r|**2 = l**2`` twice gives
``v.v + r.a = 0``, one linear equation for ``T``, solved at every call.  A Baumgarte term (rate
:data:`BAUMGARTE`) pulls rounding-level drift of the length back; the exact motion, which keeps it, is
unchanged by it.  The angle and its rate are recovered from the Cartesian state for the plots, the string
tension is that same constraint force, the simulated period comes from an event on the bob's angular
momentum about the pivot ``x vy - y vx`` (zero exactly when ``thetadot`` is), and the comparison values
from closed forms (the complete elliptic integral for the exact period, ``2*pi*sqrt(l/g)`` for the
small-angle one).

Everything here is plain Python and numpy (no widgets), so the numbers a student sees in the explorer can
be checked in pytest.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.special import ellipk

from dyncourse.simulate import Event, simulate
from dyncourse.validation import require_finite, require_positive

__all__ = [
    "BAUMGARTE",
    "METHODS",
    "PendulumRun",
    "exact_period",
    "separatrix",
    "simulate_pendulum",
    "small_angle_period",
]

METHODS = ("RK45", "DOP853", "RK23", "LSODA", "Radau", "BDF")
"""The ``solve_ivp`` methods the explorer offers (RK45 is MATLAB's ode45 pair)."""

IMPLICIT = ("LSODA", "Radau", "BDF")
"""Methods that use the Jacobian (given in closed form, so they need not estimate it by differences)."""

BAUMGARTE = 5.0
"""Rate (1/s) at which drift of the string length is damped; far slower than the solver's steps."""

# Beyond this many seconds the animation window stops growing: near the inverted position the
# period diverges logarithmically and a longer window would only slow every slider move down.
MAX_WINDOW = 30.0


def small_angle_period(g: float, l: float) -> float:
    """Period ``2*pi*sqrt(l/g)`` of the linearised pendulum (s)."""
    return 2.0 * np.pi * np.sqrt(require_positive("l", l) / require_positive("g", g))


def exact_period(theta0: float, g: float, l: float) -> float:
    """Period of a release from rest at ``theta0`` (rad): ``4*sqrt(l/g)*K(sin^2(theta0/2))``.

    ``K(m)`` is the complete elliptic integral of the first kind with parameter ``m = k^2``
    (scipy's convention).  The period is infinite at ``|theta0| = pi``, the inverted position.
    """
    theta0 = require_finite("theta0", theta0)
    m = np.sin(theta0 / 2.0) ** 2
    if m >= 1.0:
        return float("inf")
    return float(4.0 * np.sqrt(require_positive("l", l) / require_positive("g", g)) * ellipk(m))


def separatrix(g: float, l: float, n: int = 241) -> tuple[np.ndarray, np.ndarray]:
    """The upper branch of the separatrix, ``thetadot = 2*sqrt(g/l)*cos(theta/2)`` on [-pi, pi].

    It is the phase curve with the energy of the pendulum balanced upside down: inside it the
    pendulum swings, outside it goes over the top.  The lower branch is its negative.
    """
    theta = np.linspace(-np.pi, np.pi, n)
    return theta, 2.0 * np.sqrt(require_positive("g", g) / require_positive("l", l)) * np.cos(theta / 2.0)


def _constraint_multiplier(s, p):
    """``T / (m |r|)`` for Cartesian state(s) ``s`` (shape (4,) or (4, N)), and the terms it is made of.

    From ``c = (|r|**2 - l**2) / 2`` and ``c'' + 2 k c' + k**2 c = 0`` with ``c' = r.v`` and
    ``c'' = v.v + r.a``, ``a = -lam r + g_vec``: ``lam = (v.v + 2 k r.v + k**2 c + r.g_vec) / |r|**2``.
    """
    x, y, vx, vy = s[0], s[1], s[2], s[3]
    k = BAUMGARTE
    d2 = x * x + y * y
    numerator = vx * vx + vy * vy + 2.0 * k * (x * vx + y * vy) + 0.5 * k * k * (d2 - p["l"] ** 2) - p["g"] * y
    return numerator / d2, numerator, d2


def _cartesian_rhs(t, s, p):
    # Bob on a string, in Cartesian coordinates: a = -(T / (m |r|)) r + g_vec, T from the length constraint.
    lam, _, _ = _constraint_multiplier(s, p)
    return np.array([s[2], s[3], -lam * s[0], -lam * s[1] - p["g"]])


def _cartesian_jacobian(t, s, p):
    # d(rhs)/ds of _cartesian_rhs in closed form (for the implicit methods).
    k, g = BAUMGARTE, p["g"]
    r, v = np.asarray(s[:2], dtype=float), np.asarray(s[2:], dtype=float)
    lam, numerator, d2 = _constraint_multiplier(s, p)
    gvec = np.array([0.0, -g])
    dlam_dr = (2.0 * k * v + k * k * r + gvec) / d2 - 2.0 * numerator * r / d2**2
    dlam_dv = (2.0 * v + 2.0 * k * r) / d2
    jac = np.zeros((4, 4))
    jac[0, 2] = jac[1, 3] = 1.0
    jac[2:, :2] = -lam * np.eye(2) - np.outer(r, dlam_dr)
    jac[2:, 2:] = -np.outer(r, dlam_dv)
    return jac


def _turnaround(t, s, p):
    """The bob's angular momentum per unit mass about the pivot, ``x vy - y vx = |r|**2 thetadot``.

    Zero when the pendulum is momentarily at rest; rising through zero at ``theta = -theta0``.
    """
    return s[0] * s[3] - s[1] * s[2]


def _angle(x, y):
    """Angle of the bob from the downward vertical, in (-pi, pi]."""
    return np.arctan2(x, -y)


def _continuous_angle(t, x, y, t_ref, theta_ref):
    """``atan2`` angles at times ``t``, shifted by whole turns to follow the unwrapped ``theta_ref``."""
    wrapped = _angle(x, y)
    guess = np.interp(t, t_ref, theta_ref)
    return wrapped + 2.0 * np.pi * np.round((guess - wrapped) / (2.0 * np.pi))


@dataclass(frozen=True)
class PendulumRun:
    """One simulated release from rest, ready to plot.

    Attributes
    ----------
    theta0, g, l, m, rtol, method :
        The inputs (``theta0`` in rad, SI units).
    t, theta, thetadot : ndarray
        Evenly spaced animation frames (s, rad, rad/s), from the solver's dense output.
    step_t, step_theta : ndarray
        The times and angles where the solver actually stepped (its accepted steps).  Angles are
        recovered from the bob's position and continued through whole turns (not wrapped to +-pi).
    tension : ndarray
        String tension at each frame (N): the constraint force that keeps the bob on the circle.
    period : float
        Period measured from the simulated turnaround events (s); ``nan`` when there is no swing.
    period_exact, period_small : float
        Elliptic-integral and small-angle periods (s).
    energy_drift : float
        ``max |E - E0| / (m g l)`` over the solver steps, ``E = m |v|**2 / 2 + m g y``: zero for the
        exact motion.
    nfev : int
        Right-hand-side evaluations the solver used.
    message : str
        Plain-language note when the physics or the numerics need one, else ``""``.
    """

    theta0: float
    g: float
    l: float
    m: float
    rtol: float
    method: str
    t: np.ndarray
    theta: np.ndarray
    thetadot: np.ndarray
    step_t: np.ndarray
    step_theta: np.ndarray
    tension: np.ndarray
    period: float
    period_exact: float
    period_small: float
    energy_drift: float
    nfev: int
    message: str

    @property
    def bob(self) -> tuple[np.ndarray, np.ndarray]:
        """Bob position at each frame, pivot at the origin, y up (m)."""
        return self.l * np.sin(self.theta), -self.l * np.cos(self.theta)

    @property
    def small_angle_theta(self) -> np.ndarray:
        """The linearised solution ``theta0*cos(sqrt(g/l) t)`` at the frame times (rad)."""
        return self.theta0 * np.cos(np.sqrt(self.g / self.l) * self.t)


def simulate_pendulum(theta0: float, *, g: float = 9.81, l: float = 1.0, m: float = 0.3,
                      rtol: float = 1e-4, method: str = "RK45", periods: float = 2.0,
                      n_frames: int = 200) -> PendulumRun:
    """Release the pendulum from rest at ``theta0`` and simulate ``periods`` exact periods.

    Parameters
    ----------
    theta0 : float
        Release angle from the downward vertical (rad), ``-pi <= theta0 <= pi``.
    g, l, m : float
        Gravity (m/s^2), string length (m) and bob mass (kg, only the tension needs it).
    rtol : float
        Relative tolerance handed to the solver (MATLAB's ``RelTol``); ``atol`` is ``l*rtol/1000`` in m and
        m/s (``rtol/1000`` rad and rad/s along the circle).
    method : str
        One of :data:`METHODS`.
    periods : float
        Length of the simulated window in exact periods (capped at :data:`MAX_WINDOW` seconds).
    n_frames : int
        Number of evenly spaced animation frames.

    Returns
    -------
    PendulumRun
    """
    theta0 = require_finite("theta0", theta0)
    if abs(theta0) > np.pi:
        raise ValueError(f"theta0 must lie in [-pi, pi] rad, got {theta0}")
    g, l, m = (require_positive(name, v) for name, v in (("g", g), ("l", l), ("m", m)))
    rtol = require_positive("rtol", rtol)
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")

    p = {"g": g, "l": l, "m": m}
    t_small = small_angle_period(g, l)
    t_exact = exact_period(theta0, g, l)
    window = min(periods * t_exact, MAX_WINDOW) if np.isfinite(t_exact) else MAX_WINDOW / 3.0
    window = max(window, periods * t_small)
    s0 = [l * math.sin(theta0), -l * math.cos(theta0), 0.0, 0.0]  # at rest on the circle
    res = simulate(
        _cartesian_rhs, (0.0, window), s0, p,
        events=Event(_turnaround, terminal=False, direction=1.0, name="turnaround"),
        method=method, rtol=rtol, atol=l * rtol * 1e-3, dense_output=True, state_names=("x", "y", "vx", "vy"),
        jac=_cartesian_jacobian if method in IMPLICIT else None,
    )

    # The angle, followed through whole turns: unwrap atan2 on a grid fine enough that the bob turns by
    # well under half a turn between points, then put each step and frame on the same branch.
    steps = res.z.T
    omega = max(2.0 * math.sqrt(g / l), float(np.max(np.hypot(steps[2], steps[3]))) / l)
    fine_t = np.linspace(0.0, res.t[-1], int(math.ceil(res.t[-1] * omega / 0.5)) + 2)
    fine = np.asarray(res.sol(fine_t))
    fine_theta = np.unwrap(_angle(fine[0], fine[1]))
    step_theta = _continuous_angle(res.t, steps[0], steps[1], fine_t, fine_theta)

    frames = np.linspace(0.0, res.t[-1], int(n_frames))
    s = np.asarray(res.sol(frames))
    theta = _continuous_angle(frames, s[0], s[1], fine_t, fine_theta)
    lam, _, d2 = _constraint_multiplier(s, p)
    thetadot = (s[0] * s[3] - s[1] * s[2]) / d2
    tension = m * lam * np.sqrt(d2)

    # Released from rest at +theta0, thetadot first rises back through zero at -theta0 (half a period).
    crossings = res.t_events["turnaround"]
    crossings = crossings[crossings > 1e-9 * window]
    if theta0 == 0.0 or crossings.size == 0:
        period = float("nan")
    elif crossings.size >= 2:
        period = float(crossings[1] - crossings[0])
    else:
        period = float(2.0 * crossings[0])

    energy = 0.5 * (steps[2] ** 2 + steps[3] ** 2) + g * steps[1]  # per unit mass
    drift = float(np.max(np.abs(energy - energy[0])) / (g * l))

    notes = []
    if theta0 == 0.0:
        notes.append("Released at rest at the bottom: the pendulum stays there (no swing, no period).")
    elif not np.isfinite(t_exact):
        notes.append("Released exactly upside down (180 degrees): an unstable equilibrium. The exact period "
                     "is infinite; any motion you see is rounding error growing.")
    elif np.max(np.abs(step_theta)) > np.pi:
        notes.append(f"The solver's error carried the pendulum over the top (energy drift {100 * drift:.2g}% "
                     "of m g l): tighten rtol.")
    elif not res.success:
        notes.append(f"The solver stopped early: {res.message}")
    if np.min(tension) < 0.0:
        # Released above the horizontal, T = m g (3 cos(theta) - 2 cos(theta0)) is negative near the top.
        notes.append(f"The tension falls to {np.min(tension):.3g} N: a string cannot push, so it would go "
                     "slack and the bob would leave the circle. The motion shown is that of a bob on a light "
                     "rigid rod.")
    message = " ".join(notes)

    return PendulumRun(
        theta0=theta0, g=g, l=l, m=m, rtol=rtol, method=method,
        t=frames, theta=theta, thetadot=thetadot,
        step_t=res.t, step_theta=step_theta, tension=tension,
        period=period, period_exact=t_exact, period_small=t_small,
        energy_drift=drift, nfev=res.nfev, message=message,
    )

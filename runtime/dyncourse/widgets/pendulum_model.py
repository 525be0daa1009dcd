"""The pendulum explorer's model: one release from rest, simulated with a chosen solver and tolerance.

Everything here is plain Python and numpy (no widgets), so the numbers a student sees in the
explorer can be checked in pytest: the trajectory comes from :func:`dyncourse.simulate.simulate`
applied to :func:`course.pendulum.pendulum_rhs`, the simulated period from an event on
``thetadot``, and the comparison values from closed forms (the complete elliptic integral for the
exact period, ``2*pi*sqrt(l/g)`` for the small-angle one).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.special import ellipk

from course.pendulum import pendulum_jacobian, pendulum_rhs, pendulum_tension
from dyncourse.simulate import Event, simulate
from dyncourse.validation import require_finite, require_positive

__all__ = [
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
"""Methods that use the Jacobian (given exactly, so they need not estimate it by differences)."""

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


def _turnaround(t, z, p):
    """Zero when the pendulum is momentarily at rest; rising through zero at ``theta = -theta0``."""
    return z[1]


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
        The times and angles where the solver actually stepped (its accepted steps).
    tension : ndarray
        String tension at each frame (N).
    period : float
        Period measured from the simulated turnaround events (s); ``nan`` when there is no swing.
    period_exact, period_small : float
        Elliptic-integral and small-angle periods (s).
    energy_drift : float
        ``max |E - E0| / (m g l)`` over the solver steps: zero for the exact motion.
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
        Relative tolerance handed to the solver (MATLAB's ``RelTol``); ``atol`` is ``rtol/1000`` rad.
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
    res = simulate(
        pendulum_rhs, (0.0, window), [theta0, 0.0], p,
        events=Event(_turnaround, terminal=False, direction=1.0, name="turnaround"),
        method=method, rtol=rtol, atol=rtol * 1e-3, dense_output=True, state_names=("theta", "thetadot"),
        jac=pendulum_jacobian if method in IMPLICIT else None,
    )

    frames = np.linspace(0.0, res.t[-1], int(n_frames))
    z = np.asarray(res.sol(frames)).T
    theta, thetadot = z[:, 0], z[:, 1]
    tension = np.array([pendulum_tension(row, p) for row in z], dtype=float)

    # Released from rest at +theta0, thetadot first rises back through zero at -theta0 (half a period).
    crossings = res.t_events["turnaround"]
    crossings = crossings[crossings > 1e-9 * window]
    if theta0 == 0.0 or crossings.size == 0:
        period = float("nan")
    elif crossings.size >= 2:
        period = float(crossings[1] - crossings[0])
    else:
        period = float(2.0 * crossings[0])

    energy = 0.5 * l * res["thetadot"] ** 2 - g * np.cos(res["theta"])  # per unit m*l
    drift = float(np.max(np.abs(energy - energy[0])) / g)

    notes = []
    if theta0 == 0.0:
        notes.append("Released at rest at the bottom: the pendulum stays there (no swing, no period).")
    elif not np.isfinite(t_exact):
        notes.append("Released exactly upside down (180 degrees): an unstable equilibrium. The exact period "
                     "is infinite; any motion you see is rounding error growing.")
    elif np.max(np.abs(res["theta"])) > np.pi:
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
        step_t=res.t, step_theta=res["theta"], tension=tension,
        period=period, period_exact=t_exact, period_small=t_small,
        energy_drift=drift, nfev=res.nfev, message=message,
    )

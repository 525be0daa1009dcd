"""The double pendulum animator's model: the two bobs in Cartesian coordinates, held on their rods by forces.

The chapter's exercise asks for the equations of motion in the two angles.  This module integrates the same
physics another way, so that it holds no drop-in answer to that exercise: the state is the bobs' positions
and velocities ``[x1, y1, x2, y2, vx1, vy1, vx2, vy2]`` (pivot at the origin, y up), and Newton's law for
each bob has the two rod tensions ``T1``, ``T2`` as unknowns,

    m1 a1 = -T1 u1 + T2 u2 + m1 g,        m2 a2 = -T2 u2 + m2 g,

with ``u1`` the unit vector from the pivot to bob 1 and ``u2`` from bob 1 to bob 2.  The tensions are what
keeps the rod lengths fixed: differentiating ``|r1|**2 = l1**2`` and ``|r2 - r1|**2 = l2**2`` twice gives
two linear equations for ``T1`` and ``T2``, solved at every call.  A Baumgarte term (rate ``BAUMGARTE``)
pulls rounding-level drift of the lengths back; the exact motion, which keeps them, is unchanged by it.

Everything here is numpy and the course's ``simulate`` (no widgets), so pytest checks it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dyncourse.simulate import simulate
from dyncourse.validation import require_finite, require_positive

__all__ = ["BAUMGARTE", "DoublePendulumRun", "cartesian_state", "separation", "simulate_double_pendulum"]

BAUMGARTE = 5.0
"""Rate (1/s) at which drift of the rod lengths is damped; far slower than the solver's steps."""


def cartesian_state(theta1, theta2, omega1, omega2, l1, l2) -> np.ndarray:
    """Bob positions and velocities from rod angles (from the downward vertical) and their rates."""
    e1 = np.array([np.sin(theta1), -np.cos(theta1)])
    e2 = np.array([np.sin(theta2), -np.cos(theta2)])
    n1 = np.array([np.cos(theta1), np.sin(theta1)])
    n2 = np.array([np.cos(theta2), np.sin(theta2)])
    r1 = l1 * e1
    r2 = r1 + l2 * e2
    v1 = l1 * omega1 * n1
    v2 = v1 + l2 * omega2 * n2
    return np.concatenate([r1, r2, v1, v2])


def _rhs(t, s, p):
    r1, r2, v1, v2 = s[0:2], s[2:4], s[4:6], s[6:8]
    m1, m2, l1, l2, k = p["m1"], p["m2"], p["l1"], p["l2"], BAUMGARTE
    gvec = np.array([0.0, -p["g"]])
    e = r2 - r1
    d1, d2 = np.hypot(*r1), np.hypot(*e)
    u1, u2 = r1 / d1, e / d2
    w = v2 - v1
    # Second derivative of c1 = (|r1|^2 - l1^2)/2 and c2 = (|e|^2 - l2^2)/2, with c'' + 2k c' + k^2 c = 0.
    rhs1 = -v1 @ v1 - 2 * k * (r1 @ v1) - k**2 * 0.5 * (d1**2 - l1**2) - r1 @ gvec
    rhs2 = -w @ w - 2 * k * (e @ w) - k**2 * 0.5 * (d2**2 - l2**2)
    a = np.array([[-d1 / m1, (r1 @ u2) / m1],
                  [(e @ u1) / m1, -d2 * (1.0 / m1 + 1.0 / m2)]])
    t1, t2 = np.linalg.solve(a, [rhs1, rhs2])
    a1 = (-t1 * u1 + t2 * u2) / m1 + gvec
    a2 = -t2 * u2 / m2 + gvec
    return np.concatenate([v1, v2, a1, a2])


@dataclass(frozen=True)
class DoublePendulumRun:
    """One simulated motion, sampled at evenly spaced frames.

    Attributes
    ----------
    t : ndarray
        Frame times (s).
    x1, y1, x2, y2 : ndarray
        Bob positions at each frame (m), pivot at the origin, y up.
    theta1, theta2 : ndarray
        Rod angles from the downward vertical (rad), recovered from the positions (in (-pi, pi]).
    energy_drift : float
        ``max |E - E0|`` over the frames, relative to ``(m1 + m2) g (l1 + l2)``.
    length_error : float
        Largest relative error of either rod length over the frames.
    nfev : int
        Right-hand-side evaluations.
    """

    t: np.ndarray
    x1: np.ndarray
    y1: np.ndarray
    x2: np.ndarray
    y2: np.ndarray
    theta1: np.ndarray
    theta2: np.ndarray
    energy_drift: float
    length_error: float
    nfev: int

    def trail(self, k: int, n: int) -> tuple[np.ndarray, np.ndarray]:
        """The second bob's path over the ``n`` frames up to frame ``k`` (for drawing its trail)."""
        lo = max(0, int(k) - int(n) + 1)
        return self.x2[lo:k + 1], self.y2[lo:k + 1]


def _params(m1, m2, l1, l2, g):
    names = ("m1", "m2", "l1", "l2", "g")
    return {n: require_positive(n, v) for n, v in zip(names, (m1, m2, l1, l2, g), strict=True)}


def simulate_double_pendulum(theta1: float, theta2: float, omega1: float = 0.0, omega2: float = 0.0, *,
                             m1: float = 1.0, m2: float = 1.0, l1: float = 1.0, l2: float = 1.0,
                             g: float = 9.81, t_end: float = 20.0, n_frames: int = 501,
                             rtol: float = 1e-10) -> DoublePendulumRun:
    """Simulate the double pendulum from the given angles (rad) and rates (rad/s).

    Parameters
    ----------
    theta1, theta2 : float
        Angles of the two rods from the downward vertical (rad).
    omega1, omega2 : float
        Their rates (rad/s).
    m1, m2, l1, l2, g : float
        Masses (kg), rod lengths (m), gravity (m/s^2); all positive.
    t_end : float
        Simulated time (s).
    n_frames : int
        Evenly spaced output frames (the animation's).
    rtol : float
        Solver tolerance (DOP853; ``atol = rtol / 100`` m).

    Returns
    -------
    DoublePendulumRun
    """
    p = _params(m1, m2, l1, l2, g)
    angles = [require_finite(n, v) for n, v in (("theta1", theta1), ("theta2", theta2),
                                                 ("omega1", omega1), ("omega2", omega2))]
    t_end = require_positive("t_end", t_end)
    s0 = cartesian_state(*angles, l1, l2)
    frames = np.linspace(0.0, t_end, int(n_frames))
    res = simulate(_rhs, (0.0, t_end), s0, p, t_eval=frames, method="DOP853", rtol=rtol, atol=rtol * 1e-2)
    if not res.success:
        raise RuntimeError(f"the solver stopped early: {res.message}")
    s = res.z
    x1, y1, x2, y2 = s[:, 0], s[:, 1], s[:, 2], s[:, 3]
    v1_sq = s[:, 4] ** 2 + s[:, 5] ** 2
    v2_sq = s[:, 6] ** 2 + s[:, 7] ** 2
    energy = 0.5 * m1 * v1_sq + 0.5 * m2 * v2_sq + g * (m1 * y1 + m2 * y2)
    scale = (m1 + m2) * g * (l1 + l2)
    len1 = np.hypot(x1, y1) / l1 - 1.0
    len2 = np.hypot(x2 - x1, y2 - y1) / l2 - 1.0
    return DoublePendulumRun(
        t=res.t, x1=x1, y1=y1, x2=x2, y2=y2,
        theta1=np.arctan2(x1, -y1), theta2=np.arctan2(x2 - x1, -(y2 - y1)),
        energy_drift=float(np.max(np.abs(energy - energy[0])) / scale),
        length_error=float(max(np.max(np.abs(len1)), np.max(np.abs(len2)))),
        nfev=res.nfev,
    )


def separation(run_a: DoublePendulumRun, run_b: DoublePendulumRun) -> np.ndarray:
    """Distance in the angle plane, ``|(theta1, theta2)_a - (theta1, theta2)_b|`` (rad), at each frame.

    Differences are wrapped to (-pi, pi], so a rod that has turned over once more in one run than in the
    other is not counted as 2 pi apart.
    """
    d1 = np.angle(np.exp(1j * (run_a.theta1 - run_b.theta1)))
    d2 = np.angle(np.exp(1j * (run_a.theta2 - run_b.theta2)))
    return np.hypot(d1, d2)

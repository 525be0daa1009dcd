"""The double pendulum (chapter 00-simulation; the guide's simulation recipe, section 3, and its animation, 5.3).

Two point masses on massless rigid rods swing in a vertical plane: ``m1`` on a rod of length ``l1`` from a
fixed pivot, ``m2`` on a rod of length ``l2`` from ``m1``.  Both angles are measured from the **downward**
vertical, positive counter-clockwise, so the bobs sit at

    r1 = l1 (sin th1, -cos th1),        r2 = r1 + l2 (sin th2, -cos th2).

With ``d = th1 - th2``, Lagrange's equations (or Newton's law for each bob with the two rod forces as
unknowns) give the linear system ``M(q) [a1, a2] = f(q, w)`` in the angular accelerations, with

    M = [[(m1 + m2) l1**2,      m2 l1 l2 cos d],
         [m2 l1 l2 cos d,       m2 l2**2      ]],
    f = [-m2 l1 l2 w2**2 sin d - (m1 + m2) g l1 sin th1,
          m2 l1 l2 w1**2 sin d - m2 g l2 sin th2].

Its determinant ``m2 l1**2 l2**2 (m1 + m2 sin(d)**2)`` never vanishes, so the accelerations exist at every
state.  :func:`double_pendulum_rhs` solves it in closed form, written so that ``m2 = 0`` is allowed (the first
link then moves as a simple pendulum).  The energy (:func:`double_pendulum_energy`, potential zero at the
pivot's height) is the one invariant.  ``SKETCH`` below draws the system.
"""

from __future__ import annotations

import math

import numpy as np

from dyncourse import systems
from dyncourse.validation import as_state, require_params

__all__ = [
    "DOUBLE_PENDULUM",
    "STATE_NAMES",
    "double_pendulum_energy",
    "double_pendulum_positions",
    "double_pendulum_rhs",
]

STATE_NAMES = ("theta1", "theta2", "omega1", "omega2")
PARAMETER_NAMES = ("m1", "m2", "l1", "l2", "g")

SKETCH = r"""
        pivot O
   ///////o///////
          |\
          |th1     rod 1, length l1
          |  \
          :   (m1)
          :    |\
          :    |th2   rod 2, length l2 (hangs from m1)
          :    |  \
          v g  :   (m2)     both angles from the downward vertical,
                            positive counter-clockwise
"""


def _params(p):
    return require_params(p, PARAMETER_NAMES, positive=("m1", "l1", "l2", "g"), nonnegative=("m2",))


def double_pendulum_rhs(t, z, p):
    """Right-hand side of the double pendulum's equations of motion.

    Parameters
    ----------
    t : float
        Time [s] (unused: the system is autonomous).
    z : array_like, shape (4,)
        ``[theta1, theta2, omega1, omega2]``: the angles of the two rods from the downward vertical [rad]
        and their rates [rad/s].
    p : dict
        ``{"m1", "m2": masses [kg], "l1", "l2": rod lengths [m], "g": gravity [m/s^2]}``; ``m2`` may be 0,
        the others are positive.

    Returns
    -------
    ndarray, shape (4,)
        ``[omega1, omega2, alpha1, alpha2]`` with

        ``alpha1 = (-(m1 + m2) g sin th1 + m2 g sin th2 cos d - m2 sin d (l1 w1**2 cos d + l2 w2**2))
        / (l1 (m1 + m2 sin(d)**2))`` and ``alpha2 = (l1 w1**2 sin d - g sin th2 - l1 alpha1 cos d) / l2``,
        ``d = th1 - th2`` (the second row of ``M a = f`` divided by ``m2``, the first eliminated with it).
    """
    th1, th2, w1, w2 = as_state(z, STATE_NAMES)
    q = _params(p)
    m1, m2, l1, l2, g = (q[k] for k in PARAMETER_NAMES)
    d = th1 - th2
    s, c = math.sin(d), math.cos(d)
    alpha1 = (-(m1 + m2) * g * math.sin(th1) + m2 * g * math.sin(th2) * c
              - m2 * s * (l1 * w1**2 * c + l2 * w2**2)) / (l1 * (m1 + m2 * s**2))
    alpha2 = (l1 * w1**2 * s - g * math.sin(th2) - l1 * alpha1 * c) / l2
    return np.array([w1, w2, alpha1, alpha2])


def double_pendulum_energy(z, p):
    """Total mechanical energy of the double pendulum [J], potential energy zero at the pivot's height.

    Parameters
    ----------
    z : array_like, shape (4,)
        ``[theta1, theta2, omega1, omega2]`` [rad, rad, rad/s, rad/s].
    p : dict
        ``{"m1", "m2", "l1", "l2", "g"}`` as in :func:`double_pendulum_rhs`.

    Returns
    -------
    float
        ``m1 v1**2 / 2 + m2 v2**2 / 2 + m1 g y1 + m2 g y2`` with ``v1**2 = l1**2 w1**2``,
        ``v2**2 = l1**2 w1**2 + l2**2 w2**2 + 2 l1 l2 w1 w2 cos(th1 - th2)`` (the second bob moves with the
        first and about it), ``y1 = -l1 cos th1`` and ``y2 = y1 - l2 cos th2`` (heights above the pivot).
    """
    th1, th2, w1, w2 = as_state(z, STATE_NAMES)
    q = _params(p)
    m1, m2, l1, l2, g = (q[k] for k in PARAMETER_NAMES)
    v1_sq = (l1 * w1) ** 2
    v2_sq = v1_sq + (l2 * w2) ** 2 + 2.0 * l1 * l2 * w1 * w2 * math.cos(th1 - th2)
    y1 = -l1 * math.cos(th1)
    y2 = y1 - l2 * math.cos(th2)
    return 0.5 * m1 * v1_sq + 0.5 * m2 * v2_sq + m1 * g * y1 + m2 * g * y2


def double_pendulum_positions(z, p):
    """Positions ``(x1, y1, x2, y2)`` [m] of the two bobs, pivot at the origin, y up.

    ``z`` may be one state (shape (4,)) or a trajectory (shape (N, 4)); the result has the matching shape.
    """
    arr = np.asarray(z, dtype=float)
    q = _params(p)
    th1, th2 = arr[..., 0], arr[..., 1]
    x1, y1 = q["l1"] * np.sin(th1), -q["l1"] * np.cos(th1)
    return x1, y1, x1 + q["l2"] * np.sin(th2), y1 - q["l2"] * np.cos(th2)


def _sample_state(rng, p):
    # Any angles; rates up to about the natural rate of each link, so that a two-second trajectory stays
    # well inside what a tight solver reproduces to 1e-5 despite the chaos.
    w1 = math.sqrt(p["g"] / p["l1"])
    w2 = math.sqrt(p["g"] / p["l2"])
    return np.array([rng.uniform(-math.pi, math.pi), rng.uniform(-math.pi, math.pi),
                     rng.uniform(-w1, w1), rng.uniform(-w2, w2)])


DOUBLE_PENDULUM = systems.DOUBLE_PENDULUM.model(
    rhs=double_pendulum_rhs,
    sample_state=_sample_state,
    invariants={"energy": double_pendulum_energy},
    sketch=SKETCH,
)
"""The double pendulum with two 1 kg bobs on 1 m rods (sketch in ``SKETCH``)."""

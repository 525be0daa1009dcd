"""Inertia and Euler's equations for a rigid body (chapter 05-euler-equations; the guide's section 2.7).

The inertia matrix about a point, in a body frame, is
``I = integral( (r.r) 1 - r r^T ) dm``: the diagonal holds the moments ``integral(y^2 + z^2) dm`` (always
positive), the off-diagonal entries the *negated* products ``-integral(x y) dm``.  It is symmetric and
positive definite; its eigenvalues are the principal moments and its eigenvectors the principal axes.
Any moment is at most the sum of the other two (``I3 <= I1 + I2``, equality for a flat plate).

With the body frame along the principal axes and no torque, ``dH/dt = 0`` written in the turning body
frame, ``dH/dt|body + omega x H = 0`` with ``H = (I1 w1, I2 w2, I3 w3)``, gives Euler's equations::

    I1 w1' = (I2 - I3) w2 w3
    I2 w2' = (I3 - I1) w3 w1          (each line the previous one with 1 -> 2 -> 3 -> 1)
    I3 w3' = (I1 - I2) w1 w2

They conserve the kinetic energy ``T = (I1 w1^2 + I2 w2^2 + I3 w3^2) / 2`` and ``|H|^2``.  Spin about
the axis of largest or smallest moment is stable; spin about the intermediate axis is not (the
Dzhanibekov or tennis-racket effect).
"""

from __future__ import annotations

import numpy as np

from dyncourse.model import Model, Parameter, State
from dyncourse.validation import as_state, require_params

__all__ = [
    "RIGID_BODY",
    "angular_momentum_squared",
    "euler_rhs",
    "kinetic_energy",
    "principal_moments",
]

STATE_NAMES = ("w1", "w2", "w3")
MOMENTS = ("I1", "I2", "I3")


def principal_moments(I):
    """Principal moments and principal axes of an inertia matrix.

    Parameters
    ----------
    I : array_like, shape (3, 3)
        Inertia matrix [kg m^2] in any body frame: symmetric, positive definite, and obeying the
        triangle inequality between its principal moments (as every real body does).

    Returns
    -------
    moments : ndarray, shape (3,)
        Principal moments in ascending order [kg m^2].
    axes : ndarray, shape (3, 3)
        Unit principal axes as columns, ``axes[:, k]`` belonging to ``moments[k]``, in the components of
        the input frame; a right-handed set (``det(axes) = +1``).  Each axis is defined up to its sign,
        and any axes spanning a repeated moment's plane would do as well.

    Raises
    ------
    ValueError
        If ``I`` is not a finite 3x3 matrix, not symmetric, not positive definite, or its moments break
        the triangle inequality.
    """
    A = np.array(I, dtype=float)
    if A.shape != (3, 3):
        raise ValueError(f"inertia matrix I must be 3x3, got shape {A.shape}")
    if not np.all(np.isfinite(A)):
        raise ValueError(f"inertia matrix I must be finite, got {A.tolist()}")
    scale = float(np.max(np.abs(A)))
    if scale == 0.0:
        raise ValueError("inertia matrix I is zero; it must be positive definite")
    if np.max(np.abs(A - A.T)) > 1e-9 * scale:
        raise ValueError(f"inertia matrix I must be symmetric (I[i, j] == I[j, i]), got {A.tolist()}")
    moments, axes = np.linalg.eigh(0.5 * (A + A.T))  # eigh: ascending eigenvalues, orthonormal columns
    if moments[0] <= 1e-12 * scale:
        raise ValueError(
            f"inertia matrix I must be positive definite; its principal moments are {moments.tolist()}"
        )
    if moments[2] > (moments[0] + moments[1]) * (1.0 + 1e-9):
        raise ValueError(
            f"inertia matrix I is not that of a real body: the largest principal moment {moments[2]:g} "
            f"exceeds the sum of the other two {moments[0] + moments[1]:g}"
        )
    if np.linalg.det(axes) < 0.0:
        axes[:, 2] = -axes[:, 2]
    return moments, axes


def _moments(p) -> tuple[float, float, float]:
    q = require_params(p, MOMENTS, positive=MOMENTS)
    return q["I1"], q["I2"], q["I3"]


def euler_rhs(t, w, p):
    """Euler's equations for a torque-free rigid body, in principal axes.

    Parameters
    ----------
    t : float
        Time [s] (unused).
    w : array_like, shape (3,)
        ``[w1, w2, w3]``, the angular velocity in principal body components [rad/s].
    p : dict
        ``{"I1", "I2", "I3"}``: the principal moments [kg m^2], positive.

    Returns
    -------
    ndarray, shape (3,)
        ``[(I2 - I3) w2 w3 / I1, (I3 - I1) w3 w1 / I2, (I1 - I2) w1 w2 / I3]`` [rad/s^2].
    """
    w1, w2, w3 = as_state(w, STATE_NAMES)
    I1, I2, I3 = _moments(p)
    return np.array([(I2 - I3) * w2 * w3 / I1, (I3 - I1) * w3 * w1 / I2, (I1 - I2) * w1 * w2 / I3])


def kinetic_energy(w, p):
    """Rotational kinetic energy ``(I1 w1^2 + I2 w2^2 + I3 w3^2) / 2`` [J]."""
    w = as_state(w, STATE_NAMES)
    return 0.5 * float(np.dot(_moments(p), w**2))


def angular_momentum_squared(w, p):
    """Squared magnitude of the angular momentum, ``|H|^2 = sum (Ii wi)^2`` [(kg m^2/s)^2]."""
    w = as_state(w, STATE_NAMES)
    return float(np.sum((np.array(_moments(p)) * w) ** 2))


def _sample_omega(rng, p):
    return rng.uniform(-2.0, 2.0, size=3)


SKETCH = r"""
              b3 (I3)
              |
          +---|-------+
         /    |      /|        principal axes b1, b2, b3 through the mass centre;
        +-----------+ |        w = w1 b1 + w2 b2 + w3 b3, no torque
        |     o-----|-+---- b2 (I2)
        |    /      |/
        +---/-------+
           b1 (I1)
"""

RIGID_BODY = Model(
    name="rigid_body",
    rhs=euler_rhs,
    states=(
        State("w1", "rad/s", "angular velocity about principal axis 1"),
        State("w2", "rad/s", "angular velocity about principal axis 2"),
        State("w3", "rad/s", "angular velocity about principal axis 3"),
    ),
    parameters=(
        Parameter("I1", 1.0, "kg m^2", 0.5, 3.0, "principal moment of inertia about b1"),
        Parameter("I2", 1.5, "kg m^2", 0.5, 3.0, "principal moment of inertia about b2"),
        Parameter("I3", 2.0, "kg m^2", 0.5, 3.0, "principal moment of inertia about b3"),
    ),
    sample_state=_sample_omega,
    invariants={"kinetic_energy": kinetic_energy, "H_squared": angular_momentum_squared},
    sketch=SKETCH,
)
"""Torque-free rigid body (Euler's equations); invariants: kinetic energy and ``|H|^2``.

::

""" + "\n".join("    " + line for line in SKETCH.strip("\n").splitlines())

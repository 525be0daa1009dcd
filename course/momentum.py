"""Linear momentum, impulse and angular momentum of a particle (the guide's 2.3, 2.4 and 6.1).

::

     before:   [ m_a ] --> v_a        [ m_b ] --> v_b
     after (they stick):   [ m_a | m_b ] --> v_f = (m_a v_a + m_b v_b) / (m_a + m_b)

- Impulse: ``I = integral of F dt = m (v(t2) - v(t1))`` (constant mass).
- Angular momentum about O: ``H_O = r x m v``; for a planar motion only its z-component survives,
  ``H_z = m (r_x v_y - r_y v_x)``.
- A collision conserves the pair's momentum whatever it does to kinetic energy.  The blocks share one
  final velocity only when they stick (*perfectly* inelastic, restitution ``e = 0``); an ordinary inelastic
  collision (``0 < e < 1``) also loses kinetic energy but the blocks separate.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import trapezoid

from dyncourse.validation import as_vector, require_finite, require_positive

__all__ = ["angular_momentum_z", "collision_velocities", "impulse", "perfectly_inelastic"]


def _velocity(name, v):
    arr = np.asarray(v, dtype=float)
    if arr.ndim == 0:
        arr = arr.reshape(1)
    if arr.ndim != 1 or arr.size == 0 or arr.size > 3:
        raise ValueError(f"{name} must be a scalar or a vector of length 1 to 3, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr}")
    return arr


def perfectly_inelastic(m_a, v_a, m_b, v_b):
    """Common velocity of two bodies that stick together: ``(m_a v_a + m_b v_b) / (m_a + m_b)``.

    Parameters
    ----------
    m_a, m_b : float
        Masses, kg (> 0).
    v_a, v_b : float or array_like
        Velocities before the collision, m/s; vectors of the same length (a scalar counts as length 1).

    Returns
    -------
    ndarray
        The velocity after the collision, a vector of the inputs' length.
    """
    m_a = require_positive("m_a", m_a)
    m_b = require_positive("m_b", m_b)
    va = _velocity("v_a", v_a)
    vb = _velocity("v_b", v_b)
    if va.shape != vb.shape:
        raise ValueError(f"v_a and v_b must have the same length, got {va.size} and {vb.size}")
    return (m_a * va + m_b * vb) / (m_a + m_b)


def collision_velocities(m_a, v_a, m_b, v_b, e):
    """Velocities after a head-on collision with coefficient of restitution ``e`` (1-D, along the line).

    Momentum is conserved and the speed of separation is ``e`` times the speed of approach:
    ``v_b' - v_a' = -e (v_b - v_a)``.  ``e = 1`` is elastic, ``e = 0`` perfectly inelastic (the bodies
    stick, :func:`perfectly_inelastic`), anything between is inelastic.

    Parameters
    ----------
    m_a, m_b : float
        Masses, kg (> 0).
    v_a, v_b : float
        Velocities before, m/s, along the line of impact.
    e : float
        Coefficient of restitution, in [0, 1].

    Returns
    -------
    tuple of float
        ``(v_a', v_b')``.
    """
    m_a = require_positive("m_a", m_a)
    m_b = require_positive("m_b", m_b)
    v_a = require_finite("v_a", v_a)
    v_b = require_finite("v_b", v_b)
    e = require_finite("e", e)
    if not 0.0 <= e <= 1.0:
        raise ValueError(f"e (coefficient of restitution) must be in [0, 1], got {e}")
    v_cm = (m_a * v_a + m_b * v_b) / (m_a + m_b)
    # In the centre-of-mass frame each velocity is reversed and scaled by e.
    return v_cm - e * (v_a - v_cm), v_cm - e * (v_b - v_cm)


def impulse(t, F):
    """Impulse ``integral of F dt`` of a sampled force, by the trapezoid rule.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times, s, strictly increasing, N >= 2.
    F : array_like, shape (N, d) or (N,)
        Force samples, N; row i is the force at ``t[i]``.  A 1-D array is one component.

    Returns
    -------
    ndarray, shape (d,)
        The impulse, N s (shape (1,) for a 1-D F).
    """
    t = np.asarray(t, dtype=float)
    F = np.asarray(F, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise ValueError(f"t must be a 1-D array of at least 2 sample times, got shape {t.shape}")
    if F.ndim == 1:
        F = F[:, None]
    if F.ndim != 2 or F.shape[0] != t.size:
        raise ValueError(f"F must have shape (N, d) with N = len(t) = {t.size}, got {F.shape}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(F))):
        raise ValueError("t and F must be finite")
    if np.any(np.diff(t) <= 0):
        raise ValueError("t must be strictly increasing")
    return trapezoid(F, t, axis=0)


def angular_momentum_z(r, v, m):
    """z-component of the angular momentum ``r x m v`` about the origin: ``m (r_x v_y - r_y v_x)``.

    Parameters
    ----------
    r : array_like, shape (2,) or (3,)
        Position from the origin, m (only x and y enter).
    v : array_like, shape (2,) or (3,)
        Velocity, m/s.
    m : float
        Mass, kg (> 0).

    Returns
    -------
    float
        ``H_z`` in kg m^2/s, positive for counter-clockwise motion seen from +z.
    """
    r = as_vector("r", r, (2, 3))
    v = as_vector("v", v, (2, 3))
    m = require_positive("m", m)
    return float(m * (r[0] * v[1] - r[1] * v[0]))

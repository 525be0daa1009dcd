"""Wrong answers to the chapter 03 momentum functions."""

from __future__ import annotations

import numpy as np

from ..misconception import misconception


@misconception("perfectly_inelastic", "averaged the two velocities: (v_a + v_b)/2 is right only for equal "
               "masses (the guide's v_f = v_a/2 case)")
def inelastic_plain_average(m_a, v_a, m_b, v_b):
    return (np.atleast_1d(np.asarray(v_a, float)) + np.atleast_1d(np.asarray(v_b, float))) / 2


@misconception("perfectly_inelastic", "divided the total momentum by m_a alone; the combined body has mass "
               "m_a + m_b")
def inelastic_wrong_mass(m_a, v_a, m_b, v_b):
    return (m_a * np.atleast_1d(np.asarray(v_a, float)) + m_b * np.atleast_1d(np.asarray(v_b, float))) / m_a


@misconception("perfectly_inelastic", "conserved kinetic energy instead of momentum (a sticking collision "
               "always loses kinetic energy)")
def inelastic_energy_conserved(m_a, v_a, m_b, v_b):
    va, vb = np.atleast_1d(np.asarray(v_a, float)), np.atleast_1d(np.asarray(v_b, float))
    ke = 0.5 * m_a * va @ va + 0.5 * m_b * vb @ vb
    p = m_a * va + m_b * vb
    norm = np.linalg.norm(p)
    direction = p / norm if norm > 0 else np.zeros_like(p)
    return direction * np.sqrt(2 * ke / (m_a + m_b))


@misconception("impulse", "trapezoid rule over the sample index, not over time (np.trapezoid(F) without t)")
def impulse_unit_spacing(t, F):
    F = np.asarray(F, float)
    F = F[:, None] if F.ndim == 1 else F
    return np.trapezoid(F, axis=0)


@misconception("impulse", "left Riemann sum sum(F[i] * dt[i]): drops the last sample and is only first order")
def impulse_left_sum(t, F):
    t, F = np.asarray(t, float), np.asarray(F, float)
    F = F[:, None] if F.ndim == 1 else F
    return (F[:-1] * np.diff(t)[:, None]).sum(axis=0)


@misconception("impulse", "force times total duration with the mean force of the samples (exact only for a "
               "uniformly sampled, linearly varying force)")
def impulse_mean_force(t, F):
    t, F = np.asarray(t, float), np.asarray(F, float)
    F = F[:, None] if F.ndim == 1 else F
    return F.mean(axis=0) * (t[-1] - t[0])


@misconception("angular_momentum_z", "order of the cross product reversed: r_y*v_x - r_x*v_y is (m v) x r")
def angular_momentum_sign(r, v, m):
    return m * (r[1] * v[0] - r[0] * v[1])


@misconception("angular_momentum_z", "the mass is left out: r x v is the angular momentum per unit mass")
def angular_momentum_no_mass(r, v, m):
    return r[0] * v[1] - r[1] * v[0]


@misconception("angular_momentum_z", "used |r| |m v| without the sine of the angle between them")
def angular_momentum_no_sine(r, v, m):
    return m * float(np.hypot(r[0], r[1]) * np.hypot(v[0], v[1]))

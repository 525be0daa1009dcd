"""Wrong answers to the exercises of 03-momentum that feedback can name: impulse, collisions and angular
momentum (``course/momentum.py``); the baseball with drag, several from the guide's code
(``course/projectile.py``).

The ``hits_ground`` entries carry their own ``terminal`` and ``direction`` attributes on
``misconception.implementation`` (the :class:`~autograder.misconceptions.Misconception` wrapper itself is
frozen); pass the implementation, not the wrapper, to ``simulate`` as an event.
"""

from __future__ import annotations

import math

import numpy as np

from dyncourse.simulate import simulate

from . import misconception

# --- impulse, collisions and angular momentum (course/momentum.py) ------------------------------------------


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


# --- the baseball with drag, several from the guide's code (course/projectile.py) ---------------------------


def _drag_factor(p):
    return 0.5 * p["rho"] * p["Cd"] * p["A"]


@misconception("projectile_rhs", "the drag force is not divided by the mass: 0.5*rho*Cd*A*|v|*v is a force, "
               "the state needs an acceleration", errata="ch03:2")
def projectile_drag_not_divided_by_mass(t, z, p):
    vx, vy = z[2], z[3]
    k = _drag_factor(p) * math.hypot(vx, vy)
    return [vx, vy, -k * vx, -p["g"] - k * vy]


@misconception("projectile_rhs", "the drag has the wrong sign: it must oppose the velocity",
               errata="ch03:3")
def projectile_drag_sign_flipped(t, z, p):
    vx, vy = z[2], z[3]
    k = _drag_factor(p) / p["m"] * math.hypot(vx, vy)
    return [vx, vy, k * vx, -p["g"] + k * vy]


@misconception("projectile_rhs", "gravity points up (+g along y); it acts along -y", errata="ch03:4")
def projectile_gravity_up(t, z, p):
    vx, vy = z[2], z[3]
    k = _drag_factor(p) / p["m"] * math.hypot(vx, vy)
    return [vx, vy, -k * vx, p["g"] - k * vy]


@misconception("projectile_rhs", "drag linear in the velocity (c*v/m); this model's drag is quadratic, "
               "c*|v|*v/m")
def projectile_linear_drag(t, z, p):
    vx, vy = z[2], z[3]
    k = _drag_factor(p) / p["m"]
    return [vx, vy, -k * vx, -p["g"] - k * vy]


@misconception("projectile_rhs", "drag worked out per component (|vx|*vx, |vy|*vy); it is |v|*v with the "
               "full speed |v| in both components")
def projectile_componentwise_drag(t, z, p):
    vx, vy = z[2], z[3]
    k = _drag_factor(p) / p["m"]
    return [vx, vy, -k * abs(vx) * vx, -p["g"] - k * abs(vy) * vy]


def _ground_any_direction(t, z, p):
    return z[1]


_ground_any_direction.terminal = True
_ground_any_direction.direction = 0

hits_ground_direction_zero = misconception(
    "hits_ground", "direction = 0 also stops the run where y rises through 0: a launch from the ground "
    "ends at t = 0 in scipy (MATLAB skips a terminal event in its first step); use direction = -1 (falling)",
    errata="ch03:7")(_ground_any_direction)


def _ground_not_terminal(t, z, p):
    return z[1]


_ground_not_terminal.terminal = False
_ground_not_terminal.direction = -1

hits_ground_not_terminal = misconception(
    "hits_ground", "terminal is not set: the event is recorded but the ball keeps going below the ground"
)(_ground_not_terminal)


def _ground_rising(t, z, p):
    return z[1]


_ground_rising.terminal = True
_ground_rising.direction = 1

hits_ground_rising = misconception(
    "hits_ground", "direction = +1 catches y rising through 0, not the landing (y falling)")(_ground_rising)


@misconception("projectile_range", "used the drag-free range formula v0^2*sin(2*angle)/g: it ignores drag "
               "and the launch height")
def range_drag_free_formula(v0, angle, y0, p):
    return v0**2 * math.sin(2 * angle) / p["g"]


def _simulated_range(rhs, v0, angle, y0, p, level):
    def down(t, z, q):
        return z[1] - level

    down.terminal, down.direction = True, -1
    z0 = [0.0, y0, v0 * math.cos(angle), v0 * math.sin(angle)]
    res = simulate(rhs, (0.0, 1e3), z0, p, events=down, rtol=1e-10, atol=1e-10)
    return float(res.z_events["down"][0][0]) if res.z_events["down"].size else float(res.final[0])


def _right_rhs(t, z, p):
    vx, vy = z[2], z[3]
    k = _drag_factor(p) / p["m"] * math.hypot(vx, vy)
    return [vx, vy, -k * vx, -p["g"] - k * vy]


@misconception("projectile_range",
               "stopped where the ball comes back to its launch height, not at the ground")
def range_to_launch_height(v0, angle, y0, p):
    return _simulated_range(_right_rhs, v0, angle, y0, p, level=y0)


@misconception("projectile_range", "the drag force is not divided by the mass", errata="ch03:2")
def range_drag_not_divided_by_mass(v0, angle, y0, p):
    return _simulated_range(projectile_drag_not_divided_by_mass.implementation, v0, angle, y0, p, level=0.0)

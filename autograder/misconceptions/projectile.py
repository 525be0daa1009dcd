"""Wrong answers to the chapter 03 projectile functions, several copied from the guide's baseball code.

The ``hits_ground`` entries carry their own ``terminal`` and ``direction`` attributes on
``misconception.implementation`` (the :class:`~autograder.misconception.Misconception` wrapper itself is
frozen); pass the implementation, not the wrapper, to ``simulate`` as an event.
"""

from __future__ import annotations

import math

from dyncourse.simulate import simulate

from ..misconception import misconception


def _drag_factor(p):
    return 0.5 * p["rho"] * p["Cd"] * p["A"]


@misconception("projectile_rhs", "the drag force is not divided by the mass: 0.5*rho*Cd*A*|v|*v is a force, "
               "the state needs an acceleration", errata="projectile:1")
def projectile_drag_not_divided_by_mass(t, z, p):
    vx, vy = z[2], z[3]
    k = _drag_factor(p) * math.hypot(vx, vy)
    return [vx, vy, -k * vx, -p["g"] - k * vy]


@misconception("projectile_rhs", "the drag has the wrong sign: it must oppose the velocity",
               errata="projectile:2")
def projectile_drag_sign_flipped(t, z, p):
    vx, vy = z[2], z[3]
    k = _drag_factor(p) / p["m"] * math.hypot(vx, vy)
    return [vx, vy, k * vx, -p["g"] + k * vy]


@misconception("projectile_rhs", "gravity points up (+g along y); it acts along -y", errata="projectile:3")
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
    errata="projectile:6")(_ground_any_direction)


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


@misconception("projectile_range", "the drag force is not divided by the mass", errata="projectile:1")
def range_drag_not_divided_by_mass(v0, angle, y0, p):
    return _simulated_range(projectile_drag_not_divided_by_mass.implementation, v0, angle, y0, p, level=0.0)

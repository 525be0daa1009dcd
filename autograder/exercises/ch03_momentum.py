"""Exercises of 03-momentum: impulse, the sticking collision, angular momentum, the baseball with drag."""

from __future__ import annotations

import math

import numpy as np

from course.projectile import PROJECTILE
from dyncourse.forms import Real, Vector

from .builders import function_exercise, rhs_exercise

A = "03-momentum"
BASEBALL = {"m": 0.145, "g": 9.81, "rho": 1.3, "Cd": 0.3, "A": 4.2e-3}
NO_AIR = dict(BASEBALL, rho=0.0)
# Terminal speed sqrt(m g / c) with c = rho Cd A / 2, written out here for the edge case below.
V_TERMINAL = math.sqrt(BASEBALL["m"] * BASEBALL["g"] / (0.5 * BASEBALL["rho"] * BASEBALL["Cd"] * BASEBALL["A"]))
# A men's shot put: 7.26 kg, 120 mm across (A = pi d^2 / 4); drag barely matters.
SHOT = {"m": 7.26, "g": 9.81, "rho": 1.2, "Cd": 0.5, "A": math.pi * 0.12**2 / 4}
GUIDE_LAUNCH = (45.0, math.radians(35.0), 1.0)


def _a(*xs):
    return np.array(xs, dtype=float)


def _inelastic_args(rng):
    # 2- or 3-vectors, unequal masses (equal ones hide an averaged answer).
    d = int(rng.choice([2, 3]))
    return (float(rng.uniform(0.1, 10.0)), rng.normal(0.0, 4.0, d), float(rng.uniform(0.1, 10.0)),
            rng.normal(0.0, 4.0, d))


def _impulse_args(rng):
    # Uneven sample times (a unit spacing or a mean force would be exact only on even ones) and a
    # force that varies smoothly, like a contact force measured by a load cell.
    n = int(rng.integers(6, 60))
    t = np.cumsum(rng.uniform(0.2, 1.8, n)) * rng.uniform(1e-4, 1e-1)
    t += rng.uniform(-1.0, 1.0)
    d = int(rng.choice([1, 2, 3]))
    phase = rng.uniform(0.0, 2 * math.pi, d)
    amp = rng.uniform(10.0, 500.0, d)
    s = (t - t[0]) / (t[-1] - t[0])
    F = amp * np.sin(math.pi * s[:, None] * rng.uniform(0.5, 3.0) + phase) + rng.normal(0.0, 20.0, d)
    return (t, F)


def _half_sine(n, duration, peak):
    t = np.linspace(0.0, duration, n)
    return t, (peak * np.sin(math.pi * t / duration))[:, None]


def _angular_args(rng):
    d = int(rng.choice([2, 3]))
    return (rng.normal(0.0, 3.0, d), rng.normal(0.0, 3.0, d), float(rng.uniform(0.1, 10.0)))


def _range_args(rng):
    # Balls of many kinds (light and draggy to heavy), launched up from a height, on planets with
    # other g: every flight lands within about 20 s.
    v0 = float(rng.uniform(5.0, 60.0))
    angle = float(rng.uniform(0.05, 1.45))
    y0 = float(rng.uniform(0.2, 20.0))
    p = {"m": float(10 ** rng.uniform(-1.3, 0.7)), "g": float(rng.uniform(5.0, 15.0)),
         "rho": float(rng.uniform(0.8, 1.5)), "Cd": float(rng.uniform(0.1, 1.0)),
         "A": float(10 ** rng.uniform(-3.0, -1.7))}
    return (v0, angle, y0, p)


def _ground_args(rng):
    z, p = PROJECTILE.sample(rng)
    z[1] = rng.uniform(-5.0, 50.0)  # heights on both sides of the ground
    return (float(rng.uniform(0.0, 10.0)), z, p)


EXERCISES = [
    function_exercise(
        function="impulse",
        assignment=A,
        reference="course.momentum:impulse",
        form=Vector(None, rtol=1e-8, atol=1e-10),
        points=2,
        description="impulse of a sampled force F (N rows of d components) by the trapezoid rule",
        sample=_impulse_args,
        edge=[
            ((*_half_sine(51, 7e-4, 2.0e4),), "a bat's half-sine contact force sampled evenly"),
            ((_a(0.0, 0.5, 2.0), np.full((3, 2), [3.0, -1.0])), "a constant force: F times the duration"),
            ((_a(0.0, 0.1, 0.3, 0.35, 1.0), _a([0.0], [2.0], [6.0], [7.0], [20.0])),
             "F = 20 t on uneven samples: exact for a straight line"),
            ((_a(-0.2, 0.0, 0.2), _a([1.0, 0.0, -2.0], [3.0, 1.0, 0.0], [1.0, 0.0, 2.0])),
             "three components, sample times starting before zero"),
        ],
    ),
    function_exercise(
        function="perfectly_inelastic",
        assignment=A,
        reference="course.momentum:perfectly_inelastic",
        form=Vector(None, rtol=1e-8, atol=1e-10),
        points=1,
        description="common velocity (a vector) of two bodies that stick together",
        sample=_inelastic_args,
        edge=[
            ((2.0, _a(3.0, 0.0), 2.0, _a(0.0, 0.0)), "the guide's equal blocks, one at rest: v_a / 2"),
            ((1.5, _a(2.0, -1.0, 0.5), 3.0, _a(-1.0, 0.5, -0.25)), "equal and opposite momenta: they stop"),
            ((0.01, _a(400.0, 0.0, 0.0), 4.0, _a(0.0, 0.0, 0.0)), "a bullet into a wooden block"),
            ((0.17, _a(6.0, 0.0), 0.17, _a(0.0, 4.0)), "two pucks meeting at right angles"),
        ],
    ),
    function_exercise(
        function="angular_momentum_z",
        assignment=A,
        reference="course.momentum:angular_momentum_z",
        form=Real(rtol=1e-8, atol=1e-10),
        points=2,
        description="z-component of r x m v (planar r and v, or 3-vectors)",
        sample=_angular_args,
        edge=[
            ((_a(2.0, 0.0), _a(0.0, 3.0), 0.5), "circling counter-clockwise: H_z = m r v > 0"),
            ((_a(0.0, 1.5), _a(2.0, 0.0), 1.0), "circling clockwise: H_z < 0"),
            ((_a(1.0, 2.0), _a(-3.0, -6.0), 2.0), "moving straight at the origin: H_z = 0"),
            ((_a(1.0, -2.0, 5.0), _a(0.5, 1.0, -3.0), 0.3), "3-vectors: the z parts do not enter H_z"),
        ],
    ),
    rhs_exercise(
        function="projectile_rhs",
        assignment=A,
        reference="course.projectile:projectile_rhs",
        model=PROJECTILE,
        points=4,
        description="derivative of [x, y, vx, vy] for a projectile with gravity and quadratic drag",
        n_sampled=25,
        edge=[
            (0.0, _a(0.0, 1.0, 45.0 * math.cos(math.radians(35)), 45.0 * math.sin(math.radians(35))), BASEBALL,
             "the guide's baseball at launch"),
            (1.0, _a(0.0, 10.0, 0.0, 0.0), BASEBALL, "at rest for an instant: only gravity"),
            (3.0, _a(5.0, 30.0, 0.0, -V_TERMINAL), BASEBALL, "falling at the terminal speed: no acceleration"),
            (0.5, _a(2.0, 5.0, -20.0, -10.0), BASEBALL, "moving left and down: drag points right and up"),
            (0.0, _a(0.0, 1.0, 30.0, 20.0), NO_AIR, "no air (rho = 0): a parabola"),
        ],
        t_end=2.0,
    ),
    function_exercise(
        function="hits_ground",
        assignment=A,
        reference="course.projectile:hits_ground",
        form=Real(rtol=1e-12, atol=1e-12),
        points=1,
        description="event function for the landing: zero at y = 0, terminal, falling only",
        sample=_ground_args,
        n_sampled=8,
        edge=[
            ((0.0, _a(0.0, 0.0, 30.0, 20.0), BASEBALL), "on the ground at launch"),
            ((4.0, _a(110.0, -0.5, 20.0, -25.0), BASEBALL), "just below the ground"),
        ],
        attributes=("terminal", "direction"),
        # What matters most in an event is how the solver uses it: terminal and direction.
        rubric={"sampled": 0.4, "edge": 0.1, "attributes": 0.5},
    ),
    function_exercise(
        function="projectile_range",
        assignment=A,
        reference="course.projectile:projectile_range",
        # Students simulate with their own solver settings: a relative 1e-4 accepts any run with
        # rtol <= 1e-6 or so and still tells a missing mass or a stop at the launch height.
        form=Real(rtol=1e-4, atol=1e-4),
        points=3,
        description="horizontal distance at the landing, found by simulation with an event",
        sample=_range_args,
        n_sampled=8,
        edge=[
            ((*GUIDE_LAUNCH, BASEBALL), "the guide's baseball: about 115 m"),
            ((*GUIDE_LAUNCH, dict(BASEBALL, Cd=0.0)), "the guide's baseball without drag: 195.4 m"),
            ((30.0, math.radians(50.0), 0.0, BASEBALL), "hit from the ground (y0 = 0)"),
            ((20.0, math.radians(-20.0), 15.0, BASEBALL), "thrown downward from a 15 m roof"),
            ((13.5, math.radians(38.0), 2.1, SHOT), "a shot put: drag hardly matters"),
        ],
    ),
]

"""Exercises of 00-simulation: the pendulum's right-hand side, tension and period; the double pendulum.

The double pendulum's equations are not stated in the notebook: the student derives them (free-body
diagrams or Lagrange's equations), so most of the chapter's points sit there.
"""

from __future__ import annotations

import math

import numpy as np

from course.double_pendulum import DOUBLE_PENDULUM
from course.pendulum import PENDULUM
from dyncourse.forms import Real

from .builders import function_exercise, rhs_exercise

A = "00-simulation"
GUIDE = {"g": 9.81, "l": 1.0}
EQUAL = {"m1": 1.0, "m2": 1.0, "l1": 1.0, "l2": 1.0, "g": 9.81}
UNEQUAL = {"m1": 2.0, "m2": 0.5, "l1": 1.2, "l2": 0.6, "g": 9.81}


def _tension_args(rng):
    z, p = PENDULUM.sample(rng)
    return (z, {k: p[k] for k in ("m", "g", "l")})


def _double_energy_args(rng):
    z, p = DOUBLE_PENDULUM.sample(rng)
    return (z, p)


def _period_args(rng):
    p = PENDULUM.sample_params(rng)
    return (float(rng.uniform(0.05, 2.9)) * (1 if rng.random() < 0.8 else -1), {"g": p["g"], "l": p["l"]})


EXERCISES = [
    rhs_exercise(
        function="pendulum_rhs",
        assignment=A,
        reference="course.pendulum:pendulum_rhs",
        model=PENDULUM,
        param_keys=("g", "l"),
        points=3,
        description="derivative of [theta, thetadot] for the simple pendulum",
        edge=[
            (0.0, [0.0, 0.0], GUIDE, "hanging at rest"),
            (0.0, [math.pi / 2, 0.0], GUIDE, "released from the horizontal (the guide's start)"),
            (1.0, [math.pi, 0.0], GUIDE, "balanced upside down"),
            (0.0, [-2.5, 4.0], {"g": 1.62, "l": 0.5}, "on the Moon"),
        ],
        t_end=3.0,
    ),
    function_exercise(
        function="pendulum_tension",
        assignment=A,
        reference="course.pendulum:pendulum_tension",
        form=Real(rtol=1e-6, atol=1e-9),
        points=2,
        description="tension in the string at state z",
        sample=_tension_args,
        edge=[
            ((np.array([0.0, 0.0]), {"m": 0.3, "g": 9.81, "l": 1.0}), "hanging at rest: T = m g"),
            ((np.array([math.pi / 2, 0.0]), {"m": 0.3, "g": 9.81, "l": 1.0}), "horizontal, at rest: T = 0"),
            ((np.array([math.pi, 1.0]), {"m": 1.0, "g": 9.81, "l": 2.0}), "over the top: string slack"),
        ],
    ),
    function_exercise(
        function="pendulum_period",
        assignment=A,
        reference="course.pendulum:pendulum_period",
        form=Real(rtol=1e-5, atol=1e-8),
        points=3,
        description="period of a release from rest at theta0, found by simulation with an event",
        sample=_period_args,
        n_sampled=6,
        edge=[
            ((math.pi / 2, GUIDE), "the guide's release from the horizontal"),
            ((0.01, GUIDE), "small swing: close to 2 pi sqrt(l/g)"),
            ((math.radians(170), GUIDE), "170 degrees: far from the small-angle period"),
            ((-math.pi / 3, GUIDE), "released on the other side (theta0 < 0): the same period as +theta0"),
        ],
    ),
    rhs_exercise(
        function="double_pendulum_rhs",
        assignment=A,
        reference="course.double_pendulum:double_pendulum_rhs",
        model=DOUBLE_PENDULUM,
        points=6,
        description="derivative of [theta1, theta2, omega1, omega2] for the double pendulum (derived, not given)",
        edge=[
            (0.0, [0.0, 0.0, 0.0, 0.0], EQUAL, "hanging at rest: no acceleration"),
            (0.0, [math.pi / 2, math.pi / 2, 0.0, 0.0], EQUAL,
             "both rods horizontal, at rest: the guide-style release"),
            (0.0, [0.3, -0.3, 0.0, 0.0], UNEQUAL, "rods bent the opposite ways, unequal links"),
            (0.0, [0.0, 0.0, 2.0, -2.0], EQUAL, "straight down, rods turning in opposite senses"),
            (0.0, [math.pi, 0.0, 0.0, 0.0], UNEQUAL, "first rod up, second hanging down: folded"),
        ],
        t_end=2.0,
    ),
    function_exercise(
        function="double_pendulum_energy",
        assignment=A,
        reference="course.double_pendulum:double_pendulum_energy",
        form=Real(rtol=1e-8, atol=1e-9),
        points=3,
        description="total mechanical energy of the double pendulum, potential zero at the pivot's height",
        sample=_double_energy_args,
        edge=[
            ((np.array([0.0, 0.0, 0.0, 0.0]), EQUAL), "hanging at rest: -(m1 + m2) g l1 - m2 g l2"),
            ((np.array([math.pi, math.pi, 0.0, 0.0]), UNEQUAL), "balanced straight up: all potential"),
            ((np.array([math.pi / 2, math.pi / 2, 1.3, 1.3]), EQUAL), "straight out, turning as one rod"),
            ((np.array([0.0, 0.0, 1.0, -1.0]), UNEQUAL), "opposite rates: the cross term matters"),
        ],
    ),
]

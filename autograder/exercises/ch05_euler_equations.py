"""Exercises of 05-euler-equations: principal axes, Euler's equations, the heavy symmetric top."""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial.transform import Rotation

from course.heavy_top import (
    GYROSCOPE_Z0,
    HEAVY_TOP,
    nutation_bounds,
    steady_precession_rates,
    top_initial_state,
)
from course.rigid_body import RIGID_BODY
from dyncourse.forms import Axes, Tuple, Vector

from .builders import function_exercise, rhs_exercise

A = "05-euler-equations"
PI = math.pi
D = math.radians
GUIDE_TOP = HEAVY_TOP.defaults()  # the guide's moments with a body that has them (course/heavy_top.py)


def _box_inertia(m, a, b, c):
    """Inertia of a uniform a x b x c box about its centre, in its edge-aligned frame."""
    return np.diag([m * (b * b + c * c), m * (a * a + c * c), m * (a * a + b * b)]) / 12.0


def _inertia_args(rng):
    """A real body's inertia matrix in a randomly turned frame, with well-separated principal moments.

    Moments ``I1 < I2 < I3`` with gaps of at least 15 % of ``I3`` (so each axis is well defined and
    any correct eigen-solver finds it to ~1e-12) and ``I3 <= I1 + I2`` (the triangle inequality of a
    real body), turned by a random rotation ``Q``: ``I = Q diag(I1, I2, I3) Q^T``.
    """
    while True:
        moments = np.sort(rng.uniform(0.2, 5.0, 3))
        top = moments[2]
        if min(np.diff(moments)) >= 0.15 * top and top <= moments[0] + moments[1]:
            break
    Q = Rotation.random(random_state=rng).as_matrix()
    I = Q @ np.diag(moments) @ Q.T
    return (0.5 * (I + I.T),)


def _tilted(I_body, angles_deg):
    C = Rotation.from_euler("ZXZ", angles_deg, degrees=True).as_matrix()  # columns: body axes
    I = C @ I_body @ C.T
    return (0.5 * (I + I.T),)


def _top_sample(rng):
    """HEAVY_TOP's sampler, keeping only starts whose whole motion stays clear of the vertical.

    The nutation bounds (the roots of the energy cubic) bound theta for all time, so a trajectory case
    from these starts never meets the 3-1-3 singularity sin(theta) = 0.
    """
    while True:
        z, p = HEAVY_TOP.sample(rng)
        bounds = nutation_bounds(z, p)
        if bounds.theta_min >= 0.15 and bounds.theta_max <= PI - 0.15:
            return z, p


def _top_initial_args(rng):
    return (float(rng.uniform(-PI, PI)), float(rng.uniform(0.2, PI - 0.2)), float(rng.uniform(-PI, PI)),
            float(rng.uniform(-5.0, 5.0)), float(rng.uniform(-3.0, 3.0)), float(rng.uniform(-120.0, 120.0)))


def _invariant_args(rng):
    z, p = HEAVY_TOP.sample(rng)
    return (z, p)


def _state(phi, theta, psi, phidot, thetadot, psidot):
    return top_initial_state(phi, theta, psi, phidot, thetadot, psidot)


def _steady_start(theta, psidot, p):
    """A start in slow steady precession at tilt theta, spinning at psidot relative to the axis."""
    slow, _ = steady_precession_rates(theta, psidot, p, spin_is="psidot")
    return _state(0.0, theta, 0.0, slow, 0.0, psidot)


EXERCISES = [
    function_exercise(
        function="principal_moments",
        assignment=A,
        reference="course.rigid_body:principal_moments",
        form=Tuple((Vector(3, rtol=1e-8, atol=1e-10, names=("I1", "I2", "I3")), Axes(atol=1e-6)),
                   names=("moments (ascending)", "axes (columns)")),
        points=2,
        description="principal moments (ascending) and principal axes (columns) of an inertia matrix",
        sample=_inertia_args,
        n_sampled=15,
        edge=[
            ((np.diag([3.0, 1.0, 2.5]),), "already diagonal, but not in ascending order"),
            (_tilted(_box_inertia(6.0, 0.4, 0.3, 0.1), [30.0, 50.0, -20.0]),
             "a 6 kg brick 0.4 x 0.3 x 0.1 m, in a turned frame"),
            ((np.array([[2.0, -0.5, 0.0], [-0.5, 2.0, 0.0], [0.0, 0.0, 1.0]]),),
             "one product of inertia: principal axes at 45 degrees in the xy-plane"),
        ],
    ),
    rhs_exercise(
        function="euler_rhs",
        assignment=A,
        reference="course.rigid_body:euler_rhs",
        model=RIGID_BODY,
        param_keys=("I1", "I2", "I3"),
        points=2,
        description="torque-free Euler equations: derivative of the body rates [w1, w2, w3]",
        n_sampled=25,
        edge=[
            (0.0, [0.0, 0.0, 2.0], {"I1": 1.0, "I2": 1.5, "I3": 2.0}, "steady spin about a principal axis"),
            (0.0, [0.01, 3.0, 0.01], {"I1": 1.0, "I2": 1.5, "I3": 2.0},
             "spin about the intermediate axis, slightly disturbed"),
            (1.0, [0.5, -0.4, 6.0], {"I1": 0.8, "I2": 0.8, "I3": 1.4}, "a symmetric body (I1 = I2)"),
            (0.0, [1.0, 2.0, -1.5], {"I1": 1.0, "I2": 2.0, "I3": 3.0}, "a flat plate (I3 = I1 + I2)"),
        ],
        t_end=2.0,
    ),
    rhs_exercise(
        function="top_rhs",
        assignment=A,
        reference="course.heavy_top:top_rhs",
        model=HEAVY_TOP,
        points=5,
        description="heavy symmetric top: derivative of [phi, theta, psi, w1, w2, w3] (axis-following frame)",
        sample=_top_sample,
        n_sampled=25,
        edge=[
            (0.0, GYROSCOPE_Z0, GUIDE_TOP, "the guide's gyroscope at its start"),
            (0.0, _state(0.0, D(60.0), 0.0, 0.0, 0.0, 0.0), GUIDE_TOP, "not spinning: it starts to fall over"),
            (0.0, _steady_start(D(45.0), 60.0, GUIDE_TOP), GUIDE_TOP, "slow steady precession at 45 degrees"),
            (0.0, _state(1.0, D(120.0), 0.5, 1.5, -2.0, 40.0), GUIDE_TOP, "below the horizontal, nodding"),
            (0.0, _state(0.0, D(30.0), 0.0, 2.0, 0.5, 20.0), {**GUIDE_TOP, "m": 0.0},
             "no gravity: a free symmetric body"),
        ],
        t_end=1.5,
        n_eval=61,
    ),
    function_exercise(
        function="top_initial_state",
        assignment=A,
        reference="course.heavy_top:top_initial_state",
        form=Vector(6, rtol=1e-9, atol=1e-12, names=("phi", "theta", "psi", "w1", "w2", "w3")),
        points=1,
        description="state [phi, theta, psi, w1, w2, w3] for top_rhs from Euler angles and rates",
        sample=_top_initial_args,
        edge=[
            ((0.0, D(30.0), 0.0, 3.0, 0.0, 100.0), "the guide's gyroscope"),
            ((0.0, D(90.0), 0.0, 1.0, 0.0, 50.0), "axis horizontal: no precession along the axis"),
            ((0.5, D(20.0), 1.0, 0.0, 0.7, 30.0), "released with a nod and no precession"),
        ],
    ),
    function_exercise(
        function="top_invariants",
        assignment=A,
        reference="course.heavy_top:top_invariants",
        form=Vector(3, rtol=1e-9, atol=1e-10, names=("energy", "H_vertical", "H_axis")),
        points=3,
        description="[energy, angular momentum about the vertical, about the symmetry axis] of the top",
        sample=_invariant_args,
        edge=[
            ((GYROSCOPE_Z0, GUIDE_TOP), "the guide's gyroscope"),
            ((_state(0.0, D(90.0), 0.0, 0.0, 0.0, 0.0), GUIDE_TOP), "at rest, axis horizontal: all zero"),
            ((np.array([0.0, PI, 0.0, 0.0, 0.0, 5.0]), GUIDE_TOP),
             "hanging straight down, spinning: H_vertical = -I3 w3"),
            ((_state(0.3, D(40.0), 0.0, 0.0, 0.0, 0.0), GUIDE_TOP), "at rest, tilted: only potential energy"),
        ],
    ),
]

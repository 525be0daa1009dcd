"""Exercises of 02-rotations: single-axis frame rotations, the 3-1-3 and 3-2-1 matrices, Euler-angle rates."""

from __future__ import annotations

import math

import numpy as np

from course.euler_rates import ATTITUDE313
from course.rotations import R313
from dyncourse.forms import Matrix, Vector

from .builders import function_exercise, rhs_exercise

A = "02-rotations"
PI = math.pi
D = math.radians
MATRIX = Matrix((3, 3), rtol=1e-9, atol=1e-12)


def _angle_args(rng):
    # More than a full turn either way: sin and cos of every sign, and angles outside (-pi, pi].
    return (float(rng.uniform(-2.0 * PI, 2.0 * PI)),)


def _r313_args(rng):
    return (float(rng.uniform(-PI, PI)), float(rng.uniform(0.0, PI)), float(rng.uniform(-PI, PI)))


def _r321_args(rng):
    return (float(rng.uniform(-PI, PI)), float(rng.uniform(-PI / 2, PI / 2)), float(rng.uniform(-PI, PI)))


def _omega(rng):
    return np.asarray(rng.normal(0.0, 1.5, 3), dtype=float)


def _rates313_args(rng):
    # Either side of the nutation range, never closer than ~0.15 rad to gimbal lock (sin(theta) = 0).
    angles = np.array([rng.uniform(-PI, PI), rng.uniform(0.15, PI - 0.15), rng.uniform(-PI, PI)])
    return (angles, _omega(rng))


def _rates321_args(rng):
    angles = np.array([rng.uniform(-PI, PI), rng.uniform(-PI / 2 + 0.15, PI / 2 - 0.15), rng.uniform(-PI, PI)])
    return (angles, _omega(rng))


def _attitude_sample(rng):
    """A start and constant body rates whose whole motion stays clear of gimbal lock.

    With constant body rates the body turns at a constant rate about an axis fixed in space (the
    inertial direction of omega), so the body's 3-axis sweeps a cone about it: if omega makes the angle
    ``alpha`` with ``n3`` and ``beta`` with ``b3``, theta stays between ``|alpha - beta|`` and
    ``alpha + beta`` (or ``2 pi - alpha - beta``).  Draws from the model until that band keeps
    ``sin(theta) >= sin(0.2)`` for all time, so a trajectory case never meets the singularity.
    """
    while True:
        z, p = ATTITUDE313.sample(rng)
        w = np.array([p["w1"], p["w2"], p["w3"]])
        norm = float(np.linalg.norm(w))
        if norm < 0.3:
            continue
        w_inertial = R313(*z).T @ w
        alpha = math.acos(float(np.clip(w_inertial[2] / norm, -1.0, 1.0)))
        beta = math.acos(float(np.clip(w[2] / norm, -1.0, 1.0)))
        low, high = abs(alpha - beta), min(alpha + beta, 2.0 * PI - alpha - beta)
        if low >= 0.2 and high <= PI - 0.2:
            return z, p


def _edge(angles, omega, label):
    return ((np.array(angles, dtype=float), np.array(omega, dtype=float)), label)


EXERCISES = [
    function_exercise(
        function="rot1",
        assignment=A,
        reference="course.rotations:rot1",
        form=MATRIX,
        points=1,
        description="frame rotation about axis 1 (x): new components = matrix @ old components",
        sample=_angle_args,
        n_sampled=12,
        edge=[
            ((0.0,), "no turn: the identity"),
            ((PI / 2,), "a quarter turn: y' is the old z"),
            ((-D(30.0),), "a negative angle"),
        ],
    ),
    function_exercise(
        function="rot2",
        assignment=A,
        reference="course.rotations:rot2",
        form=MATRIX,
        points=1,
        description="frame rotation about axis 2 (y): new components = matrix @ old components",
        sample=_angle_args,
        n_sampled=12,
        edge=[
            ((0.0,), "no turn: the identity"),
            ((PI / 2,), "a quarter turn: z' is the old x"),
            ((D(135.0),), "more than a right angle"),
        ],
    ),
    function_exercise(
        function="rot3",
        assignment=A,
        reference="course.rotations:rot3",
        form=MATRIX,
        points=1,
        description="frame rotation about axis 3 (z): new components = matrix @ old components",
        sample=_angle_args,
        n_sampled=12,
        edge=[
            ((0.0,), "no turn: the identity"),
            ((PI / 2,), "a quarter turn: x' is the old y"),
            ((PI,), "a half turn"),
        ],
    ),
    function_exercise(
        function="R313",
        assignment=A,
        reference="course.rotations:R313",
        form=MATRIX,
        points=2,
        description="3-1-3 Euler-angle matrix rot3(psi) @ rot1(theta) @ rot3(phi), inertial to body",
        sample=_r313_args,
        edge=[
            ((0.0, 0.0, 0.0), "all angles zero: the identity"),
            ((D(40.0), 0.0, D(25.0)), "gimbal lock (theta = 0): the same as rot3(phi + psi)"),
            ((D(30.0), D(90.0), 0.0), "the symmetry axis horizontal"),
            ((D(-120.0), D(150.0), D(70.0)), "upside down, nearly"),
        ],
    ),
    function_exercise(
        function="R321",
        assignment=A,
        reference="course.rotations:R321",
        form=MATRIX,
        points=2,
        description="3-2-1 (yaw, pitch, roll) matrix rot1(phi) @ rot2(theta) @ rot3(psi), inertial to body",
        sample=_r321_args,
        edge=[
            ((0.0, 0.0, 0.0), "level, heading along x: the identity"),
            ((D(90.0), 0.0, 0.0), "yaw only: heading along y"),
            ((D(20.0), D(90.0), D(35.0)), "nose straight up (gimbal lock): only psi - phi matters"),
            ((D(-60.0), D(-15.0), D(170.0)), "descending, rolled nearly inverted"),
        ],
    ),
    function_exercise(
        function="euler313_rates",
        assignment=A,
        reference="course.euler_rates:euler313_rates",
        form=Vector(3, rtol=1e-8, atol=1e-10, names=("phidot", "thetadot", "psidot")),
        points=2,
        description="3-1-3 Euler-angle rates [phidot, thetadot, psidot] from the body angular velocity",
        sample=_rates313_args,
        n_sampled=25,
        edge=[
            _edge([0.3, D(90.0), 0.0], [0.0, 0.0, 2.0], "spin about body axis 3 only: psidot = w3"),
            _edge([0.0, D(90.0), 0.0], [1.0, 0.5, 0.0], "axis horizontal: no cot(theta) term in psidot"),
            _edge([1.0, 0.05, -0.7], [0.2, -0.1, 0.5], "close to gimbal lock: large phidot and psidot"),
            _edge([-2.0, D(160.0), 2.5], [-0.4, 0.9, 1.2], "nearly upside down: cot(theta) < 0"),
        ],
    ),
    function_exercise(
        function="euler321_rates",
        assignment=A,
        reference="course.euler_rates:euler321_rates",
        form=Vector(3, rtol=1e-8, atol=1e-10, names=("psidot", "thetadot", "phidot")),
        points=3,
        description="3-2-1 rates [psidot, thetadot, phidot] from the body angular velocity",
        sample=_rates321_args,
        n_sampled=25,
        edge=[
            _edge([0.4, 0.0, 0.0], [0.1, 0.2, 0.3], "level flight: the rates are [w3, w2, w1]"),
            _edge([0.0, 0.0, D(30.0)], [0.0, 0.0, 0.5], "banked 30 degrees, yawing in body axes"),
            _edge([1.2, D(80.0), -0.3], [0.3, -0.2, 0.4], "steep climb, close to gimbal lock"),
            _edge([-2.0, D(-45.0), D(120.0)], [-0.5, 0.8, -1.1], "diving, rolled past 90 degrees"),
        ],
    ),
    rhs_exercise(
        function="attitude313_rhs",
        assignment=A,
        reference="course.euler_rates:attitude313_rhs",
        model=ATTITUDE313,
        param_keys=("w1", "w2", "w3"),
        points=2,
        description="3-1-3 angle rates of a body turning at constant body rates [w1, w2, w3]",
        sample=_attitude_sample,
        n_sampled=20,
        edge=[
            (0.0, [0.0, D(30.0), 0.0], {"w1": 0.0, "w2": 0.0, "w3": 1.0}, "pure spin about body axis 3"),
            (0.0, [0.5, D(60.0), 1.0], {"w1": 0.3, "w2": -0.2, "w3": 1.0}, "the course's default rates"),
            (3.0, [-1.0, D(120.0), -2.0], {"w1": 0.0, "w2": 0.8, "w3": 0.0}, "turning about body axis 2"),
        ],
        t_end=2.0,
    ),
]

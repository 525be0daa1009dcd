"""Exercises of 04-rotating-frames: absolute velocity and acceleration, the rotating table, the hoop, the propeller."""

from __future__ import annotations

import math

import numpy as np

from course.hoop import HOOP
from dyncourse.forms import Vector

from .builders import function_exercise, rhs_exercise

A = "04-rotating-frames"
XYZ = ("x", "y", "z")
HOOP_GUIDE = {"g": 9.81, "R": 0.5, "Omega": 6.0}


def _vec(rng, scale):
    return np.asarray(rng.normal(0.0, scale, 3), dtype=float)


def _velocity_args(rng):
    return (_vec(rng, 3.0), _vec(rng, 2.0), _vec(rng, 1.5), _vec(rng, 2.0))


def _acceleration_args(rng):
    return (_vec(rng, 3.0), _vec(rng, 2.0), _vec(rng, 1.0), _vec(rng, 1.5), _vec(rng, 2.0), _vec(rng, 2.0))


def _table_args(rng):
    return (float(rng.uniform(0.1, 5.0)), float(rng.uniform(0.2, 3.0)), float(rng.uniform(-4.0, 4.0)),
            float(rng.uniform(-3.0, 3.0)))


def _propeller_args(rng):
    # A plane flying and turning slowly; a propeller spinning fast about its own axis u, the tip on a
    # blade at right angles to u.  (The function itself holds for any vectors.)
    v_O = _vec(rng, 40.0)
    omega_plane = _vec(rng, 0.3)
    r_hub = _vec(rng, 2.0)
    u = _vec(rng, 1.0)
    u /= np.linalg.norm(u)
    omega_prop = u * rng.uniform(80.0, 260.0) * rng.choice([-1.0, 1.0])
    blade = np.cross(u, _vec(rng, 1.0))
    r_tip = blade / np.linalg.norm(blade) * rng.uniform(0.5, 1.5)
    return (v_O, omega_plane, r_hub, omega_prop, r_tip)


def _angular_acceleration_args(rng):
    # The fuselage turning and changing its turn; the propeller at a fast, changing rate about its axis u.
    u = _vec(rng, 1.0)
    u /= np.linalg.norm(u)
    spin, spin_up = rng.uniform(80.0, 260.0) * rng.choice([-1.0, 1.0]), rng.uniform(-30.0, 30.0)
    return (_vec(rng, 0.2), _vec(rng, 0.3), u * spin, u * spin_up)


def _tip_acceleration_args(rng):
    v_O, omega_plane, r_hub, omega_prop, r_tip = _propeller_args(rng)
    u = omega_prop / np.linalg.norm(omega_prop)
    return (_vec(rng, 5.0), omega_plane, _vec(rng, 0.2), r_hub, omega_prop, u * rng.uniform(-30.0, 30.0), r_tip)


def _a(*xs):
    return np.array(xs, dtype=float)


ZERO = _a(0, 0, 0)

EXERCISES = [
    function_exercise(
        function="absolute_velocity",
        assignment=A,
        reference="course.rotating_frames:absolute_velocity",
        form=Vector(3, rtol=1e-8, atol=1e-10, names=XYZ),
        points=2,
        description="inertial velocity of a point given in a moving, rotating frame",
        sample=_velocity_args,
        edge=[
            ((ZERO, _a(0, 0, 2), _a(1.5, 0, 0), ZERO), "a point painted on a turntable"),
            ((_a(3, -1, 0), ZERO, _a(1, 2, 3), _a(0, 0.5, 0)), "a frame that only translates"),
            ((ZERO, _a(0, 0, 2), _a(1.5, 0, 0), _a(0, -3, 0)),
             "walking against the turntable: at rest in the inertial frame"),
            ((_a(10, 0, 0), _a(0.3, -0.2, 1.0), _a(0, 0, 0), _a(0, 1, 0)), "a point at the frame's origin"),
        ],
    ),
    function_exercise(
        function="absolute_acceleration",
        assignment=A,
        reference="course.rotating_frames:absolute_acceleration",
        form=Vector(3, rtol=1e-8, atol=1e-10, names=XYZ),
        points=3,
        description="inertial acceleration of a point given in a rotating frame (Euler, centripetal, Coriolis)",
        sample=_acceleration_args,
        n_sampled=25,
        edge=[
            ((ZERO, _a(0, 0, 2), ZERO, _a(0.5, 0, 0), _a(0, 0.3, 0), ZERO),
             "the guide's rotating table: a mass on a track, steady speed"),
            ((ZERO, _a(0, 0, 1.5), ZERO, _a(1, 0, 0), _a(0.4, 0, 0), ZERO),
             "sliding out along a spinning rod: the Coriolis part"),
            ((ZERO, _a(0, 0, 1), _a(0, 0, 0.5), _a(2, 0, 0), ZERO, ZERO),
             "a turntable speeding up: the Euler part"),
            ((_a(0, 0, -9.81), ZERO, ZERO, _a(1, 1, 1), _a(1, 0, 0), _a(0, 2, 0)),
             "a falling frame that does not turn"),
        ],
    ),
    function_exercise(
        function="rotating_table_reaction",
        assignment=A,
        reference="course.rotating_frames:rotating_table_reaction",
        form=Vector(3, rtol=1e-8, atol=1e-10, names=("radial", "tangential", "vertical")),
        points=2,
        description="force the track exerts on a mass running round a turning table (guide 6.3)",
        sample=_table_args,
        edge=[
            ((0.2, 0.5, 2.0, 0.0), "riding at rest on the table: the table's centripetal part only"),
            ((0.2, 0.5, 0.0, 0.3), "a table at rest: m v^2 / r only"),
            ((0.2, 0.5, 2.0, -1.0), "running backwards at v = -Omega r: at rest in the ground frame"),
            ((1.0, 1.0, -1.5, 0.5), "a table turning clockwise"),
        ],
    ),
    rhs_exercise(
        function="hoop_rhs",
        assignment=A,
        reference="course.hoop:hoop_rhs",
        model=HOOP,
        points=3,
        description="derivative of [theta, thetadot] for a bead on a hoop spinning about its vertical diameter",
        n_sampled=25,
        edge=[
            (0.0, [0.0, 0.0], HOOP_GUIDE, "at rest at the bottom"),
            (0.0, [math.acos(9.81 / (0.5 * 36.0)), 0.0], HOOP_GUIDE, "at the off-axis equilibrium"),
            (0.0, [math.radians(40), 1.0], {"g": 9.81, "R": 0.5, "Omega": math.sqrt(9.81 / 0.5)},
             "spinning at the critical speed sqrt(g/R)"),
            (0.0, [1.2, -0.5], {"g": 9.81, "R": 0.5, "Omega": 0.0}, "a hoop at rest: a pendulum"),
            (0.0, [math.pi - 0.2, 0.0], HOOP_GUIDE, "near the top"),
        ],
        t_end=2.0,
    ),
    function_exercise(
        function="propeller_tip_velocity",
        assignment=A,
        reference="course.rotating_frames:propeller_tip_velocity",
        form=Vector(3, rtol=1e-8, atol=1e-9, names=XYZ),
        points=2,
        description="inertial velocity of a propeller tip (guide 6.4, with first derivatives)",
        sample=_propeller_args,
        edge=[
            ((_a(60, 0, 0), ZERO, _a(3, 0, 0), _a(250, 0, 0), _a(0, 1, 0)),
             "level flight: the tip's circle plus the plane's speed"),
            ((_a(60, 0, 0), _a(0, 0, 0.2), _a(3, 0, 0), _a(250, 0, 0), _a(0, 0, 1)),
             "a level turn: the plane's rate adds to the propeller's"),
            ((ZERO, _a(0, 0.5, 0), _a(2, 0, 0), ZERO, _a(0, 0, 1)),
             "a stopped propeller on a pitching plane"),
        ],
    ),
    function_exercise(
        function="absolute_angular_acceleration",
        assignment=A,
        reference="course.rotating_frames:absolute_angular_acceleration",
        form=Vector(3, rtol=1e-8, atol=1e-9, names=XYZ),
        points=2,
        description="angular acceleration of a propeller turning relative to a turning fuselage (guide 2.6)",
        sample=_angular_acceleration_args,
        edge=[
            ((ZERO, ZERO, _a(250, 0, 0), _a(20, 0, 0)), "a plane that does not turn: the spin-up only"),
            ((ZERO, _a(0, 0, 0.2), _a(250, 0, 0), ZERO),
             "a steady level turn at a steady spin: the axis is carried round, omega_plane x omega_rel"),
            ((_a(0, 0.1, 0), _a(0, 0, 0.2), ZERO, ZERO), "a stopped propeller: the plane's own alpha"),
            ((ZERO, _a(0, 0, 0.3), _a(0, 0, 50), _a(0, 0, 5)), "spin axis along the turn axis: no cross term"),
        ],
    ),
    function_exercise(
        function="propeller_tip_acceleration",
        assignment=A,
        reference="course.rotating_frames:propeller_tip_acceleration",
        form=Vector(3, rtol=1e-8, atol=1e-8, names=XYZ),
        points=4,
        description="inertial acceleration of a propeller tip: a chain of two rotating frames, derived",
        sample=_tip_acceleration_args,
        n_sampled=25,
        edge=[
            ((ZERO, ZERO, ZERO, _a(3, 0, 0), _a(250, 0, 0), ZERO, _a(0, 1, 0)),
             "straight, level, steady flight: the tip's centripetal acceleration only"),
            ((ZERO, _a(0, 0, 0.2), ZERO, _a(3, 0, 0), _a(250, 0, 0), ZERO, _a(0, 0, 1)),
             "a steady level turn: the hub circles and the propeller axis is carried round"),
            ((ZERO, ZERO, ZERO, _a(3, 0, 0), _a(100, 0, 0), _a(40, 0, 0), _a(0, 1, 0)),
             "spinning up on a plane that does not turn: the tangential part alpha x r_tip"),
            ((_a(0, 0, -9.81), _a(0, 0.5, 0), _a(0, 0.2, 0), _a(2, 0, 0), ZERO, ZERO, _a(0, 0, 1)),
             "a stopped propeller on a pitching, falling plane: a point of the fuselage"),
        ],
    ),
]

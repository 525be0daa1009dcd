"""Exercises of 01-coordinates: cylindrical and spherical accelerations, the bowl, path coordinates."""

from __future__ import annotations

import math

from course.bowl import BOWL
from dyncourse.forms import Real, Vector

from .builders import function_exercise, rhs_exercise

A = "01-coordinates"
BOWL_GUIDE = {"g": 9.81, "R": 0.5}


def _cylindrical_args(rng):
    # r >= 0 (distance from the axis); every rate of either sign so each term shows.
    return (float(rng.uniform(0.1, 3.0)), *(float(x) for x in rng.normal(0.0, 2.0, 5)))


def _spherical_args(rng):
    rho = float(rng.uniform(0.1, 3.0))
    rhodot, rhoddot = (float(x) for x in rng.normal(0.0, 2.0, 2))
    # The polar angle over its whole range [0, pi], kept a little off the poles so that sin and cos
    # both matter (an elevation-for-polar-angle swap shows everywhere but at phi = pi/4).
    phi = float(rng.uniform(0.15, math.pi - 0.15))
    phidot, phiddot, thetadot, thetaddot = (float(x) for x in rng.normal(0.0, 2.0, 4))
    return (rho, rhodot, rhoddot, phi, phidot, phiddot, thetadot, thetaddot)


def _curvature_args(rng):
    # y'' of either sign and never zero (a straight stretch has an infinite radius).
    return (float(rng.normal(0.0, 1.5)), float(rng.choice([-1.0, 1.0]) * rng.uniform(0.05, 5.0)))


def _intrinsic_args(rng):
    return (float(rng.normal(0.0, 5.0)), float(rng.normal(0.0, 2.0)), float(rng.uniform(0.2, 50.0)))


def _bowl_circle(phi, p):
    """A horizontal circular orbit at angle phi: thetadot^2 = g / (R cos(phi)), no phi motion."""
    return [phi, 0.4, 0.0, math.sqrt(p["g"] / (p["R"] * math.cos(phi)))]


EXERCISES = [
    function_exercise(
        function="cylindrical_acceleration",
        assignment=A,
        reference="course.coordinates:cylindrical_acceleration",
        form=Vector(3, rtol=1e-8, atol=1e-10, names=("a_r", "a_theta", "a_z")),
        points=1,
        description="acceleration [a_r, a_theta, a_z] in cylindrical components",
        sample=_cylindrical_args,
        edge=[
            ((2.0, 0.0, 0.0, 3.0, 0.0, 0.0), "uniform circular motion: a_r = -r thetadot^2 only"),
            ((1.0, 0.5, 0.0, 2.0, 0.0, 0.0), "a bead sliding out along a spinning rod: the Coriolis part"),
            ((1.5, 0.0, 0.0, 2.0, 0.0, 0.3), "a helix climbing faster and faster: a_z = zddot"),
            ((0.0, 1.0, 0.0, 1.5, 0.0, 0.0), "passing through the axis (r = 0)"),
        ],
    ),
    function_exercise(
        function="spherical_acceleration",
        assignment=A,
        reference="course.coordinates:spherical_acceleration",
        form=Vector(3, rtol=1e-8, atol=1e-10, names=("a_rho", "a_phi", "a_theta")),
        points=3,
        description="acceleration [a_rho, a_phi, a_theta] in spherical components (phi polar from +z)",
        sample=_spherical_args,
        n_sampled=25,
        edge=[
            ((1.0, 0.0, 0.0, math.pi / 2, 0.0, 0.0, 2.0, 0.0), "round the equator at a constant rate"),
            ((1.0, 0.0, 0.0, math.pi / 3, 0.0, 0.0, 2.0, 0.0),
             "round a circle of latitude: a_phi is not zero"),
            ((2.0, 0.0, 0.0, 0.8, 1.5, 0.0, 0.0, 0.0), "along a meridian at a constant rate"),
            ((1.2, 0.7, 0.0, 1.0, -0.5, 0.0, 1.3, 0.0), "moving out while turning both ways"),
        ],
    ),
    rhs_exercise(
        function="bowl_rhs",
        assignment=A,
        reference="course.bowl:bowl_rhs",
        model=BOWL,
        param_keys=("g", "R"),
        points=4,
        description="derivative of [phi, theta, phidot, thetadot] for a particle sliding in a spherical bowl",
        n_sampled=25,
        edge=[
            (0.0, _bowl_circle(math.pi / 3, BOWL_GUIDE), BOWL_GUIDE, "a steady horizontal circle at 60 degrees"),
            (0.0, [0.5, 0.0, 0.0, 0.0], BOWL_GUIDE, "released from rest: a plane swing"),
            (1.0, [math.pi / 2, 1.0, -0.5, 2.0], BOWL_GUIDE, "at the level of the rim (the equator)"),
            (0.0, [0.3, -2.0, 1.0, -4.0], {"g": 1.62, "R": 2.0}, "a wide bowl on the Moon"),
        ],
        t_end=2.0,
    ),
    function_exercise(
        function="radius_of_curvature",
        assignment=A,
        reference="course.coordinates:radius_of_curvature",
        form=Real(rtol=1e-8, atol=1e-12),
        points=2,
        description="radius of curvature of a plane path y(x) from y' and y''",
        sample=_curvature_args,
        edge=[
            ((0.0, 2.0), "the vertex of y = x^2: radius 1/2"),
            ((-0.75, -1.0 / 0.8**3), "the unit circle y = sqrt(1 - x^2) at x = 0.6: radius 1"),
            ((3.0, 0.5), "a steep stretch: the slope factor matters"),
            ((1.0, -0.1), "bending down gently: the radius is still positive"),
        ],
    ),
    function_exercise(
        function="intrinsic_acceleration",
        assignment=A,
        reference="course.coordinates:intrinsic_acceleration",
        form=Vector(2, rtol=1e-8, atol=1e-10, names=("a_t", "a_n")),
        points=2,
        description="acceleration [a_t, a_n] in path (intrinsic) components",
        sample=_intrinsic_args,
        edge=[
            ((20.0, 0.0, 40.0), "over a crest of radius 40 m at 20 m/s, steady speed"),
            ((-3.0, 1.0, 2.0), "moving backwards along the path: a_n still points to the centre"),
            ((5.0, -2.0, math.inf), "braking on a straight stretch (infinite radius)"),
            ((0.0, 1.5, 1.0), "starting from rest on a curve: no normal part"),
        ],
    ),
]


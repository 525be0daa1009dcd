"""The course's physical systems as states and parameters, without their equations of motion.

Each :class:`~dyncourse.model.System` here carries the guide's parameter values with units and slider
ranges.  The widgets read them; the instructor's reference models are built from the same objects
(``PENDULUM.model(rhs=..., ...)``), so a value changed here changes both and the two cannot drift.
No right-hand side lives here: those are the chapters' exercises.
"""

from __future__ import annotations

from .model import Parameter, State, System

__all__ = ["DOUBLE_PENDULUM", "HEAVY_TOP", "HOOP", "MCK", "PENDULUM", "PROJECTILE"]

PENDULUM = System(
    name="pendulum",
    states=(
        State("theta", "rad", "angle of the string from the downward vertical"),
        State("thetadot", "rad/s", "angular rate"),
    ),
    parameters=(
        Parameter("g", 9.81, "m/s^2", 1.0, 25.0, "gravitational acceleration"),
        Parameter("l", 1.0, "m", 0.1, 5.0, "string length"),
        Parameter("m", 0.3, "kg", 0.01, 10.0, "bob mass (enters the tension and energy, not the motion)"),
    ),
)
"""Simple pendulum: g = 9.81 m/s^2, l = 1 m, m = 0.3 kg."""

DOUBLE_PENDULUM = System(
    name="double_pendulum",
    states=(
        State("theta1", "rad", "angle of the first rod from the downward vertical"),
        State("theta2", "rad", "angle of the second rod from the downward vertical"),
        State("omega1", "rad/s", "angular rate of the first rod"),
        State("omega2", "rad/s", "angular rate of the second rod"),
    ),
    parameters=(
        Parameter("m1", 1.0, "kg", 0.1, 5.0, "mass of the first bob"),
        Parameter("m2", 1.0, "kg", 0.1, 5.0, "mass of the second bob"),
        Parameter("l1", 1.0, "m", 0.2, 2.0, "length of the first rod"),
        Parameter("l2", 1.0, "m", 0.2, 2.0, "length of the second rod (from the first bob)"),
        Parameter("g", 9.81, "m/s^2", 1.0, 25.0, "gravitational acceleration"),
    ),
)
"""Double pendulum: two 1 kg bobs on 1 m rods."""

PROJECTILE = System(
    name="projectile",
    states=(
        State("x", "m", "horizontal position"),
        State("y", "m", "height above the ground"),
        State("vx", "m/s", "horizontal velocity"),
        State("vy", "m/s", "vertical velocity (up positive)"),
    ),
    parameters=(
        Parameter("m", 0.145, "kg", 0.01, 10.0, "mass of the ball"),
        Parameter("g", 9.81, "m/s^2", 1.0, 20.0, "gravitational acceleration (acts along -y)"),
        Parameter("rho", 1.3, "kg/m^3", 0.0, 2.0, "air density"),
        Parameter("Cd", 0.3, "", 0.0, 1.5, "drag coefficient"),
        Parameter("A", 4.2e-3, "m^2", 1e-4, 0.1, "frontal cross-section of the ball"),
    ),
)
"""Baseball with quadratic drag: m = 0.145 kg, rho = 1.3 kg/m^3, Cd = 0.3, A = 4.2e-3 m^2."""

HOOP = System(
    name="hoop",
    states=(
        State("theta", "rad", "angle of the bead from the bottom of the hoop"),
        State("thetadot", "rad/s", "rate of theta"),
    ),
    parameters=(
        Parameter("g", 9.81, "m/s^2", 1.0, 20.0, "gravitational acceleration"),
        Parameter("R", 0.5, "m", 0.1, 2.0, "radius of the hoop"),
        Parameter("Omega", 6.0, "rad/s", 0.0, 20.0, "spin rate of the hoop about its vertical diameter"),
    ),
)
"""Bead on a hoop spinning about its vertical diameter: R = 0.5 m, Omega = 6 rad/s."""

HEAVY_TOP = System(
    name="heavy_top",
    states=(
        State("phi", "rad", "precession angle about the upward vertical"),
        State("theta", "rad", "tilt of the symmetry axis from the upward vertical (singular at 0, pi)"),
        State("psi", "rad", "spin angle about the symmetry axis"),
        State("w1", "rad/s", "angular velocity along the line of nodes (= thetadot)"),
        State("w2", "rad/s", "angular velocity along e3 x e1 (= phidot sin(theta))"),
        State("w3", "rad/s", "angular velocity about the symmetry axis (= phidot cos(theta) + psidot)"),
    ),
    parameters=(
        Parameter("I1", 2.5, "kg m^2", 0.5, 5.0, "transverse moment of inertia about the pivot"),
        Parameter("I3", 1.0, "kg m^2", 0.1, 5.0, "moment of inertia about the symmetry axis"),
        Parameter("m", 8.0, "kg", 0.0, 20.0, "mass of the top"),
        Parameter("g", 9.81, "m/s^2", 0.0, 20.0, "gravitational acceleration"),
        Parameter("l", 0.5, "m", 0.0, 1.0, "distance from the pivot up the axis to the centre of mass"),
    ),
)
"""Heavy symmetric top: I1 = 2.5, I3 = 1 kg m^2, m = 8 kg, l = 0.5 m."""

MCK = System(
    name="mass-spring-damper",
    states=(
        State("x", "m", "displacement from equilibrium"),
        State("v", "m/s", "velocity"),
    ),
    parameters=(
        Parameter("m", 1.0, "kg", 0.1, 10.0, "mass"),
        Parameter("c", 0.4, "N s/m", 0.0, 10.0, "viscous damping coefficient"),
        Parameter("k", 4.0, "N/m", 0.5, 100.0, "spring stiffness"),
        Parameter("F0", 1.0, "N", 0.0, 10.0, "forcing amplitude"),
        Parameter("omega", 1.5, "rad/s", 0.0, 20.0, "forcing frequency"),
    ),
)
"""Forced mass-spring-damper: m = 1 kg, c = 0.4 N s/m, k = 4 N/m, F0 = 1 N, omega = 1.5 rad/s."""

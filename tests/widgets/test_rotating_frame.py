"""The rotating-frame explorer's model: the parts of the acceleration against closed forms and finite differences.

The widget works from ``r_I = Q(t) p(t)`` (rotation matrix times the path in the turning frame) and finds the
bead's angular acceleration from Newton's law projected on the hoop's tangent; the course's reference answers
(``course.rotating_frames``, ``course.hoop``) are used here only as independent truth.
"""

from __future__ import annotations

import ast
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from course.hoop import hoop_equilibria, hoop_jacobi, hoop_rhs
from course.rotating_frames import absolute_acceleration, absolute_velocity, rotating_table_reaction
from dyncourse.simulate import simulate
from dyncourse.systems import HOOP
from dyncourse.widgets.rotating_frame_model import (
    critical_speed,
    equilibrium_curve,
    hoop_snapshot,
    table_snapshot,
)

G = 9.81


def second_derivative(f, h=1e-4):
    return (f(h) - 2 * f(0.0) + f(-h)) / h**2


@pytest.mark.parametrize(("Omega", "alpha", "r", "v", "vdot", "beta"), [
    (1.0, 0.0, 1.0, 0.5, 0.0, 0.3), (-2.0, 0.7, 0.4, 1.5, -0.3, 2.0), (0.0, 1.5, 1.2, -1.0, 0.2, -1.0),
])
def test_table_acceleration_matches_finite_differences_of_the_inertial_path(Omega, alpha, r, v, vdot, beta):
    snap = table_snapshot(Omega, r, v, beta, alpha=alpha, vdot=vdot)

    def position(t):
        # Inertial angle of the mass: the table's turn plus the mass's own run along the track.
        angle = beta + Omega * t + 0.5 * alpha * t**2 + (v * t + 0.5 * vdot * t**2) / r
        return r * np.array([math.cos(angle), math.sin(angle), 0.0])

    np.testing.assert_allclose(snap.parts.total, second_derivative(position), atol=2e-5)
    parts_sum = snap.parts.relative + snap.parts.coriolis + snap.parts.centripetal + snap.parts.euler
    np.testing.assert_allclose(parts_sum, snap.parts.total, atol=1e-12)
    expected = absolute_acceleration(np.zeros(3), [0, 0, Omega], [0, 0, alpha], snap.position,
                                     snap.velocity_rel, snap.parts.relative)
    np.testing.assert_allclose(snap.parts.total, expected, atol=1e-12)


def test_table_parts_in_radial_and_tangential_components():
    Omega, alpha, r, v, vdot = 1.5, 0.4, 0.8, 0.6, 0.25
    c = table_snapshot(Omega, r, v, 1.1, alpha=alpha, vdot=vdot).components
    assert c["relative"] == pytest.approx((-v * v / r, vdot))
    assert c["Coriolis"] == pytest.approx((-2 * Omega * v, 0.0), abs=1e-12)
    assert c["centripetal"] == pytest.approx((-Omega**2 * r, 0.0), abs=1e-12)
    assert c["Euler"] == pytest.approx((0.0, alpha * r), abs=1e-12)
    # Altogether -(v + Omega r)^2 / r radially: the mass circles at the inertial rate Omega + v/r.
    assert c["total"] == pytest.approx((-(v + Omega * r) ** 2 / r, vdot + alpha * r))


def test_table_reaction_agrees_with_the_course_and_the_guide_example():
    snap = table_snapshot(2.0, 0.5, 0.3, 0.0, m=1.2)
    np.testing.assert_allclose(snap.reaction, rotating_table_reaction(1.2, 0.5, 2.0, 0.3), atol=1e-12)
    np.testing.assert_allclose(snap.course_reaction, snap.reaction, atol=1e-12)
    assert snap.reaction[0] == pytest.approx(-1.2 * (0.3 + 2.0 * 0.5) ** 2 / 0.5)  # -4.056 N
    assert table_snapshot(2.0, 0.5, 0.3, 0.0, alpha=0.1).course_reaction is None


def test_hoop_acceleration_matches_finite_differences_and_the_hoop_pushes_normally():
    Omega, R, theta, thetadot = 6.0, 0.5, 0.9, 1.7
    snap = hoop_snapshot(Omega, theta, thetadot, R=R)
    thetaddot = hoop_rhs(0.0, [theta, thetadot], {"g": G, "R": R, "Omega": Omega})[1]
    assert snap.thetaddot == pytest.approx(thetaddot)

    def position(t):
        th = theta + thetadot * t + 0.5 * thetaddot * t**2
        return R * np.array([math.sin(th) * math.cos(Omega * t), math.sin(th) * math.sin(Omega * t),
                             -math.cos(th)])

    np.testing.assert_allclose(snap.parts.total, second_derivative(position), atol=5e-5)
    # Frictionless: the hoop's force has no component along the hoop; the Coriolis part is normal to
    # the hoop's plane, the centripetal part horizontal toward the axis, the Euler part zero.
    assert snap.hoop_force @ snap.tangent == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(snap.parts.coriolis, [0.0, 2 * Omega * R * thetadot * math.cos(theta), 0.0])
    np.testing.assert_allclose(snap.parts.centripetal, [-Omega**2 * R * math.sin(theta), 0.0, 0.0])
    np.testing.assert_allclose(snap.parts.euler, 0.0)


@pytest.mark.parametrize(("Omega", "R"), [(6.0, 0.5), (10.0, 0.2), (4.5, 1.5)])
def test_hoop_equilibrium_angle(Omega, R):
    crit = critical_speed(G, R)
    assert crit == pytest.approx(math.sqrt(G / R))
    omegas, theta_eq = equilibrium_curve(G, R, 15.0, n=301)
    above = omegas > crit
    np.testing.assert_allclose(np.cos(theta_eq[above]), G / (R * omegas[above] ** 2), rtol=1e-12)
    assert np.all(np.isnan(theta_eq[omegas < crit * (1 - 1e-12)]))
    at_crit = np.isclose(omegas, crit, rtol=1e-12)
    assert at_crit.any() and np.all(theta_eq[at_crit] == 0.0)  # the branch starts from the bottom
    snap = hoop_snapshot(Omega, 0.0, 0.0, R=R)
    off_axis = [a for a, stable in snap.equilibria if a not in (0.0, math.pi)]
    if Omega > crit:
        (a,) = off_axis
        assert math.cos(a) == pytest.approx(G / (R * Omega**2))
        assert hoop_snapshot(Omega, a, 0.0, R=R).thetaddot == pytest.approx(0.0, abs=1e-12)
        # Stable: released a little off it, the bead stays close (simulated, not assumed).
        res = simulate(hoop_rhs, (0.0, 5.0), [a + 0.02, 0.0], {"g": G, "R": R, "Omega": Omega},
                       rtol=1e-9, atol=1e-12)
        assert np.max(np.abs(res["z0"] - a)) < 0.05
        assert "above the critical speed" in snap.message
    else:
        assert off_axis == [] and "at or below the critical speed" in snap.message


def test_extremes_give_messages_not_exceptions():
    at_rest = table_snapshot(-0.5, 1.0, 0.5, 0.0)
    assert "at rest in the inertial frame" in at_rest.message
    np.testing.assert_allclose(at_rest.parts.total, 0.0, atol=1e-12)
    still = hoop_snapshot(0.0, math.pi, 0.0, R=2.0)
    assert still.thetaddot == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError, match="r"):
        table_snapshot(1.0, 0.0, 0.5, 0.0)
    with pytest.raises(ValueError, match="R"):
        hoop_snapshot(1.0, 0.5, R=-1.0)


def test_view_survives_every_slider_extreme():
    from dyncourse.widgets import rotating_frame_explorer

    w = rotating_frame_explorer()
    sliders = (w.Omega, w.alpha, w.r, w.v, w.beta, w.hoop_Omega, w.R, w.theta, w.thetadot)
    for end in ("min", "max"):
        for s in sliders:
            s.value = getattr(s, end)
        w.update()
        assert "m/s²" in w.table_readout.value and "rad/s²" in w.hoop_readout.value
    w.scene.value = "bead on hoop"
    assert w.table_box.layout.display == "none" and w.hoop_box.layout.display is None
    assert "critical speed" in w.message.text


def _random_table_states(n=200, seed=1):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield (rng.uniform(-3, 3), rng.uniform(-2, 2), rng.uniform(0.2, 1.5), rng.uniform(-2, 2),
               rng.uniform(-1, 1), rng.uniform(-math.pi, math.pi), rng.uniform(0.1, 5.0))


def test_table_matrix_product_rule_agrees_with_the_course_transport_theorem():
    for Omega, alpha, r, v, vdot, beta, m in _random_table_states():
        snap = table_snapshot(Omega, r, v, beta, alpha=alpha, vdot=vdot, m=m)
        omega, alpha_vec = [0.0, 0.0, Omega], [0.0, 0.0, alpha]
        np.testing.assert_allclose(snap.velocity, absolute_velocity(np.zeros(3), omega, snap.position,
                                                                    snap.velocity_rel), atol=1e-13)
        expected = absolute_acceleration(np.zeros(3), omega, alpha_vec, snap.position, snap.velocity_rel,
                                         snap.parts.relative)
        np.testing.assert_allclose(snap.parts.total, expected, rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(snap.parts.coriolis, 2 * np.cross(omega, snap.velocity_rel), atol=1e-13)
        np.testing.assert_allclose(snap.parts.euler, np.cross(alpha_vec, snap.position), atol=1e-13)
        # The track's force: m a, tangential m (vdot + alpha r), nothing vertical.
        np.testing.assert_allclose(snap.reaction, [m * snap.components["total"][0], m * (vdot + alpha * r), 0.0],
                                   rtol=1e-12, atol=1e-12)
        # With constant rates the guide's closed form, reached by a separate route, and the course agree.
        steady = table_snapshot(Omega, r, v, beta, m=m)
        course = rotating_table_reaction(m, r, Omega, v)
        np.testing.assert_allclose(steady.reaction, course, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(steady.course_reaction, course, rtol=1e-12, atol=1e-12)


def _random_hoop_states(n=300, seed=2):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield (rng.uniform(-15, 15), rng.uniform(-math.pi, math.pi), rng.uniform(-10, 10), rng.uniform(0.1, 2.0),
               rng.uniform(0.0, 20.0))


def test_hoop_tangent_projection_agrees_with_the_course_equation_of_motion_and_jacobi():
    for Omega, theta, thetadot, R, g in _random_hoop_states():
        p = {"g": g, "R": R, "Omega": Omega}
        snap = hoop_snapshot(Omega, theta, thetadot, R=R, g=g)
        scale = Omega**2 + g / R  # size of the terms in thetaddot
        assert snap.thetaddot == pytest.approx(hoop_rhs(0.0, [theta, thetadot], p)[1], abs=1e-13 * scale)
        assert snap.jacobi == pytest.approx(hoop_jacobi([theta, thetadot], p),
                                            abs=1e-13 * R * (R * scale + R * thetadot**2 + g))
        omega = [0.0, 0.0, Omega]
        np.testing.assert_allclose(snap.velocity, absolute_velocity(np.zeros(3), omega, snap.position,
                                                                    snap.velocity_rel), atol=1e-13)
        expected = absolute_acceleration(np.zeros(3), omega, np.zeros(3), snap.position, snap.velocity_rel,
                                         snap.parts.relative)
        np.testing.assert_allclose(snap.parts.total, expected, rtol=1e-13, atol=1e-12)
        assert snap.equilibria == hoop_equilibria(p)


@pytest.mark.parametrize(("g", "R"), [(9.81, 0.5), (1.0, 2.0), (20.0, 0.1)])
def test_hoop_equilibria_at_and_around_the_critical_speed_match_the_course(g, R):
    crit = math.sqrt(g / R)
    for Omega in (0.0, crit, np.nextafter(crit, 0.0), np.nextafter(crit, 99.0), 1.01 * crit, -2.0 * crit):
        p = {"g": g, "R": R, "Omega": float(Omega)}
        assert hoop_snapshot(float(Omega), 0.2, 0.0, R=R, g=g).equilibria == hoop_equilibria(p)


def test_hoop_defaults_come_from_the_runtime_system():
    snap = hoop_snapshot()
    assert (snap.Omega, snap.R, snap.g) == (HOOP.parameter("Omega").default, HOOP.parameter("R").default,
                                            HOOP.parameter("g").default)


def test_integrating_the_projected_newton_law_follows_the_course_trajectory():
    p = HOOP.params(Omega=7.0)
    z0 = [0.3, 2.0]

    def from_widget(t, z, p):
        return [z[1], hoop_snapshot(p["Omega"], z[0], z[1], R=p["R"], g=p["g"]).thetaddot]

    t = np.linspace(0.0, 3.0, 61)
    mine = simulate(from_widget, (0.0, 3.0), z0, p, t_eval=t, rtol=1e-10, atol=1e-12)
    ref = simulate(hoop_rhs, (0.0, 3.0), z0, p, t_eval=t, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(mine["z0"], ref["z0"], atol=1e-7)
    np.testing.assert_allclose(mine["z1"], ref["z1"], atol=1e-6)
    # The widget's inline Jacobi integral is conserved along the motion (energy is not: the motor works).
    snaps = [hoop_snapshot(p["Omega"], a, b, R=p["R"], g=p["g"]) for a, b in zip(mine["z0"], mine["z1"], strict=True)]
    assert np.ptp([s.jacobi for s in snaps]) < 1e-8
    energy = [0.5 * float(s.velocity @ s.velocity) + p["g"] * float(s.position[2]) for s in snaps]
    assert np.ptp(energy) > 0.1


WIDGET_FILES = ("rotating_frame_model.py", "rotating_frame.py")


@pytest.mark.parametrize("name", WIDGET_FILES)
def test_widget_source_imports_no_instructor_code(name):
    import dyncourse.widgets

    tree = ast.parse((Path(dyncourse.widgets.__file__).parent / name).read_text())
    imported = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            imported |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            imported.add(node.module.split(".")[0])
    assert imported.isdisjoint({"course", "autograder"}), imported


def test_importing_the_widget_loads_no_instructor_code():
    code = ("import sys, dyncourse.widgets.rotating_frame; "
            "bad = sorted(m for m in sys.modules if m.split('.')[0] in ('course', 'autograder')); "
            "assert not bad, bad")
    subprocess.run([sys.executable, "-c", code], check=True, cwd="/", timeout=120)

"""The rotating-frame explorer's model: the parts of the acceleration against closed forms and finite differences."""

from __future__ import annotations

import math

import numpy as np
import pytest

from course.hoop import hoop_rhs
from course.rotating_frames import absolute_acceleration, rotating_table_reaction
from dyncourse.simulate import simulate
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

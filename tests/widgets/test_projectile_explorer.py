"""The projectile explorer's model: ranges against the course and closed forms, the energy account."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

from course.projectile import PROJECTILE, projectile_range
from dyncourse.widgets.projectile_model import fly, projectile_scene, vacuum_range

BALL = PROJECTILE.defaults()  # the guide's baseball: m 0.145 kg, Cd 0.3, rho 1.3 kg/m^3, A 4.2e-3 m^2
ANGLE = math.radians(35.0)


@pytest.mark.parametrize(("v0", "angle_deg", "y0"), [(45.0, 35.0, 1.0), (20.0, 60.0, 0.0), (70.0, 10.0, 30.0)])
def test_drag_range_matches_the_course_projectile_range(v0, angle_deg, y0):
    scene = projectile_scene(v0, math.radians(angle_deg), y0)
    assert scene.drag.range == pytest.approx(projectile_range(v0, math.radians(angle_deg), y0, BALL), rel=1e-7)
    assert scene.drag.y[-1] == pytest.approx(0.0, abs=1e-9)


def test_vacuum_flight_is_the_parabola():
    flight = fly(45.0, ANGLE, 1.0, BALL, drag=False)
    vx, vy = 45.0 * math.cos(ANGLE), 45.0 * math.sin(ANGLE)
    np.testing.assert_allclose(flight.x, vx * flight.t, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(flight.y, 1.0 + vy * flight.t - 0.5 * 9.81 * flight.t**2, atol=1e-7)
    # Landing: the positive root of 1 + vy t - g t^2 / 2 = 0.
    t_land = max(np.roots([-0.5 * 9.81, vy, 1.0]).real)
    assert flight.flight_time == pytest.approx(t_land, rel=1e-9)
    assert flight.range == pytest.approx(vx * t_land, rel=1e-9)
    assert vacuum_range(45.0, ANGLE, 1.0, 9.81) == pytest.approx(vx * t_land, rel=1e-12)
    assert flight.range == pytest.approx(195.391, abs=1e-3)  # hand-checked for the guide's launch


def test_energy_account_balances():
    flight = fly(45.0, ANGLE, 1.0, BALL)
    e0 = flight.total[0]
    assert e0 == pytest.approx(0.145 * (0.5 * 45.0**2 + 9.81 * 1.0), rel=1e-12)
    # Total mechanical energy falls by exactly the work done against drag ...
    np.testing.assert_allclose(flight.total + flight.dissipated, e0, rtol=1e-7)
    assert np.all(np.diff(flight.total) < 0)
    # ... and that work is the integral of the drag power c |v|^3 with c = rho Cd A / 2.
    c = 0.5 * 1.3 * 0.3 * 4.2e-3
    power = c * np.hypot(flight.vx, flight.vy) ** 3
    np.testing.assert_allclose(flight.dissipated, cumulative_trapezoid(power, flight.t, initial=0.0),
                               rtol=1e-4, atol=1e-6)
    vacuum = fly(45.0, ANGLE, 1.0, BALL, drag=False)
    np.testing.assert_allclose(vacuum.dissipated, 0.0, atol=1e-12)
    np.testing.assert_allclose(vacuum.total, e0, rtol=1e-8)


def test_drag_acceleration_scales_with_one_over_mass():
    # Same ball, ten times heavier: the drag deceleration is ten times smaller, so the range is longer,
    # and as the mass grows the range tends to the vacuum one.
    ranges = [projectile_scene(45.0, ANGLE, 1.0, m=m).drag.range for m in (0.145, 1.45, 145.0)]
    assert ranges[0] < ranges[1] < ranges[2]
    assert ranges[2] == pytest.approx(vacuum_range(45.0, ANGLE, 1.0, 9.81), rel=1e-3)


def test_extremes_give_messages_not_exceptions():
    grounded = projectile_scene(0.0, 0.0, 0.0)
    assert grounded.drag is None and grounded.vacuum is None and "lands where it starts" in grounded.message
    dropped = projectile_scene(0.0, 0.0, 20.0)
    assert dropped.vacuum.range == 0.0
    assert dropped.vacuum.flight_time == pytest.approx(math.sqrt(2 * 20.0 / 9.81), rel=1e-9)
    assert dropped.drag.flight_time > dropped.vacuum.flight_time  # drag slows the fall
    straight_up = projectile_scene(100.0, math.pi / 2, 0.0, m=0.01, Cd=1.5)
    assert abs(straight_up.drag.range) < 1e-9 and straight_up.drag.flight_time > 0
    off = projectile_scene(45.0, ANGLE, 1.0, drag=False)
    assert off.drag is None and off.shown is off.vacuum
    with pytest.raises(ValueError, match="angle"):
        projectile_scene(10.0, 2.0, 0.0)
    with pytest.raises(ValueError, match="unknown"):
        projectile_scene(10.0, 0.5, 0.0, mass=1.0)


def test_view_survives_every_slider_extreme():
    from dyncourse.widgets import projectile_explorer

    w = projectile_explorer()
    lines = list(w.ax_path.lines) + list(w.ax_energy.lines)
    sliders = (w.angle, w.speed, w.height, w.mass, w.cd)
    for end in ("min", "max"):
        for s in sliders:
            s.value = getattr(s, end)
        for drag in (True, False):
            w.drag.value = drag
            w.update()
    assert "lands where it starts" not in w.message.text  # max speed, angle, height: a real flight
    for s in sliders:
        s.value = s.min
    w.update()
    assert "lands where it starts" in w.message.text
    assert list(w.ax_path.lines) + list(w.ax_energy.lines) == lines

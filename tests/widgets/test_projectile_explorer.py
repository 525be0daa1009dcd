"""The projectile explorer's model: ranges against the course and closed forms, the energy account.

The model flies the ball in path coordinates (speed and flight-path angle); the references are closed forms
and the course's Cartesian ``projectile_rhs`` with its ``hits_ground`` event and ``projectile_range``.
"""

from __future__ import annotations

import ast
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid, solve_ivp

from course.projectile import (
    PROJECTILE,
    drag_constant,
    hits_ground,
    projectile_energy,
    projectile_launch_state,
    projectile_range,
    projectile_rhs,
    terminal_speed,
)
from dyncourse.widgets import projectile_model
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


def _course_flight(v0, angle, y0, p):
    """The course's Cartesian right-hand side and landing event, solved tightly, with dense output."""
    ref = solve_ivp(projectile_rhs, (0.0, 100.0), projectile_launch_state(v0, angle, y0), args=(p,),
                    events=hits_ground, dense_output=True, method="DOP853", rtol=1e-12, atol=1e-12)
    assert ref.status == 1  # stopped by the landing
    return ref


LAUNCHES = [
    (45.0, math.radians(35.0), 1.0, {}),  # the guide's baseball
    (100.0, math.radians(10.0), 50.0, {"m": 0.01, "Cd": 1.5}),  # light and draggy: steep terminal descent
    (70.0, math.radians(80.0), 0.0, {"m": 10.0}),
    (30.0, math.radians(-40.0), 45.0, {}),  # thrown downwards
    (100.0, math.radians(89.0), 0.5, {"Cd": 1.5}),  # the slider's steepest non-vertical launch
    (20.0, math.pi / 2 - 1e-6, 0.0, {}),  # almost straight up: the path angle turns over at the apex
    (100.0, math.pi / 2, 0.0, {"m": 0.01, "Cd": 1.5}),  # straight up
    (25.0, -math.pi / 2, 30.0, {}),  # straight down
    (0.0, 0.0, 20.0, {}),  # dropped
]


@pytest.mark.parametrize(("v0", "angle", "y0", "over"), LAUNCHES)
@pytest.mark.parametrize("drag", [True, False])
def test_flight_matches_the_course_cartesian_reference(v0, angle, y0, over, drag):
    # Every sample (position, velocity, energies) and every readout (range, time of flight, apex) of the
    # path-coordinate flight agrees with solve_ivp on the course's projectile_rhs stopped by hits_ground.
    p = BALL | over
    q = p if drag else p | {"Cd": 0.0}
    flight = fly(v0, angle, y0, p, drag=drag)
    ref = _course_flight(v0, angle, y0, q)
    scale = max(v0, math.sqrt(2 * 9.81 * max(y0, 1.0)), 1.0)  # a speed, m/s
    t_land = float(ref.t_events[0][0])
    assert flight.flight_time == pytest.approx(t_land, rel=1e-9)
    z = ref.sol(flight.t)
    z[:, -1] = ref.y_events[0][0]
    length = scale * t_land
    for mine, theirs, tol in ((flight.x, z[0], length), (flight.y, z[1], length),
                              (flight.vx, z[2], scale), (flight.vy, z[3], scale)):
        np.testing.assert_allclose(mine, theirs, rtol=0, atol=1e-8 * tol)
    assert flight.range == pytest.approx(float(ref.y_events[0][0][0]), rel=1e-8, abs=1e-8 * length)
    assert flight.apex == pytest.approx(float(np.max(z[1])), rel=1e-9, abs=1e-9 * length)
    energy = np.array([projectile_energy(row, q) for row in z.T])
    np.testing.assert_allclose(flight.total, energy, rtol=0, atol=1e-8 * energy[0])
    # The work against drag is what the reference's mechanical energy has lost.
    np.testing.assert_allclose(flight.dissipated, energy[0] - energy, rtol=0, atol=1e-8 * energy[0])
    if over or not drag:
        return
    assert flight.range == pytest.approx(projectile_range(v0, angle, y0, p), rel=1e-8, abs=1e-8 * length)


def test_path_coordinates_are_newtons_law_resolved_along_and_across_the_path():
    # dv/dt is the acceleration along the velocity, v dgamma/dt the component across it (to the left).
    p = dict(BALL)
    q = p | {"c": drag_constant(p), "k": drag_constant(p) / p["m"]}
    for v, gamma in ((45.0, 0.6), (3.0, -1.2), (80.0, 1.5)):
        vx, vy = v * math.cos(gamma), v * math.sin(gamma)
        a = projectile_rhs(0.0, [0.0, 0.0, vx, vy], p)[2:]
        tangent, normal = np.array([vx, vy]) / v, np.array([-vy, vx]) / v
        dv, dgamma, dx, dy, dw = projectile_model._along_path(0.0, [v, gamma, 0.0, 0.0, 0.0], q)
        assert dv == pytest.approx(a @ tangent, rel=1e-13)
        assert v * dgamma == pytest.approx(a @ normal, rel=1e-13)
        assert (dx, dy) == pytest.approx((vx, vy), rel=1e-13)
        assert dw == pytest.approx(-p["m"] * (a - np.array([0.0, -p["g"]])) @ np.array([vx, vy]), rel=1e-12)


@pytest.mark.parametrize("over", [{}, {"m": 0.01, "Cd": 1.5}, {"Cd": 0.0}])
def test_terminal_speed_readout_matches_the_course(over):
    scene = projectile_scene(45.0, ANGLE, 1.0, **over)
    assert scene.terminal_speed == pytest.approx(terminal_speed(BALL | over), rel=1e-14)
    if over.get("Cd") != 0.0:
        # Dropped from high enough, the ball reaches it: the vertical flight's landing speed.
        drop = fly(0.0, 0.0, 2000.0, BALL | over)
        assert math.hypot(drop.vx[-1], drop.vy[-1]) == pytest.approx(scene.terminal_speed, rel=1e-6)


def test_fly_checks_its_parameters():
    with pytest.raises(ValueError, match="missing"):
        fly(10.0, 0.5, 0.0, {"m": 1.0, "g": 9.81})
    with pytest.raises(ValueError, match="'m'"):
        fly(10.0, 0.5, 0.0, BALL | {"m": 0.0})
    with pytest.raises(ValueError, match="v0"):
        fly(-1.0, 0.5, 0.0, BALL)


@pytest.mark.parametrize("name", ["projectile_model.py", "projectile.py"])
def test_runtime_module_imports_no_instructor_code(name):
    path = Path(projectile_model.__file__).with_name(name)
    for node in ast.walk(ast.parse(path.read_text())):
        modules = ([a.name for a in node.names] if isinstance(node, ast.Import)
                   else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
        assert not any(mod.split(".")[0] in ("course", "autograder") for mod in modules), (name, modules)


def test_axes_hold_the_flights_and_stay_put_for_a_small_step():
    # The view repaints only the curves while the axes hold still (see projectile.py); the axes must
    # still show every flight whole, and a small step must not move them.
    from dyncourse.widgets import projectile_explorer

    w = projectile_explorer()
    for speed in (45.0, 45.5, 90.0, 20.0, 5.0, 100.0):
        w.speed.value = speed
        w.update()
        flights = [f for f in (w.scene.vacuum, w.scene.drag) if f is not None]
        x_lo, x_hi = w.ax_path.get_xlim()
        y_lo, y_hi = w.ax_path.get_ylim()
        assert x_lo < 0.0 and all(f.range < x_hi < 2.2 * max(g.range for g in flights) + 2.0 for f in flights)
        assert y_lo < 0.0 and all(f.apex < y_hi for f in flights)
        shown = w.scene.shown
        assert shown.flight_time <= w.ax_energy.get_xlim()[1] < 2.0 * shown.flight_time + 1e-3
        assert float(np.max(shown.total)) < w.ax_energy.get_ylim()[1]
    w.speed.value = 45.0
    w.update()
    before = (w.ax_path.get_xlim(), w.ax_path.get_ylim(), w.ax_energy.get_xlim(), w.ax_energy.get_ylim())
    w.speed.value = 45.5
    w.update()
    assert (w.ax_path.get_xlim(), w.ax_path.get_ylim(), w.ax_energy.get_xlim(), w.ax_energy.get_ylim()) == before


@pytest.mark.parametrize("x", [1e-9, 0.7, 1.0, 1.05, 2.6, 9.99, 10.0, 47.3, 1234.5])
def test_axis_ends_round_up_to_a_few_round_values(x):
    from dyncourse.widgets.projectile import _keep_or_grow, _round_up

    r = _round_up(x)
    mantissa = r / 10.0 ** math.floor(math.log10(r) + 1e-12)
    assert x <= r < 1.25 * x + 1e-15
    assert any(math.isclose(mantissa, m) for m in (1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8))
    assert _keep_or_grow(r, x) == r  # holds what it needs: kept
    assert _keep_or_grow(r, 0.4 * x) == _round_up(0.4 * x)  # more than twice what it needs: shrinks
    assert _keep_or_grow(r, 1.3 * r) == _round_up(1.3 * r)  # outgrown: grows

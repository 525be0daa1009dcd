"""The projectile with quadratic drag: closed-form vertical motion, the power balance, the landing event."""

import math

import numpy as np
import pytest

from autograder.misconceptions import Misconception
from autograder.misconceptions import ch03_momentum as catalogue
from course.projectile import (
    LAUNCH,
    PROJECTILE,
    drag_constant,
    hits_ground,
    projectile_energy,
    projectile_launch_state,
    projectile_range,
    projectile_rhs,
    terminal_speed,
)
from dyncourse.simulate import simulate

P = PROJECTILE.defaults()
C = 0.5 * 1.3 * 0.3 * 4.2e-3  # drag constant of the guide's baseball, kg/m
VT = math.sqrt(2 * 0.145 * 9.81 / (1.3 * 0.3 * 4.2e-3))


def _run(z0, t_end, p=P, **kw):
    return simulate(projectile_rhs, (0.0, t_end), z0, p, method="DOP853", rtol=1e-12, atol=1e-12,
                    state_names=PROJECTILE.state_names, **kw)


def test_defaults_are_the_guides_baseball():
    assert P == {"m": 0.145, "g": 9.81, "rho": 1.3, "Cd": 0.3, "A": 4.2e-3}
    assert drag_constant(P) == pytest.approx(C, rel=1e-15)
    assert terminal_speed(P) == pytest.approx(VT, rel=1e-15)
    np.testing.assert_allclose(projectile_launch_state(**LAUNCH),
                               [0, 1, 45 * math.cos(math.radians(35)), 45 * math.sin(math.radians(35))])


def test_vertical_rise_matches_the_closed_form():
    """Upward with drag, a0 = atan(v0/vt): v = vt tan(a0 - g t/vt), y = vt^2/g ln(cos(a0 - g t/vt)/cos a0)."""
    v0, g = 30.0, P["g"]
    a0 = math.atan(v0 / VT)
    t_apex = VT / g * a0
    t = np.linspace(0.0, t_apex, 40)
    res = _run([0.0, 0.0, 0.0, v0], t_apex, t_eval=t)
    np.testing.assert_allclose(res["vy"], VT * np.tan(a0 - g * t / VT), atol=1e-9)
    y_exact = VT**2 / g * np.log(np.cos(a0 - g * t / VT) / math.cos(a0))
    np.testing.assert_allclose(res["y"], y_exact, atol=1e-9)
    np.testing.assert_array_equal(res["x"], 0.0)


def test_fall_from_rest_matches_the_closed_form():
    """Downward from rest: v = -vt tanh(g t / vt), y = y0 - (vt^2/g) ln cosh(g t / vt); vt is approached."""
    g, y0 = P["g"], 500.0
    t = np.linspace(0.0, 20.0, 50)
    res = _run([0.0, y0, 0.0, 0.0], 20.0, t_eval=t)
    np.testing.assert_allclose(res["vy"], -VT * np.tanh(g * t / VT), atol=1e-9)
    np.testing.assert_allclose(res["y"], y0 - VT**2 / g * np.log(np.cosh(g * t / VT)), atol=1e-8)
    assert res["vy"][-1] == pytest.approx(-VT, rel=1e-3)


def test_power_balance_analytic():
    """dE/dt = grad(E) . f = m v . a + m g vy must equal -c |v|^3 at every state, for any parameters."""
    rng = np.random.default_rng(3)
    for _ in range(50):
        z, p = PROJECTILE.sample(rng)
        f = projectile_rhs(0.0, z, p)
        dEdt = p["m"] * (z[2] * f[2] + z[3] * f[3]) + p["m"] * p["g"] * f[1]
        c = 0.5 * p["rho"] * p["Cd"] * p["A"]
        assert dEdt == pytest.approx(-c * math.hypot(z[2], z[3]) ** 3, rel=1e-12, abs=1e-12)


def test_power_balance_along_a_trajectory():
    """Finite differences of projectile_energy along the baseball's flight against -c |v|^3."""
    res = _run(projectile_launch_state(**LAUNCH), 4.0, dense_output=True)
    h = 1e-4
    for t in np.linspace(0.2, 3.8, 10):
        E = [projectile_energy(res.sol(t + k * h), P) for k in (-2, -1, 1, 2)]
        dEdt = (E[0] - 8 * E[1] + 8 * E[2] - E[3]) / (12 * h)
        v = res.sol(t)[2:]
        assert dEdt == pytest.approx(-C * np.linalg.norm(v) ** 3, rel=1e-6)


def test_drag_free_range_formula_is_the_limit():
    v0, angle, y0, g = 45.0, math.radians(35.0), 1.0, P["g"]
    vy = v0 * math.sin(angle)
    exact = v0 * math.cos(angle) * (vy + math.sqrt(vy**2 + 2 * g * y0)) / g
    assert projectile_range(v0, angle, y0, dict(P, Cd=0.0)) == pytest.approx(exact, rel=1e-9)
    ranges = [projectile_range(v0, angle, y0, dict(P, Cd=cd)) for cd in (1e-6, 1e-4, 1e-2, 0.3)]
    errors = [abs(r - exact) / exact for r in ranges]
    assert errors[0] < 1e-5 and all(a < b for a, b in zip(errors, errors[1:], strict=False))
    assert all(a > b for a, b in zip(ranges, ranges[1:], strict=False))  # more drag, shorter range
    # From the ground at 45 degrees the drag-free range is v0^2 / g.
    assert projectile_range(20.0, math.pi / 4, 0.0, dict(P, Cd=0.0)) == pytest.approx(400.0 / g, rel=1e-9)


def test_baseball_range_lands_on_the_ground():
    R = projectile_range(**LAUNCH, p=P)
    res = _run(projectile_launch_state(**LAUNCH), 40.0, events=hits_ground)
    assert res.terminated_by == "hits_ground"
    assert res.final[1] == pytest.approx(0.0, abs=1e-9)
    assert res.final[3] < 0
    assert res.final[0] == pytest.approx(R, rel=1e-8)
    assert 100.0 < R < 130.0  # drag takes about 40 % off the 195 m drag-free range


def test_hits_ground_attributes_and_direction():
    assert hits_ground.terminal is True and hits_ground.direction == -1
    assert hits_ground(0.0, [3.0, 2.5, 1.0, -1.0], P) == 2.5
    # Launched from the ground: the event must not fire at the start, only at the landing.
    res = _run([0.0, 0.0, 10.0, 10.0], 10.0, events=hits_ground)
    assert res.t[-1] > 1.0 and res.final[3] < 0 and abs(res.final[1]) < 1e-9
    # Rising out of a pit through y = 0 does not stop it either.
    res = _run([0.0, -2.0, 5.0, 15.0], 10.0, events=hits_ground)
    assert res.final[3] < 0 and abs(res.final[1]) < 1e-9 and res.t[-1] > 2.0


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: projectile_rhs(0, [0, 1, 2], P), "state z"),
        (lambda: projectile_rhs(0, [0, 1, 2, 3], dict(P, m=-0.145)), "'m'"),
        (lambda: projectile_rhs(0, [0, 1, 2, 3], dict(P, Cd=-0.3)), "'Cd'"),
        (lambda: projectile_rhs(0, [0, 1, 2, 3], {"m": 1.0}), "'g'"),
        (lambda: projectile_range(-1.0, 0.5, 1.0, P), "v0"),
        (lambda: projectile_range(10.0, 0.5, -1.0, P), "y0"),
        (lambda: projectile_range(10.0, 2.0, 1.0, P), "angle"),
        (lambda: projectile_range(10.0, 0.5, 1.0, dict(P, g=0.0)), "'g'"),
    ],
)
def test_bad_input_names_the_parameter(call, name):
    with pytest.raises(ValueError, match=name):
        call()


# --- errata: one test per entry of course/errata/ch03_momentum.md -----------------------------------


def test_errata_drag_must_be_divided_by_mass():
    """4.1/7.1: without the division by m the ball falls toward sqrt(g/c) = 109 m/s instead of the
    terminal speed sqrt(m g / c) = 41.7 m/s that the closed form (and experience) gives."""
    seed_rhs = catalogue.projectile_drag_not_divided_by_mass.implementation
    res_seed = simulate(seed_rhs, (0, 60), [0, 5e4, 0, 0], P, rtol=1e-10, atol=1e-10)
    res_ref = _run([0, 5e4, 0, 0], 60.0)
    assert res_ref.final[3] == pytest.approx(-VT, rel=1e-6)
    assert res_seed.final[3] == pytest.approx(-math.sqrt(P["g"] / C), rel=1e-3)
    assert abs(res_seed.final[3]) > 2.5 * VT
    # The acceleration from drag scales as 1/m: doubling the mass halves it.
    z = [0, 10, 30, 5]
    a1 = projectile_rhs(0, z, P)[2]
    a2 = projectile_rhs(0, z, dict(P, m=2 * P["m"]))[2]
    assert a2 == pytest.approx(a1 / 2, rel=1e-14)


def test_errata_guide_drag_is_about_seven_times_too_weak():
    """The numbers 03 quotes: leaving out the division by m = 0.145 kg makes the drag acceleration 1/m = 6.9
    times too WEAK: terminal speed 109 m/s instead of 41.7 m/s, range 175.6 m instead of 114.8 m."""
    from scipy.integrate import solve_ivp

    m, g, rho, cd, area = P["m"], P["g"], P["rho"], P["Cd"], P["A"]
    # Closed form: c v^2 = m g; the guide's acceleration g - c v^2 (no 1/m) balances at c v^2 = g.
    v_right = math.sqrt(2 * m * g / (rho * cd * area))
    v_guide = math.sqrt(2 * g / (rho * cd * area))
    assert v_right == pytest.approx(41.7, abs=0.05)
    assert v_guide == pytest.approx(109.4, abs=0.05)
    assert (v_guide / v_right) ** 2 == pytest.approx(1 / m, rel=1e-12) == pytest.approx(6.90, abs=0.005)

    # The guide's launch, by the course's projectile_range and by a separate solve_ivp run of each model.
    def flight(k):
        def rhs(t, z):
            speed = math.hypot(z[2], z[3])
            return [z[2], z[3], -k * speed * z[2], -g - k * speed * z[3]]

        def land(t, z):
            return z[1]

        land.terminal, land.direction = True, -1
        z0 = [0.0, 1.0, 45 * math.cos(math.radians(35)), 45 * math.sin(math.radians(35))]
        sol = solve_ivp(rhs, (0, 40), z0, method="DOP853", events=land, rtol=1e-11, atol=1e-11)
        return sol.y_events[0][0][0]

    c = 0.5 * rho * cd * area
    range_right, range_guide = flight(c / m), flight(c)
    assert range_right == pytest.approx(114.8, abs=0.05)
    assert range_guide == pytest.approx(175.6, abs=0.05)
    assert projectile_range(45.0, math.radians(35), 1.0, P) == pytest.approx(range_right, rel=1e-8)
    assert projectile_range(45.0, math.radians(35), 1.0, dict(P, m=1.0)) == pytest.approx(range_guide, rel=1e-8)
    assert range_guide > range_right   # too little drag: the guide's ball flies further, not shorter


def test_errata_drag_must_oppose_velocity():
    """6 (in-class code): with +drag the ball gains energy, at +c|v|^3; drag may only remove it."""
    flipped = catalogue.projectile_drag_sign_flipped.implementation
    z0 = projectile_launch_state(**LAUNCH)
    ref = _run(z0, 2.0)
    bad = simulate(flipped, (0, 2.0), z0, P, rtol=1e-10, atol=1e-10)
    E0 = projectile_energy(z0, P)
    assert projectile_energy(ref.final, P) < E0 - 1.0
    assert projectile_energy(bad.final, P) > E0 + 1.0


def test_errata_gravity_is_an_acceleration_along_minus_y():
    """4.1/6: g = [0, 9.81] points up; it is an acceleration (m/s^2), the same for any mass."""
    for m in (0.145, 1.0, 5.0):
        np.testing.assert_allclose(projectile_rhs(0, [0, 1, 0, 0], dict(P, m=m)), [0, 0, 0, -P["g"]])
    up = catalogue.projectile_gravity_up.implementation
    res = simulate(up, (0, 20), projectile_launch_state(**LAUNCH), P, events=hits_ground)
    assert res.terminated_by is None and res.final[1] > 100.0  # never lands


def test_errata_potential_energy_sign():
    """6: PE = m*g(2)*y is -m g y once g(2) = -9.81 (gravity along -y); with drag off, E = KE + m g y is
    conserved, KE + m*g(2)*y is not."""
    p0 = dict(P, Cd=0.0)
    res = _run(projectile_launch_state(**LAUNCH), 5.0, p=p0)
    E = np.array([projectile_energy(z, p0) for z in res.z])
    assert np.ptp(E) < 1e-9 * E[0]
    g_vec_y = -P["g"]
    wrong = 0.5 * P["m"] * (res["vx"] ** 2 + res["vy"] ** 2) + P["m"] * g_vec_y * res["y"]
    assert np.ptp(wrong) > 10.0


def test_errata_area_is_the_frontal_cross_section():
    """4.1: A is the area the ball presents to the flow, pi d^2/4, not its surface: a regulation baseball
    (circumference 9 to 9.25 in) has pi d^2 / 4 = 4.1e-3 to 4.4e-3 m^2 and a surface of 1.6e-2 to 1.7e-2."""
    d = np.array([9.0, 9.25]) * 0.0254 / math.pi
    cross, surface = math.pi * d**2 / 4, math.pi * d**2
    assert cross[0] < P["A"] < cross[1]
    assert not (surface[0] < P["A"] < surface[1])


def test_errata_event_direction_zero_stops_a_ground_launch():
    """4.1.1/6: in scipy's solve_ivp (unlike MATLAB, which documents that a terminal event in the first step
    is not terminal) an event that is zero at t0 stops the run there: with direction = 0 a ball launched from
    y = 0 stops at t = 0 with range 0. direction = -1 lands it, at the drag-free range v0^2 / g."""
    seed_event = catalogue.hits_ground_direction_zero.implementation
    z0 = projectile_launch_state(20.0, math.pi / 4, 0.0)
    p0 = dict(P, Cd=0.0)
    bad = simulate(projectile_rhs, (0, 10), z0, p0, events=seed_event)
    assert bad.terminated_by is not None and bad.t[-1] == 0.0 and bad.final[0] == 0.0
    assert projectile_range(20.0, math.pi / 4, 0.0, p0) == pytest.approx(400.0 / P["g"], rel=1e-9)


# --- every catalogued misconception is told apart from the right answer ------------------------------


def test_misconceptions_are_wrong():
    found = [m for m in vars(catalogue).values() if isinstance(m, Misconception)
             and m.function in {"projectile_rhs", "hits_ground", "projectile_range"}]
    by_fn = {}
    for m in found:
        by_fn.setdefault(m.function, []).append(m)
    assert set(by_fn) == {"projectile_rhs", "hits_ground", "projectile_range"}
    assert all(len(v) >= 2 for v in by_fn.values())
    z = np.array([0.0, 10.0, 30.0, -20.0])  # fast and oblique: every drag mistake shows
    for m in by_fn["projectile_rhs"]:
        right, wrong = projectile_rhs(0, z, P), np.asarray(m(0, z.copy(), dict(P)), dtype=float)
        assert np.max(np.abs(wrong[2:] - right[2:])) > 0.1, m.name
    for m in by_fn["hits_ground"]:
        impl = m.implementation
        assert (impl.terminal, impl.direction) != (hits_ground.terminal, hits_ground.direction), m.name
    for m in by_fn["projectile_range"]:
        right, wrong = projectile_range(**LAUNCH, p=P), m(**LAUNCH, p=P)
        assert abs(wrong - right) > 1e-3 * right, m.name


# --- the errata fragments of chapters 01, 03 and 04 and the catalogues' references to them -------------


def test_errata_fragments_and_references_resolve():
    """Every `errata="chNN:k"` in these chapters' catalogues names an existing entry of the chapter's
    fragment, and every entry's 'Shown by' names a test that exists."""
    import importlib
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    entries = {}
    for name in ("ch01_coordinates", "ch03_momentum", "ch04_rotating_frames"):
        text = (root / "course" / "errata" / f"{name}.md").read_text()
        blocks = text.split("### ")[1:]
        entries[name.split("_")[0]] = len(blocks)
        for block in blocks:
            assert "- Seed:" in block and "- Right:" in block, block[:60]
            (node,) = re.findall(r"- Shown by: `([^`]+)`", block)
            path, test_name = node.split("::")
            assert f"def {test_name}(" in (root / path).read_text(), node
    for name in ("ch01_coordinates", "ch03_momentum", "ch04_rotating_frames"):
        module = importlib.import_module(f"autograder.misconceptions.{name}")
        for m in vars(module).values():
            if isinstance(m, Misconception) and m.errata:
                fragment, k = m.errata.split(":")
                assert 1 <= int(k) <= entries[fragment], m.errata

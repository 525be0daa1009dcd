"""03-momentum: the notebook runs, grades as its author means, and its worked examples are right."""

from __future__ import annotations

import math
import re

import nbformat
import numpy as np
import pytest
import sympy as sp
from notebook_probe import execute_with_probe
from scipy.integrate import solve_ivp

from autograder import registry
from autograder.checks import judge, run_locally
from autograder.nbgrader_course import COURSE_ROOT
from autograder.validate import validate
from dyncourse.simulate import simulate

A = "03-momentum"
NB = COURSE_ROOT / "source" / A / f"{A}.ipynb"
# Every course module that holds a reference.
REFERENCE_MODULES = sorted({ex.reference.split(":")[0] for ex in registry.all_exercises().values()})
M, G, RHO, CD, AREA = 0.145, 9.81, 1.3, 0.3, 4.2e-3
V0, ALPHA, Y0 = 45.0, math.radians(35.0), 1.0

# Appended to a copy of the notebook: report the worked examples' numbers as JSON.
PROBE = """
import json as _json

def _plain(v):
    if isinstance(v, dict):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return np.asarray(v, dtype=float).tolist()

_vals = dict(I_exact=I_exact, I_hit=I_hit, tau=tau, counts=counts, errors=errors, v_blocks=v_blocks,
             ke_before=ke_before, ke_after=ke_after, v_pucks=v_pucks, restitution_rows=restitution_rows,
             h_puck=h_puck, h_ball=h_ball, t_ball=t_ball, v_t=v_t, fall_error=fall_error,
             pit_stops={str(k): v for k, v in pit_stops.items()}, range_drag=range_drag,
             range_vacuum=range_vacuum, range_closed=range_closed, W_total=W_total, balance=balance,
             E_drag=energy["with drag"]["E"], E_vacuum=energy["without drag"]["E"], best=best,
             best_closed=best_closed, sweep=sweep, angles_deg=angles_deg)
print(_json.dumps(_plain(_vals)))
"""


@pytest.fixture(scope="module")
def run():
    return execute_with_probe(NB, PROBE)


@pytest.mark.slow
def test_the_notebook_runs_top_to_bottom_in_under_a_minute(run):
    elapsed, nb, _ = run
    assert elapsed < 60.0, f"took {elapsed:.1f} s"
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.output_type == "error"]
    assert not errors
    # The widget cell really displayed an explorer (it is skipped only by the grader).
    shown = [o for c in nb.cells if c.cell_type == "code" and "projectile_explorer(" in c.source
             for o in c.outputs if o.output_type == "execute_result"]
    assert shown and "ProjectileExplorer" in shown[0]["data"]["text/plain"]


@pytest.mark.slow
def test_validate_finds_full_marks_zero_for_stubs_and_every_misconception_penalised():
    findings = validate([A])
    bad = [f"{f.subject}: {f.expectation}: {f.detail}" for f in findings if not f.ok]
    assert not bad, "\n".join(bad)
    subjects = {f.subject for f in findings}
    for ex in registry.by_assignment(A):
        assert ex.id in subjects
    assert sum(f.expectation == "misconception loses points" for f in findings) >= 20
    assert all("recognised by name" in f.detail for f in findings if f.expectation == "misconception loses points")


def test_no_reference_module_is_imported_by_the_notebook():
    nb = nbformat.read(NB, as_version=4)
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        for mod in REFERENCE_MODULES:
            assert mod not in cell.source, f"cell {cell.id} imports the reference {mod}"
        if "widgets" in cell.source:
            assert "dyncourse:skip" in cell.metadata.get("tags", []), f"cell {cell.id} needs the skip tag"
    setup = next(c for c in nb.cells if c.cell_type == "code")
    assert setup.metadata["nbgrader"]["grade_id"] == "setup" and setup.metadata["nbgrader"]["locked"]


def test_points_in_the_introduction_match_the_registry_and_add_up():
    nb = nbformat.read(NB, as_version=4)
    intro = nb.cells[0].source
    table = dict(re.findall(r"\| `(\w+)` \| (\d+) \|", intro))
    exercises = {ex.function: ex for ex in registry.by_assignment(A)}
    assert {k: int(v) for k, v in table.items()} == {k: ex.points for k, ex in exercises.items()}
    graded = [c.metadata["nbgrader"] for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade")]
    total = sum(m["points"] for m in graded)
    assert f"**{total:g} points** in all" in intro


# ------------------------------------------------------------------------------------------------
# The worked examples against hand numbers, closed forms and independent solvers.


@pytest.mark.slow
def test_the_bat_impulse_matches_the_momentum_change_and_the_trapezoid_closed_form(run):
    _, _, v = run
    expected = M * np.array([45 * math.cos(ALPHA) + 40.0, 45 * math.sin(ALPHA)])
    np.testing.assert_allclose(v["I_exact"], expected, rtol=1e-12)
    # Trapezoid rule on sin over [0, tau] with n intervals: (tau / n) cot(pi / (2 n)), exact 2 tau / pi.
    for n_samples, err in zip(v["counts"], v["errors"], strict=True):
        n = n_samples - 1
        x = math.pi / (2 * n)
        assert math.isclose(err, 1 - x / math.tan(x), rel_tol=1e-6, abs_tol=1e-14), n
    x = math.pi / 20
    np.testing.assert_allclose(v["I_hit"], expected * x / math.tan(x), rtol=1e-12)


@pytest.mark.slow
def test_collisions_conserve_momentum_and_lose_the_energy_sympy_derives(run):
    _, _, v = run
    np.testing.assert_allclose(v["v_blocks"], [1.5, 0.0], atol=1e-15)  # the guide's v_a / 2
    assert math.isclose(v["ke_after"], v["ke_before"] / 2, rel_tol=1e-12)
    np.testing.assert_allclose(v["v_pucks"], [3.0, 2.0], atol=1e-15)
    # Momentum and restitution solved symbolically for the velocities after, and the energy lost.
    ma, mb, va, vb, e, wa, wb = sp.symbols("m_a m_b v_a v_b e w_a w_b")
    sol = sp.solve([ma * va + mb * vb - ma * wa - mb * wb, wb - wa + e * (vb - va)], [wa, wb], dict=True)[0]
    lost = sp.Rational(1, 2) * (ma * va**2 + mb * vb**2 - ma * sol[wa] ** 2 - mb * sol[wb] ** 2)
    mu = ma * mb / (ma + mb)
    assert sp.simplify(lost - sp.Rational(1, 2) * mu * (1 - e**2) * (va - vb) ** 2) == 0
    values = {ma: 2, mb: 2, va: 3, vb: 0}
    rows = np.asarray(v["restitution_rows"])
    np.testing.assert_allclose(rows[:, 0], [0.0, 0.5, 0.8, 1.0])
    for e_val, va2, vb2, ke_lost in rows:
        subs = {**values, e: e_val}
        assert math.isclose(va2, float(sol[wa].subs(subs)), abs_tol=1e-12)
        assert math.isclose(vb2, float(sol[wb].subs(subs)), abs_tol=1e-12)
        assert math.isclose(ke_lost, float(lost.subs(subs)), abs_tol=1e-12)


@pytest.mark.slow
def test_angular_momentum_is_constant_under_the_central_force_and_follows_the_moment_of_gravity(run):
    _, _, v = run
    h_puck = np.asarray(v["h_puck"])
    assert abs(h_puck[0] - 0.5 * 1.0 * 1.2) < 1e-12          # m x0 vy0
    assert np.ptp(h_puck) < 1e-8 * h_puck[0]
    # Drag-free ball about the ground below the launch: H_z = m (x vy - y vx) = -m vx0 (y0 + g t^2 / 2).
    t = np.asarray(v["t_ball"])
    vx0 = V0 * math.cos(ALPHA)
    np.testing.assert_allclose(v["h_ball"], -M * vx0 * (Y0 + G * t**2 / 2), rtol=1e-9, atol=1e-9)


@pytest.mark.slow
def test_the_fall_reaches_the_terminal_speed_of_the_closed_form(run):
    _, _, v = run
    assert math.isclose(v["v_t"], math.sqrt(2 * M * G / (RHO * CD * AREA)), rel_tol=1e-12)
    assert 41.6 < v["v_t"] < 41.8
    assert v["fall_error"] < 1e-6


@pytest.mark.slow
def test_the_landing_event_direction_demo_stops_where_it_says(run):
    _, _, v = run
    t0, _, y0, vy0 = v["pit_stops"]["0"]
    t1, x1, y1, vy1 = v["pit_stops"]["-1"]
    assert abs(y0) < 1e-6 and vy0 > 0 and t0 < 0.2      # direction 0: stopped on the way up out of the ditch
    assert abs(y1) < 1e-6 and vy1 < 0 and t1 > 2.0      # direction -1: the landing


def _independent_range(v0, angle, y0, cd):
    """The baseball's range with scipy directly: a = -g j - (rho Cd A / 2m) |v| v, stop falling through y = 0."""
    k = 0.5 * RHO * cd * AREA / M

    def f(t, z):
        s = math.hypot(z[2], z[3])
        return [z[2], z[3], -k * s * z[2], -G - k * s * z[3]]

    def ground(t, z):
        return z[1]

    ground.terminal, ground.direction = True, -1
    sol = solve_ivp(f, (0, 60), [0, y0, v0 * math.cos(angle), v0 * math.sin(angle)], method="DOP853",
                    events=ground, rtol=1e-12, atol=1e-12)
    return sol.y_events[0][0][0]


@pytest.mark.slow
def test_the_ranges_and_the_best_angles_agree_with_closed_forms_and_an_independent_solver(run):
    _, _, v = run
    vy = V0 * math.sin(ALPHA)
    closed = V0 * math.cos(ALPHA) * (vy + math.sqrt(vy**2 + 2 * G * Y0)) / G
    assert math.isclose(v["range_closed"], closed, rel_tol=1e-12)
    assert math.isclose(v["range_vacuum"], closed, rel_tol=1e-7)
    assert abs(closed - 195.4) < 0.05
    assert math.isclose(v["range_drag"], _independent_range(V0, ALPHA, Y0, CD), rel_tol=1e-7)
    assert abs(v["range_drag"] - 114.8) < 0.05
    # Best angles: drag-free from a height tan(a*) = v0 / sqrt(v0^2 + 2 g y0); with drag lower.
    best_free = math.degrees(math.atan(V0 / math.sqrt(V0**2 + 2 * G * Y0)))
    assert math.isclose(v["best_closed"], best_free, rel_tol=1e-12)
    angle_free, range_free = v["best"]["without drag"]
    assert abs(angle_free - best_free) < 0.01
    assert math.isclose(range_free, _independent_range(V0, math.radians(best_free), Y0, 0.0), rel_tol=1e-7)
    angle_drag, range_drag = v["best"]["with drag"]
    assert 39.0 < angle_drag < 41.5
    # The optimum beats the sweep's every angle and its neighbours at +-0.5 degree (independent solver).
    assert range_drag >= max(v["sweep"]["with drag"]) - 1e-6
    for shift in (-0.5, 0.5):
        assert range_drag > _independent_range(V0, math.radians(angle_drag + shift), Y0, CD)


@pytest.mark.slow
def test_the_energy_balance_closes(run):
    _, _, v = run
    e_drag, e_vac = np.asarray(v["E_drag"]), np.asarray(v["E_vacuum"])
    launch = M * (0.5 * V0**2 + G * Y0)
    assert math.isclose(e_drag[0], launch, rel_tol=1e-9) and math.isclose(e_vac[0], launch, rel_tol=1e-9)
    assert np.ptp(e_vac) < 1e-8 * launch                    # no drag: T + m g y constant
    assert np.all(np.diff(e_drag) < 0)                      # drag only ever removes energy
    assert np.max(np.abs(v["balance"])) < 1e-6 * launch
    assert math.isclose(v["W_total"], e_drag[0] - e_drag[-1], rel_tol=1e-6)


# ------------------------------------------------------------------------------------------------
# The exercise declarations: edge cases say what their labels claim; other correct answers pass.


def _edge(function: str, label_start: str):
    ex = registry.get(function)
    case = next(c for c in ex.make_cases(0) if c.group == "edge" and c.label.startswith(label_start))
    return ex.reference_function(*case.args)


def test_the_edge_cases_are_what_their_labels_say():
    np.testing.assert_allclose(_edge("impulse", "a constant force"), [6.0, -2.0], rtol=1e-14)
    np.testing.assert_allclose(_edge("impulse", "F = 20 t"), [10.0], rtol=1e-14)
    bat = _edge("impulse", "a bat's half-sine")
    assert math.isclose(bat[0], 2 * 2.0e4 * 7e-4 / math.pi, rel_tol=1e-3)
    np.testing.assert_allclose(_edge("perfectly_inelastic", "the guide's equal blocks"), [1.5, 0.0], atol=1e-15)
    np.testing.assert_allclose(_edge("perfectly_inelastic", "equal and opposite"), [0.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(_edge("perfectly_inelastic", "a bullet"), [4.0 / 4.01, 0.0, 0.0], rtol=1e-14)
    assert math.isclose(_edge("angular_momentum_z", "circling counter-clockwise"), 0.5 * 2.0 * 3.0)
    assert _edge("angular_momentum_z", "circling clockwise") < 0
    assert _edge("angular_momentum_z", "moving straight at the origin") == 0.0
    np.testing.assert_allclose(_edge("projectile_rhs", "falling at the terminal speed")[2:], [0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(_edge("projectile_rhs", "at rest for an instant")[2:], [0.0, -G], atol=1e-15)
    assert abs(_edge("projectile_range", "the guide's baseball: about") - 114.8) < 0.05
    assert abs(_edge("projectile_range", "the guide's baseball without drag") - 195.4) < 0.05


def test_every_sampled_flight_lands_within_the_guides_40_second_span():
    ex = registry.get("projectile_range")
    for seed in (0, 7, 2340):
        for case in ex.make_cases(seed):
            v0, angle, y0, p = case.args
            k = 0.5 * p["rho"] * p["Cd"] * p["A"] / p["m"]

            def f(t, z, k=k, g=p["g"]):
                s = math.hypot(z[2], z[3])
                return [z[2], z[3], -k * s * z[2], -g - k * s * z[3]]

            def ground(t, z):
                return z[1]

            ground.terminal, ground.direction = True, -1
            sol = solve_ivp(f, (0, 40), [0, y0, v0 * math.cos(angle), v0 * math.sin(angle)], events=ground,
                            rtol=1e-8)
            assert sol.status == 1, f"{case.label or case.args} does not land within 40 s"


def _score(function, fn, seed=7):
    ex = registry.get(function)
    cases = ex.make_cases(seed)
    return judge(ex, cases, run_locally(fn, cases), seed=seed, figure=False)


def test_other_correct_implementations_get_full_marks():
    def impulse(t, F):
        return np.trapezoid(F, t, axis=0)

    def perfectly_inelastic(m_a, v_a, m_b, v_b):
        return [(m_a * a + m_b * b) / (m_a + m_b) for a, b in zip(v_a, v_b, strict=True)]

    def angular_momentum_z(r, v, m):
        return np.cross(np.append(r[:2], 0.0), m * np.append(v[:2], 0.0))[2]

    def projectile_rhs(t, z, p):
        v = np.asarray(z[2:])
        a = np.array([0.0, -p["g"]]) - 0.5 * p["rho"] * p["Cd"] * p["A"] * np.linalg.norm(v) * v / p["m"]
        return np.concatenate([v, a])

    def hits_ground(t, z, p):
        return z[1]

    hits_ground.terminal, hits_ground.direction = 1, -1.0

    def projectile_range(v0, angle, y0, p):
        # Another solver and tolerance, and the last output row instead of the event record.
        z0 = [0.0, y0, v0 * math.cos(angle), v0 * math.sin(angle)]
        res = simulate(projectile_rhs, (0.0, 40.0), z0, p, events=hits_ground, method="LSODA", rtol=1e-7,
                       atol=1e-9)
        return res.z[-1][0]

    for fn in (impulse, perfectly_inelastic, angular_momentum_z, projectile_rhs, hits_ground, projectile_range):
        for seed in (7, 2340):
            result = _score(fn.__name__, fn, seed)
            assert result.score == result.max_score, result.text()


def test_a_range_from_the_default_tolerance_or_the_guides_direction_zero_event_loses_points():
    def projectile_rhs(t, z, p):
        k = 0.5 * p["rho"] * p["Cd"] * p["A"] / p["m"]
        s = math.hypot(z[2], z[3])
        return [z[2], z[3], -k * s * z[2], -p["g"] - k * s * z[3]]

    def make(rtol, direction):
        def ground(t, z, p):
            return z[1]

        ground.terminal, ground.direction = True, direction

        def projectile_range(v0, angle, y0, p):
            z0 = [0.0, y0, v0 * math.cos(angle), v0 * math.sin(angle)]
            return simulate(projectile_rhs, (0.0, 40.0), z0, p, events=ground, rtol=rtol).z[-1][0]

        return projectile_range

    loose = _score("projectile_range", make(1e-3, -1))
    assert loose.score < loose.max_score
    # The guide's direction = 0 stops the launch from the ground at t = 0: the range comes out 0.
    guide = _score("projectile_range", make(1e-9, 0))
    assert guide.score < guide.max_score
    assert any("got 0 at" in d and "y0 = 0," in d for d in guide.details), guide.details


def test_the_drag_box_says_the_guides_drag_is_too_weak_with_the_numbers_the_physics_gives():
    """The box in 4.1 (issue 11): without the division by m the drag is 1/m = 6.9 times too WEAK, terminal
    speed 109 vs 41.7 m/s, range 175.6 vs 114.8 m. The numbers in the text, against closed forms and solve_ivp."""
    nb = nbformat.read(NB, as_version=4)
    box = next(c.source for c in nb.cells if c.cell_type == "markdown" and "*Force or acceleration?*" in c.source)
    box = " ".join(line.lstrip("> ").strip() for line in box.splitlines())      # one line, quote marks off
    assert "too weak" in box and "stronger" not in box and "too strong" not in box.replace("not too strong", "")
    found = re.search(r"\$1/m = ([\d.]+)\$.*?toward ([\d.]+) m/s instead of the terminal speed of ([\d.]+) m/s"
                      r".*?fly ([\d.]+) m instead of ([\d.]+) m", box)
    assert found, box
    stated = dict(zip(("factor", "v_guide", "v_right", "x_guide", "x_right"), map(float, found.groups()), strict=True))
    m, g, rho, cd, area = 0.145, 9.81, 1.3, 0.3, 4.2e-3
    c = 0.5 * rho * cd * area
    assert stated["factor"] == pytest.approx(1 / m, abs=0.05)
    assert stated["v_right"] == pytest.approx(math.sqrt(m * g / c), abs=0.05)
    assert stated["v_guide"] == pytest.approx(math.sqrt(g / c), abs=0.5)

    def land(t, z):
        return z[1]

    land.terminal, land.direction = True, -1
    z0 = [0.0, 1.0, 45 * math.cos(math.radians(35)), 45 * math.sin(math.radians(35))]
    for k, key in ((c / m, "x_right"), (c, "x_guide")):
        def rhs(t, z, k=k):
            s = math.hypot(z[2], z[3])
            return [z[2], z[3], -k * s * z[2], -g - k * s * z[3]]

        sol = solve_ivp(rhs, (0, 40), z0, method="DOP853", events=land, rtol=1e-11, atol=1e-11)
        assert stated[key] == pytest.approx(sol.y_events[0][0][0], abs=0.05), key

"""00-simulation: the notebook runs, grades as its author means, and its worked examples are right."""

from __future__ import annotations

import math
import re

import nbformat
import numpy as np
import pytest
from notebook_probe import execute_with_probe
from scipy.integrate import quad
from scipy.special import ellipk

from autograder import registry
from autograder.checks import judge, run_locally
from autograder.nbgrader_course import COURSE_ROOT
from autograder.validate import validate
from dyncourse import Event, simulate

A = "00-simulation"
NB = COURSE_ROOT / "source" / A / f"{A}.ipynb"
# Every course module that holds a reference, and the widgets (demonstration cells only).
REFERENCE_MODULES = [*sorted({ex.reference.split(":")[0] for ex in registry.all_exercises().values()}), "widgets"]

# Appended to a copy of the notebook: report the worked examples' numbers as JSON.
PROBE = """
import json as _json
_vals = dict(rank=np.linalg.matrix_rank(A_guide), cart=cart_example,
             t_hit=ball.t_events["hits_ground"][0], t_hit_exact=t_hit_exact,
             x_hit=ball.z_events["hits_ground"][0][0],
             ground_stop=simulate(ball_rhs, (0.0, 40.0), start_on_ground, {"g": 9.81},
                                  events=Event(hits_ground, terminal=True, direction=0)).t[-1],
             tension=tension, theta=theta, thetadot=thetadot, energy=energy,
             amplitudes=amplitudes, simulated=simulated,
             dp_t=dp_t, dp_z=dp_run.z, dp_energy=dp_energy, dp_separation=dp_separation,
             small_separation=small_separation, lyapunov=lyapunov)
print(_json.dumps({k: np.asarray(v, dtype=float).tolist() for k, v in _vals.items()}))
"""


@pytest.fixture(scope="module")
def run():
    return execute_with_probe(NB, PROBE)


def _code_cells(nb):
    return [c for c in nb.cells if c.cell_type == "code"]


@pytest.mark.slow
def test_the_notebook_runs_top_to_bottom_in_under_a_minute(run):
    elapsed, nb, _ = run
    assert elapsed < 60.0, f"took {elapsed:.1f} s"
    errors = [o for c in _code_cells(nb) for o in c.outputs if o.output_type == "error"]
    assert not errors
    # The explorer cell really displayed the widget and the animation cell really produced its player
    # (both are skipped only by the sealed grader).
    widget = [o for c in _code_cells(nb) if "pendulum_explorer(" in c.source for o in c.outputs
              if o.output_type == "execute_result"]
    assert widget and "PendulumExplorer" in widget[0]["data"]["text/plain"]
    anim = [o for c in _code_cells(nb) if "FuncAnimation(" in c.source for o in c.outputs
            if o.output_type == "execute_result"]
    assert anim and "<script" in anim[0]["data"]["text/html"]
    # Every check cell ran its check and passed (the source notebook holds the solutions).
    for cell in _code_cells(nb):
        if cell.metadata.get("nbgrader", {}).get("grade"):
            html = "".join(o.get("data", {}).get("text/html", "") for o in cell.outputs)
            assert "every check passed" in html, cell.metadata["nbgrader"]["grade_id"]


@pytest.mark.slow
def test_validate_finds_full_marks_zero_for_stubs_and_every_misconception_penalised():
    findings = validate([A])
    bad = [f"{f.subject}: {f.expectation}: {f.detail}" for f in findings if not f.ok]
    assert not bad, "\n".join(bad)
    for ex in registry.by_assignment(A):
        assert any(f.subject == ex.id and f.expectation == "solution scores full marks" for f in findings)
    assert sum(f.expectation == "misconception loses points" for f in findings) >= 23


def test_no_reference_module_is_imported_outside_demonstration_cells():
    nb = nbformat.read(NB, as_version=4)
    for cell in _code_cells(nb):
        skipped = "dyncourse:skip" in cell.metadata.get("tags", [])
        for mod in REFERENCE_MODULES:
            if mod in cell.source:
                assert skipped and mod == "widgets", f"cell {cell.id} imports {mod}"
    setup = _code_cells(nb)[0]
    assert setup.metadata["nbgrader"]["grade_id"] == "setup" and setup.metadata["nbgrader"]["locked"]
    assert "from dyncourse import Event, simulate" in setup.source


def test_points_in_the_introduction_match_the_registry_and_add_up():
    nb = nbformat.read(NB, as_version=4)
    intro = nb.cells[0].source
    table = {name: int(pts) for name, pts in re.findall(r"\| `(\w+)\([^`]*\)` \| (\d+) \|", intro)}
    exercises = {ex.function: ex.points for ex in registry.by_assignment(A)}
    assert table == exercises
    graded = [c.metadata["nbgrader"] for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade")]
    total = sum(m["points"] for m in graded)
    assert f"**total** | **{total:g}**" in intro
    # Most of the automatic points go to the derived exercise, not to typing a formula given in the text.
    derived = exercises["double_pendulum_rhs"] + exercises["double_pendulum_energy"]
    assert derived > sum(exercises.values()) - derived


def test_solution_cells_use_only_setup_names_and_earlier_solutions():
    nb = nbformat.read(NB, as_version=4)
    namespace: dict = {}
    exec(_code_cells(nb)[0].source, namespace)  # the setup cell
    for cell in _code_cells(nb):
        meta = cell.metadata.get("nbgrader", {})
        if not meta.get("solution"):
            continue
        name = meta["grade_id"][len("solution_"):]
        exec(cell.source, namespace)  # a NameError later would show in the checks below
        ex = registry.get(name)
        cases = ex.make_cases(11)
        result = judge(ex, cases, run_locally(namespace[name], cases), figure=False)
        assert result.score == ex.points, result.text()


@pytest.mark.slow
def test_the_worked_examples_agree_with_independent_physics(run):
    _, _, v = run
    assert v["rank"] == 2
    # Cart-pendulum: the 3x3 solve against the Lagrange equations solved by hand for the accelerations,
    # (M + m sin^2) xdd = F + m sin (g cos + l thd^2), l thdd = -g sin - cos xdd.
    M, m, l, g, F, th, thd = 2.0, 0.3, 1.0, 9.81, 1.0, 0.4, 1.2
    s, c = math.sin(th), math.cos(th)
    xdd = (F + m * s * (g * c + l * thd**2)) / (M + m * s**2)
    thdd = (-g * s - c * xdd) / l
    tension = m * (M * (g * c + l * thd**2) - F * s) / (M + m * s**2)
    np.testing.assert_allclose(v["cart"], [xdd, thdd, tension], rtol=1e-12)
    # Drag-free baseball from 1 m at 45 m/s, 35 degrees: closed-form landing time and range.
    vy = 45 * math.sin(math.radians(35))
    t_hit = (vy + math.sqrt(vy**2 + 2 * 9.81)) / 9.81
    assert math.isclose(v["t_hit"], t_hit, rel_tol=1e-8)
    assert math.isclose(v["x_hit"], 45 * math.cos(math.radians(35)) * t_hit, rel_tol=1e-8)
    # From the ground with direction 0 the terminal event fires at t = 0.
    assert v["ground_stop"] == 0.0
    # The guide's release from the horizontal: T = m g (3 cos(theta) - 2 cos(theta0)), 3 m g at the bottom.
    mg = 0.3 * 9.81
    np.testing.assert_allclose(v["tension"], 3 * mg * np.cos(v["theta"]), atol=1e-7 * mg)
    assert 2.999 * mg < max(v["tension"]) <= 3 * mg * (1 + 1e-9)
    assert np.ptp(v["energy"]) < 1e-8 * mg
    # Simulated periods against the elliptic integral (scipy's ellipk takes m = sin^2(theta0/2)).
    amplitudes = np.asarray(v["amplitudes"])
    exact = 4 * math.sqrt(1 / 9.81) * ellipk(np.sin(amplitudes / 2) ** 2)
    np.testing.assert_allclose(v["simulated"], exact, rtol=1e-8)


def test_the_elliptic_integral_the_notebook_teaches_is_the_period_integral():
    # T = 4 int_0^theta0 dtheta / sqrt(2 (g/l)(cos theta - cos theta0)) = 4 sqrt(l/g) K(sin^2(theta0/2)).
    g, l = 9.81, 1.0
    for theta0 in (0.3, math.pi / 2, 2.8):
        integral, _ = quad(lambda th, a=theta0: 1 / math.sqrt(2 * g / l * (math.cos(th) - math.cos(a))), 0,
                           theta0, limit=200)
        by_ellipk = 4 * math.sqrt(l / g) * ellipk(math.sin(theta0 / 2) ** 2)
        assert math.isclose(4 * integral, by_ellipk, rel_tol=1e-7)


def _period_by(method, rtol, atol):
    def period(theta0, p):
        def at_rest(t, z, p):
            return z[1]

        t_max = 2 * math.pi * math.sqrt(p["l"] / p["g"]) / math.cos(abs(theta0) / 2)
        run = simulate(lambda t, z, q: [z[1], -q["g"] / q["l"] * np.sin(z[0])], (0, t_max), [theta0, 0.0], p,
                       events=Event(at_rest, terminal=True, direction=1 if theta0 > 0 else -1),
                       method=method, rtol=rtol, atol=atol)
        return 2 * run.t_events["at_rest"][0]

    return period


@pytest.mark.parametrize(("method", "rtol", "atol", "full"), [
    ("RK45", 1e-8, 1e-10, True),  # ode45 with a sensible tolerance: accepted
    ("LSODA", 1e-9, 1e-11, True),
    ("RK45", 1e-3, 1e-6, False),  # the default tolerances: not accurate enough, and the check says so
])
def test_period_check_accepts_accurate_simulations_and_rejects_default_tolerances(method, rtol, atol, full):
    # This solution keeps the sign of theta0 and flips the event direction instead of taking |theta0|.
    ex = registry.get("pendulum_period")
    cases = ex.make_cases(5)
    result = judge(ex, cases, run_locally(_period_by(method, rtol, atol), cases), figure=False)
    assert (result.score == ex.points) is full, result.text()


def test_the_closed_form_period_passes_and_an_array_returning_rhs_passes():
    ex = registry.get("pendulum_period")
    cases = ex.make_cases(3)

    def by_ellipk(theta0, p):
        return 4 * math.sqrt(p["l"] / p["g"]) * float(ellipk(math.sin(theta0 / 2) ** 2))

    assert judge(ex, cases, run_locally(by_ellipk, cases), figure=False).score == ex.points
    rhs = registry.get("pendulum_rhs")
    cases = rhs.make_cases(3)

    def as_array(t, z, p):
        return np.array([z[1], -p["g"] / p["l"] * np.sin(z[0])])

    assert judge(rhs, cases, run_locally(as_array, cases), figure=False).score == rhs.points


# The double pendulum's equations are the student's to derive: the text states none of their forms.
DERIVED_FORMS = (r"m_1 + m_2\sin^2", r"m_1+m_2\sin^2", "m1 + m2 * s**2", r"2m_1 + m_2 - m_2\cos", r"\cos(2",
                 "-(m1 + m2) * g * math.sin(th1)", r"(m_1 + m_2) l_1^2", r"m_2 l_1 l_2\cos")


def test_the_double_pendulum_equations_are_not_stated_outside_the_solution_cells():
    nb = nbformat.read(NB, as_version=4)
    for cell in nb.cells:
        if cell.metadata.get("nbgrader", {}).get("solution"):
            continue
        text = cell.source.replace(" ", "")
        for form in DERIVED_FORMS:
            assert form.replace(" ", "") not in text, f"cell {cell.id} states {form!r}"
    graded = {c.metadata["nbgrader"]["grade_id"] for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade")}
    assert {"test_double_pendulum_rhs", "test_double_pendulum_energy", "answer_chaos"} <= graded


@pytest.mark.slow
def test_the_double_pendulum_cells_agree_with_the_verified_reference(run):
    # The notebook's run (the solution's rhs) against course.double_pendulum, which tests/course checks
    # against a sympy Lagrangian; energy conserved; twin starts 1e-9 apart separate, small swings do not.
    from course.double_pendulum import double_pendulum_energy, double_pendulum_rhs

    _, _, v = run
    p = {"m1": 1.0, "m2": 1.0, "l1": 1.0, "l2": 1.0, "g": 9.81}
    t = np.asarray(v["dp_t"])
    ref = simulate(double_pendulum_rhs, (0.0, 20.0), np.radians([120.0, 120.0, 0.0, 0.0]), p, t_eval=t,
                   method="DOP853", rtol=1e-12, atol=1e-13)
    early = t <= 5.0
    np.testing.assert_allclose(np.asarray(v["dp_z"])[early], ref.z[early], atol=1e-6)
    energy = np.asarray(v["dp_energy"])
    assert energy[0] == pytest.approx(double_pendulum_energy(ref.z[0], p)) == pytest.approx(1.5 * 9.81)
    assert np.ptp(energy) < 1e-8 * 2 * 9.81 * 2
    sep, small = np.asarray(v["dp_separation"]), np.asarray(v["small_separation"])
    assert sep[0] == pytest.approx(1e-9, rel=1e-3) and sep.max() > 0.5
    assert small.max() < 1e-7
    assert 0.5 < v["lyapunov"] < 5.0

"""07-harmonic-response: the notebook runs, grades as its author means, and its worked examples are right."""

from __future__ import annotations

import cmath
import math
import re

import control
import nbformat
import numpy as np
import pytest
from notebook_probe import execute_with_probe
from scipy.linalg import expm
from scipy.optimize import brentq

from autograder import registry
from autograder.checks import judge, reference_values, run_locally
from autograder.misconceptions import catalogue
from autograder.nbgrader_course import COURSE_ROOT
from autograder.validate import validate

A = "07-harmonic-response"
NB = COURSE_ROOT / "source" / A / f"{A}.ipynb"
# Every course module that holds a reference, and the widgets (demonstration cells only).
REFERENCE_MODULES = [*sorted({ex.reference.split(":")[0] for ex in registry.all_exercises().values()}), "widgets"]

# Appended to a copy of the notebook: report the worked examples' numbers as JSON.
PROBE = """
import json as _json
_settle = {}
for _z in (0.8, 1.0, 1.5):
    _x = free_response(t_settle, 1.0, 0.0, m, _z * 2.0 * math.sqrt(k * m), k)
    _settle[str(_z)] = float(t_settle[np.nonzero(np.abs(_x) > 0.02)[0][-1] + 1])
_vals = dict(wn=natural_frequency(m, k), zeta=damping_ratio(m, c, k), X=X_ex, phi=phi_ex, worst=worst,
             cross=x_cross, t_cross=t_cross, forced=forced.z[:, 0], t_forced=t_forced,
             resonance=run_res.z[:, 0], t_res=t_res, t_event=throw.t_events["through_equilibrium"][0],
             guide_at_1=guide_two_exponentials(t_check, 1.0, 0.0, 1.0, 4.0, 4.0))
_vals.update(zetas_settle=zetas_settle, ts2=t_s[0.02], ts5=t_s[0.05], v0_needed=v0_needed, lam=lam,
             t_unstable=t_unstable, x_unstable=x_unstable, x_unstable_sim=runs[-4.0].z[:, 0],
             est=[zeta_est, wd_est], bench=[zeta_true, wn_true], wn_phase=wn_phase, zeta_band=zeta_band,
             measured_tr=measured_tr)
_out = {k_: np.asarray(v_, dtype=float).tolist() for k_, v_ in _vals.items()}
_out["settle"] = _settle
print(_json.dumps(_out))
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
    widget = [o for c in _code_cells(nb) if "damping_explorer(" in c.source for o in c.outputs
              if o.output_type == "execute_result"]
    assert widget and "DampingExplorer" in widget[0]["data"]["text/plain"]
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
    assert sum(f.expectation == "misconception loses points" for f in findings) >= 20


def test_no_reference_module_is_imported_outside_demonstration_cells():
    nb = nbformat.read(NB, as_version=4)
    for cell in _code_cells(nb):
        skipped = "dyncourse:skip" in cell.metadata.get("tags", [])
        for mod in REFERENCE_MODULES:
            if mod in cell.source:
                assert skipped and mod == "widgets", f"cell {cell.id} imports {mod}"
    setup = _code_cells(nb)[0]
    assert setup.metadata["nbgrader"]["grade_id"] == "setup" and setup.metadata["nbgrader"]["locked"]


def test_points_in_the_introduction_match_the_registry_and_add_up():
    nb = nbformat.read(NB, as_version=4)
    intro = nb.cells[0].source
    rows = re.findall(r"\| Exercise \d \| (.+?) \| ([\d +]+) \|", intro)
    table = {}
    for names, pts in rows:
        for name, p in zip(re.findall(r"`(\w+)\(", names), pts.split("+"), strict=True):
            table[name] = int(p)
    exercises = {ex.function: ex.points for ex in registry.by_assignment(A)}
    assert table == exercises
    graded = [c.metadata["nbgrader"] for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade")]
    total = sum(m["points"] for m in graded)
    assert f"**total** | **{total:g}**" in intro


def test_solution_cells_use_only_setup_names_and_earlier_solutions():
    nb = nbformat.read(NB, as_version=4)
    namespace: dict = {}
    exec(_code_cells(nb)[0].source, namespace)  # the setup cell
    for cell in _code_cells(nb):
        meta = cell.metadata.get("nbgrader", {})
        if not meta.get("solution"):
            continue
        name = meta["grade_id"][len("solution_"):]
        exec(cell.source, namespace)
        ex = registry.get(name)
        cases = ex.make_cases(11)
        result = judge(ex, cases, run_locally(namespace[name], cases), figure=False)
        assert result.score == ex.points, result.text()


@pytest.mark.slow
def test_the_worked_examples_agree_with_independent_physics(run):
    _, _, v = run
    assert v["wn"] == 2.0 and math.isclose(v["zeta"], 0.1, rel_tol=1e-15)
    # The example's steady state from python-control: the frequency response of 1/(s^2 + 0.4 s + 4) at 1.5.
    resp = control.frequency_response(control.tf([1.0], [1.0, 0.4, 4.0]), [1.5])
    assert math.isclose(v["X"], float(resp.magnitude.ravel()[0]), rel_tol=1e-12)
    assert math.isclose(v["phi"], -float(resp.phase.ravel()[0]), rel_tol=1e-12)
    # Free response against the simulation (inside the notebook) and the forced run against expm of the
    # augmented linear system [x, v, cos, sin]: x' = v, v' = F0 cos - c v - k x, cos' = -w sin, sin' = w cos.
    assert v["worst"] < 1e-8
    w = 1.5
    aug = np.array([[0, 1, 0, 0], [-4.0, -0.4, 1.0, 0], [0, 0, 0, -w], [0, 0, w, 0]])
    exact = [(expm(aug * t) @ [0.0, 0.0, 1.0, 0.0])[0] for t in v["t_forced"][::50]]
    np.testing.assert_allclose(v["forced"][::50], exact, atol=1e-8)
    # Undamped resonance from rest: x = F0 t sin(wn t) / (2 m wn).
    t = np.asarray(v["t_res"])
    np.testing.assert_allclose(v["resonance"], t * np.sin(2 * t) / 4, atol=1e-7)
    # Critically damped, x0 = 1, v0 = -5: one zero, at t = 1/3 s, and negative after it.
    x, t = np.asarray(v["cross"]), np.asarray(v["t_cross"])
    assert np.all(x[t < 1 / 3 - 1e-9] > 0) and np.all(x[t > 1 / 3 + 1e-9] < 0)
    assert math.isclose(v["t_event"], 1 / 3, rel_tol=1e-8)
    # The guide's two-exponential formula at zeta = 1 divides by zero.
    assert np.all(np.isnan(v["guide_at_1"]))
    # 2 % settling from rest: for zeta = 1 the root of (1 + u) e^(-u) = 0.02, u = wn t; zeta = 0.8 is faster.
    u = brentq(lambda s: (1 + s) * math.exp(-s) - 0.02, 1.0, 20.0)
    assert math.isclose(v["settle"]["1.0"] * 2.0, u, abs_tol=2e-3)
    assert v["settle"]["0.8"] < v["settle"]["1.0"] < v["settle"]["1.5"]


@pytest.mark.slow
def test_the_corrected_numbers_agree_with_independent_physics(run):
    """Issue 11: the best damping ratio for settling, the heavy throw, k < 0, the measured-data estimates."""
    _, _, v = run
    wn = 2.0
    zetas = np.asarray(v["zetas_settle"])
    for key, band in (("ts2", 0.02), ("ts5", 0.05)):
        ts = wn * np.asarray(v[key])  # omega_n t_s
        # Independent: the single overshoot of a release from rest, exp(-zeta pi / sqrt(1 - zeta^2)), equals the band.
        star = brentq(lambda z, b=band: math.exp(-z * math.pi / math.sqrt(1 - z * z)) - b, 0.1, 0.99)
        assert abs(zetas[np.argmin(ts)] - star) < 0.004
        # zeta = 1: (1 + u) e^(-u) = band.
        u = brentq(lambda s, b=band: (1 + s) * math.exp(-s) - b, 1.0, 20.0)
        assert ts[np.argmin(np.abs(zetas - 1.0))] == pytest.approx(u, abs=3e-3)
    assert round(brentq(lambda z: math.exp(-z * math.pi / math.sqrt(1 - z * z)) - 0.02, 0.1, 0.99), 2) == 0.78
    assert round(brentq(lambda z: math.exp(-z * math.pi / math.sqrt(1 - z * z)) - 0.05, 0.1, 0.99), 2) == 0.69
    ts2 = wn * np.asarray(v["ts2"])
    crit = ts2[np.argmin(np.abs(zetas - 1.0))]
    slow = (zetas >= 0.56) & (zetas <= 0.73)
    assert np.all(ts2[slow] > crit)  # "zeta = 0.56 to 0.73 settle no faster than zeta = 1"
    # The c = 10 throw: a crossing needs v0 < -(zeta wn + gamma) x0 = -(5 + sqrt(21)) m/s.
    assert v["v0_needed"] == pytest.approx(-(5 + math.sqrt(21)), rel=1e-12)
    assert v["v0_needed"] == pytest.approx(-9.58, abs=5e-3)
    # k = -4: the roots of s^2 + 0.4 s - 4 and the divergence, from the matrix exponential.
    assert v["lam"] == pytest.approx([-0.2 + math.sqrt(4.04), -0.2 - math.sqrt(4.04)], rel=1e-12)
    a = np.array([[0.0, 1.0], [4.0, -0.4]])
    t = np.asarray(v["t_unstable"])
    exact = [(expm(a * ti) @ [0.01, 0.0])[0] for ti in t[::50]]
    np.testing.assert_allclose(v["x_unstable"][::50], exact, rtol=1e-9)
    np.testing.assert_allclose(v["x_unstable_sim"][::50], exact, rtol=1e-6)
    # The bench record (zeta 0.08, omega_n 7.5): the estimate is within the 2 % the exercise allows.
    zeta_b, wn_b = v["bench"]
    assert v["est"][0] == pytest.approx(zeta_b, rel=0.02)
    assert v["est"][1] == pytest.approx(wn_b * math.sqrt(1 - zeta_b**2), rel=0.02)
    # The sweep: 90 degrees at omega_n = sqrt(150); the half-power bandwidth near 2 zeta omega_n.
    assert v["wn_phase"] == pytest.approx(math.sqrt(150.0), rel=5e-3)
    assert v["zeta_band"] == pytest.approx(3.0 / (2 * math.sqrt(600.0)), rel=0.15)
    # Base excitation at zeta = 0.1, r = 2.5, simulated: |(c s + k) / (m s^2 + c s + k)| at s = i omega.
    resp = control.frequency_response(control.tf([0.4, 4.0], [1.0, 0.4, 4.0]), [5.0])
    assert v["measured_tr"] == pytest.approx(float(np.ravel(resp.magnitude)[0]), rel=1e-4)


def test_the_wrong_statements_are_gone_and_the_transmissibility_is_left_to_derive():
    nb = nbformat.read(NB, as_version=4)
    text = "\n".join(c.source for c in nb.cells)
    public = "\n".join(c.source.split("### BEGIN SOLUTION")[0] + c.source.split("### END SOLUTION")[-1]
                       if "### BEGIN SOLUTION" in c.source else c.source for c in nb.cells)
    assert "only just fails" not in text and "0.7 to 0.8" not in public  # the rubric quotes it as a 0
    answer = next(c.source for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade_id") == "answer_settling")
    assert "0.78" in answer and "0.69" in answer
    # Outside the solution region, no form of |X/Y| that gives the answer away.
    for formula in ("1 + (2\\zeta r)^2", "1 + 4\\zeta^2 r^2", "(1 + 2i zeta r)", "1.0, 2.0 * zeta * r"):
        assert formula not in public, formula


def _free_by_expm(t, x0, v0, m, c, k):
    """An independent correct answer: the state-transition matrix of the first-order system."""
    a = np.array([[0.0, 1.0], [-k / m, -c / m]])
    return np.array([(expm(a * ti) @ [x0, v0])[0] for ti in np.asarray(t, dtype=float)])


def _steady_by_complex(m, c, k, F0, omega):
    h = F0 / complex(k - m * omega**2, c * omega)
    return abs(h), -cmath.phase(h)


def _rhs_by_matrix(t, z, p):
    a = np.array([[0.0, 1.0], [-p["k"] / p["m"], -p["c"] / p["m"]]])
    return a @ np.asarray(z) + np.array([0.0, p["F0"] * np.cos(p["omega"] * t) / p["m"]])


@pytest.mark.parametrize(("function", "answer"), [
    ("free_response", _free_by_expm),
    ("steady_state_amplitude_phase", _steady_by_complex),
    ("mck_rhs", _rhs_by_matrix),
    ("natural_frequency", lambda m, k: np.sqrt(k / m)),
])
def test_other_correct_implementations_earn_full_marks(function, answer):
    ex = registry.get(function)
    cases = ex.make_cases(4)
    result = judge(ex, cases, run_locally(answer, cases), figure=False)
    assert result.score == ex.points, result.text()


def test_the_samplers_reach_every_damping_case_and_the_references_agree_with_the_roots():
    ex = registry.get("damping_type")
    cases = [c for c in ex.make_cases(0) if c.group == "sampled"]
    kinds = reference_values(ex, cases)
    assert set(kinds) == {"undamped", "underdamped", "critically damped", "overdamped"}
    for case, kind in zip(cases, kinds, strict=True):
        m, c, k = case.args
        roots = np.roots([m, c, k])
        if kind == "critically damped":
            assert abs(roots[0] - roots[1]) <= 1e-6 * abs(roots[0])
        elif kind == "overdamped":
            assert np.all(np.abs(roots.imag) == 0) and np.all(roots.real < 0)
        elif kind == "underdamped":
            assert np.all(roots.imag != 0) and np.all(roots.real < 0)
        else:
            assert np.allclose(roots.real, 0.0, atol=1e-12)
    free = registry.get("free_response")
    sampled = [c.args for c in free.make_cases(0) if c.group == "sampled"]
    zetas = [c / (2 * math.sqrt(k * m)) for _, _, _, m, c, k in sampled]
    assert 0.0 in zetas and 1.0 in zetas and max(zetas) > 1.0


def test_the_guide_formula_misconception_fails_only_where_the_roots_meet():
    ex = registry.get("free_response")
    cases = ex.make_cases(2)
    mis = next(m for m in catalogue()[ex.id] if m.name.startswith("x = c1 e^(lambda1 t)"))
    result = judge(ex, cases, run_locally(mis.implementation, cases), figure=False)
    assert 0 < result.score < ex.points
    assert "not a finite number" in result.message

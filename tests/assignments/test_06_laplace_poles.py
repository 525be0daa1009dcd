"""Assignment 06-laplace-poles: the notebook runs, grades as meant, and says true things.

Independent truths used here: sympy (transforms, inverses, ODE solutions), scipy.signal (impulse responses,
residues), numpy root finding, and correct implementations written differently from the reference.
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

import control
import nbformat
import numpy as np
import pytest
import scipy.signal as sig
import sympy as sp

from autograder import registry
from autograder.authoring import SKIP_TAG
from autograder.checks import judge, run_locally
from autograder.public_checks import PUBLIC_SEED
from dyncourse import simulate
from dyncourse.exercise import case_json as _case_json
from dyncourse.values import decode_arg

A = "06-laplace-poles"
FOLDER = Path(__file__).resolve().parents[2] / "assignments" / "source" / A
NOTEBOOK = FOLDER / f"{A}.ipynb"
SEEDS = (PUBLIC_SEED, 7, 11)

# Wrong answers that keep a biproper D make python-control warn; the warning is about them, not a failure.
pytestmark = pytest.mark.filterwarnings("ignore:System has direct feedthrough:UserWarning")


def _cells():
    return nbformat.read(NOTEBOOK, as_version=4).cells


def _solutions() -> dict:
    """The notebook's setup cell and solution cells, run in a fresh namespace."""
    ns: dict = {}
    for cell in _cells():
        grade_id = cell.metadata.get("nbgrader", {}).get("grade_id", "")
        if cell.cell_type == "code" and (grade_id == "setup" or grade_id.startswith("solution_")):
            exec(compile(cell.source, grade_id, "exec"), ns)
    return ns


def _full_marks(name: str, fn) -> list[str]:
    """Messages of every seed on which ``fn`` does not earn full marks for exercise ``name``."""
    ex = registry.get(name)
    bad = []
    for seed in SEEDS:
        cases = ex.make_cases(seed)
        result = judge(ex, cases, run_locally(fn, cases), seed=seed, figure=False)
        if result.score < result.max_score:
            bad.append(f"seed {seed}: {result.message}")
    return bad


def _score(name: str, fn, seed: int = PUBLIC_SEED):
    ex = registry.get(name)
    cases = ex.make_cases(seed)
    return judge(ex, cases, run_locally(fn, cases), seed=seed, figure=False)


def seed_f(t):
    return 2 * np.exp(-2 * t) * np.cos(t) - 3 * np.exp(-2 * t) * np.sin(t)


# --- the notebook as a whole ---------------------------------------------------------------------------


@pytest.mark.slow
def test_the_source_notebook_runs_top_to_bottom_in_under_a_minute():
    from nbclient import NotebookClient

    nb = nbformat.read(NOTEBOOK, as_version=4)
    start = time.perf_counter()
    NotebookClient(nb, timeout=120, kernel_name="python3", resources={"metadata": {"path": str(FOLDER)}}).execute()
    elapsed = time.perf_counter() - start
    assert elapsed < 60.0, f"the notebook took {elapsed:.1f} s"
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.output_type == "error"]
    assert not errors
    text = "\n".join(o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.outputs)
    # The printed comparisons of the worked example (simulation, residues, impulse response) are tiny.
    for label in ("simulated x - f(t)", "sum r e^(p t) - f(t)", "g - f(t)", "g - simulated x"):
        line = next(ln for ln in text.splitlines() if label in ln)
        assert float(line.rsplit("=", 1)[1]) < 1e-8, line
    # The simulation event finds the struck mass back at x = 0 every damped half-period pi/omega_d.
    for label in ("first downward crossing", "time between crossings"):
        line = next(ln for ln in text.splitlines() if ln.startswith(label))
        got, want = (float(x.split()[0]) for x in (line[len(label):], line.rsplit("=", 1)[1]))
        assert got == pytest.approx(want, abs=1e-6), line


@pytest.mark.slow
def test_validate_finds_every_expectation_holds():
    from autograder.validate import validate

    findings = validate([A])
    bad = [f for f in findings if not f.ok]
    assert not bad, "\n".join(f"{f.subject}: {f.expectation}: {f.detail}" for f in bad)
    kinds = {f.expectation for f in findings}
    assert {"solution scores full marks", "released stub scores zero", "misconception loses points"} <= kinds
    graded = {f.subject for f in findings if f.expectation == "solution scores full marks"}
    assert graded == {ex.id for ex in registry.by_assignment(A)}
    # Every catalogued mistake is also named in the feedback, not only penalised.
    assert all("recognised by name" in f.detail for f in findings if f.expectation == "misconception loses points")


def test_notebook_structure():
    cells = _cells()
    code_cells = [c for c in cells if c.cell_type == "code"]
    setup = code_cells[0]
    assert setup.metadata["nbgrader"]["grade_id"] == "setup" and setup.metadata["nbgrader"]["locked"]
    for name in ("import math", "import numpy as np", "import matplotlib.pyplot as plt", "import control",
                 "from dyncourse import Event, simulate"):
        assert name in setup.source
    # No cell reaches for the reference answers; widget and sympy cells are demonstrations.
    for c in code_cells:
        assert "course.laplace" not in c.source and "course.vibration" not in c.source
        if "widgets" in c.source or "sympy" in c.source:
            assert SKIP_TAG in c.metadata.get("tags", []), c.source[:60]
    # The introduction's total is the graded cells' (that they carry the declared points is test_course's).
    points = [c.metadata["nbgrader"]["points"] for c in cells if c.metadata.get("nbgrader", {}).get("grade")]
    assert f"**{sum(points):g} points**" in cells[0].source
    assert any("pole_zero_plotter()" in c.source for c in code_cells)


def test_the_pole_to_damping_inversion_is_left_to_derive_before_the_exercise():
    cells = _cells()
    check = next(i for i, c in enumerate(cells)
                 if c.metadata.get("nbgrader", {}).get("grade_id") == "test_damping_from_pole")
    before = "\n".join(c.source for c in cells[:check] if "### BEGIN SOLUTION" not in c.source)
    after = "\n".join(c.source for c in cells[check + 1:])
    for formula in ("\\omega_n = |s|", "\\zeta = -\\frac{\\operatorname{Re}s}{|s|}", "-\\operatorname{Re}s/|s|"):
        assert formula not in before, formula
    assert "\\omega_n = |s|" in after  # and it is explained once the check has run


def test_the_overshoot_is_left_to_derive_before_the_exercise():
    cells = _cells()
    check = next(i for i, c in enumerate(cells)
                 if c.metadata.get("nbgrader", {}).get("grade_id") == "test_step_overshoot")
    before = "\n".join(c.source for c in cells[:check] if "### BEGIN SOLUTION" not in c.source)
    after = "\n".join(c.source for c in cells[check + 1:])
    # (t = pi/omega_d is stated before, as the impulse response's zero crossing; the peak value is not.)
    for formula in ("M = e^", "e^{\\pi\\sigma", "\\sqrt{1 - \\zeta^2}}\\right)"):
        assert formula not in before, formula
    assert "M = e^{\\pi\\sigma/\\omega_d}" in after  # and it is explained once the check has run


# --- the notebook's worked example and claims against independent truth --------------------------------


def test_the_guide_example_is_the_released_mass_the_notebook_says():
    t = sp.symbols("t", nonnegative=True)
    x = sp.Function("x")
    sol = sp.dsolve(x(t).diff(t, 2) + 4 * x(t).diff(t) + 5 * x(t), x(t),
                    ics={x(0): 2, x(t).diff(t).subs(t, 0): -7})
    f = 2 * sp.exp(-2 * t) * sp.cos(t) - 3 * sp.exp(-2 * t) * sp.sin(t)
    assert sp.simplify(sol.rhs - f) == 0


def test_the_notebook_solutions_on_the_guide_example():
    ns = _solutions()
    poles, zeros = ns["poles_and_zeros"]([2.0, 1.0], [1.0, 4.0, 5.0])
    s = sp.symbols("s")
    exact_poles = [complex(r) for r in sp.solve(s**2 + 4 * s + 5, s)]
    assert np.allclose(np.sort_complex(poles), np.sort_complex(exact_poles), atol=1e-12)
    assert np.allclose(zeros, [-0.5], atol=1e-12)
    zeta, wn = ns["damping_from_pole"](-2 + 1j)
    assert zeta == pytest.approx(2 / math.sqrt(5), rel=1e-12) and wn == pytest.approx(math.sqrt(5), rel=1e-12)
    t = np.linspace(0.0, 8.0, 401)
    np.testing.assert_allclose(ns["impulse_response"]([2.0, 1.0], [1.0, 4.0, 5.0], t), seed_f(t), atol=1e-12)
    assert ns["pole_stability"](poles) == "stable"
    G = ns["mck_transfer_function"](2.0, 0.8, 8.0)
    assert complex(G(1j)) == pytest.approx(1 / (8.0 - 2.0 + 0.8j), rel=1e-12)


def test_the_written_answers_model_facts():
    s, t = sp.symbols("s t", positive=True)
    F = (2 * s + 1) / (s**2 + 4 * s + 5)
    assert F.subs(s, -3) == sp.Rational(-5, 2)
    f2 = sp.inverse_laplace_transform((2 * s - 1) / (s**2 + 4 * s + 5), s, t)
    assert sp.simplify(f2 - (2 * sp.exp(-2 * t) * sp.cos(t) - 5 * sp.exp(-2 * t) * sp.sin(t))) == 0
    assert sp.diff(f2, t).subs(t, 0) == -9
    w = np.logspace(-2, 2, 500)
    m1 = control.frequency_response(control.tf([2, 1], [1, 4, 5]), w).magnitude
    m2 = control.frequency_response(control.tf([2, -1], [1, 4, 5]), w).magnitude
    np.testing.assert_allclose(m1, m2, rtol=1e-12)


def test_the_frequency_response_claims():
    w = np.logspace(-2, 2, 4001)
    fr = control.frequency_response(control.tf([2.0, 1.0], [1.0, 4.0, 5.0]), w)
    i = int(np.argmax(fr.magnitude))
    assert fr.magnitude[0] == pytest.approx(0.2, rel=1e-3)
    assert fr.magnitude[i] == pytest.approx(0.51, abs=0.01) and 1.8 < w[i] < 2.4
    phase = np.degrees(np.unwrap(fr.phase))
    assert np.max(phase) == pytest.approx(23.0, abs=1.0) and 0.5 < w[np.argmax(phase)] < 0.7
    # The poles alone give a magnitude that only falls.
    assert np.all(np.diff(control.frequency_response(control.tf([1.0], [1.0, 4.0, 5.0]), w).magnitude) < 0)
    # The lightly damped mass: peak ~ 1/(2 zeta) = 5 times the static 1/k.
    mass = control.frequency_response(control.tf([1.0], [2.0, 0.8, 8.0]), w).magnitude
    assert np.max(mass) / (1 / 8.0) == pytest.approx(1 / (2 * 0.1 * math.sqrt(1 - 0.01)), rel=1e-3)


def test_the_notebook_tolerance_makes_the_rounded_double_pair_repeated_and_on_the_axis():
    # The notebook's rule, |Re p| <= 1e-6 max(1, max|p|), on np.roots of (s^2 + 1)^2 (double roots +/- i).
    r = np.roots([1.0, 0.0, 2.0, 0.0, 1.0])
    tol = 1e-6 * max(1.0, np.max(np.abs(r)))
    assert np.all(np.abs(r.real) <= tol)
    up = np.sort(r[r.imag > 0].imag)
    assert up.size == 2 and np.all(np.abs(up - 1.0) < 1e-7) and up[1] - up[0] <= tol


# --- the exercises accept any correct answer and reject wrong ones --------------------------------------


def _pz_numpy(num, den):
    return list(np.roots(den)), list(np.roots(num))


def _stability_by_sorting(poles):
    p = sorted(np.asarray(poles, dtype=complex), key=lambda z: (z.imag, z.real))
    tol = 1e-6 * max(1.0, max(abs(z) for z in p))
    if any(z.real > tol for z in p):
        return "Unstable"
    axis = [z for z in p if abs(z.real) <= tol]
    if any(abs(a - b) <= tol for a, b in zip(axis, axis[1:], strict=False)):
        return "unstable"
    return "marginally_stable" if axis else "STABLE"


def _damping_by_angle(s):
    return math.cos(math.pi - abs(np.angle(s))), math.hypot(s.real, s.imag)


def _impulse_scipy(num, den, t):
    num, den = np.asarray(num, float), np.asarray(den, float)
    if num.size == den.size:
        _, num = np.polydiv(num, den)
    return sig.impulse((num, den), T=t)[1]


def _impulse_simulated(num, den, t):
    num, den = np.asarray(num, float), np.asarray(den, float)
    if num.size == den.size:
        _, num = np.polydiv(num, den)
    A, B, C, _ = sig.tf2ss(num, den)
    res = simulate(lambda _t, z, _p: A @ z, (0.0, float(t[-1])), B[:, 0], {}, t_eval=t, method="DOP853",
                   rtol=1e-11, atol=1e-13)
    return res.z @ C[0]


def _tf_from_s(m, c, k):
    s = control.tf("s")
    return 1 / (m * s**2 + c * s + k)


@pytest.mark.parametrize("name, fn", [
    ("mck_transfer_function", _tf_from_s),
    ("mck_transfer_function", lambda m, c, k: control.tf([1 / m], [1.0, c / m, k / m])),
    ("poles_and_zeros", _pz_numpy),
    ("pole_stability", _stability_by_sorting),
    ("damping_from_pole", _damping_by_angle),
    ("impulse_response", _impulse_scipy),
    ("impulse_response", _impulse_simulated),
], ids=["tf-s", "tf-normalised", "np-roots", "sorting", "angle", "scipy-impulse", "simulate"])
def test_other_correct_implementations_earn_full_marks(name, fn):
    assert not _full_marks(name, fn)


def test_plausible_wrong_answers_lose_points():
    def exact(poles):
        p = np.asarray(poles, complex)
        if np.any(p.real > 0):
            return "unstable"
        axis = p[p.real == 0]
        if len(set(axis.tolist())) < axis.size:
            return "unstable"
        return "marginally stable" if axis.size else "stable"

    # An exact on-axis test (Re p == 0) calls a pair rounded 2e-12 off the axis unstable.
    r = _score("pole_stability", exact)
    assert r.score < r.max_score and "2.e-12+2.j" in r.message

    # Summing r e^(p t) over residues without the t e^(p t) term of a repeated pole.
    def residues_only(num, den, t):
        res, p, _ = sig.residue(num, den)
        return np.real(sum(ri * np.exp(pi * t) for ri, pi in zip(res, p, strict=True)))

    assert _score("impulse_response", residues_only).score < 3
    # Keeping the feedthrough: a biproper system's samples are those of its strictly proper part.
    assert _score("impulse_response", lambda n, d, t: sig.impulse((n, d), T=t)[1] + (
        n[0] / d[0] if len(n) == len(d) else 0.0)).score < 3
    # Cancelling the common factor of (s + 1)/((s + 1)(s + 2)).
    def cancelled(num, den):
        sys = control.minreal(control.tf(num, den), verbose=False)
        return sys.poles(), sys.zeros()

    assert _score("poles_and_zeros", cancelled).score < 2
    # The sign of zeta dropped: right-half-plane poles would look damped.
    r = _score("damping_from_pole", lambda s: (abs(s.real) / abs(s), abs(s)))
    assert r.score < 1.8 and "s = 0.5+2j" in " ".join(r.details)


# --- the cases themselves ------------------------------------------------------------------------------


def test_sampled_cases_cover_the_domain_the_tasks_promise():
    for seed in SEEDS:
        stab = registry.get("pole_stability")
        classes = [stab.reference_function(*c.args) for c in stab.make_cases(seed) if c.group == "sampled"]
        assert set(classes) == {"stable", "marginally stable", "unstable"}
        for c in registry.get("impulse_response").make_cases(seed):
            num, den, t = c.args
            assert len(num) <= len(den) and t[0] == 0.0 and np.allclose(np.diff(t), t[1] - t[0])
            if c.group == "sampled":
                assert len(num) < len(den) and np.all(np.roots(den).real < -0.2)
                assert 0.4 < np.max(np.abs(_impulse_scipy(num, den, t))) < 6.0
        for c in registry.get("poles_and_zeros").make_cases(seed):
            num, den = c.args
            assert num[0] != 0 and den[0] != 0 and len(num) <= len(den)


def test_complex_arguments_survive_the_trip_into_the_sandbox():
    # Poles travel as JSON (which has no complex type) and must arrive as the same complex numbers.
    for name in ("pole_stability", "damping_from_pole"):
        ex = registry.get(name)
        for case in ex.make_cases(PUBLIC_SEED):
            sent = json.loads(json.dumps(_case_json(case)))
            got = [decode_arg(a) for a in sent["args"]]
            for g, want in zip(got, case.args, strict=True):
                assert type(g) is type(want) or isinstance(g, np.ndarray)
                np.testing.assert_array_equal(np.asarray(g), np.asarray(want))
                assert np.iscomplexobj(g)
            assert "j" in ex.describe_args(case)  # feedback shows the imaginary parts

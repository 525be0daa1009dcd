"""Assignment 02-rotations: the notebook runs, grades as meant, and its solutions and claims hold up.

The truths used here are independent of the course's reference answers: scipy's ``Rotation``, finite
differences of rotation matrices, the closed-form motion at constant body rates, and alternative but
equivalent implementations that must earn full marks.
"""

from __future__ import annotations

import math
import re
import time

import nbformat
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from autograder import registry
from autograder.checks import judge, run_locally
from autograder.nbgrader_course import COURSE_ROOT
from dyncourse import simulate

A = "02-rotations"
FOLDER = COURSE_ROOT / "source" / A
NOTEBOOK = FOLDER / f"{A}.ipynb"
COVERAGE = COURSE_ROOT / "coverage" / f"{A}.md"
RNG = np.random.default_rng(20240202)


def _cells():
    return nbformat.read(NOTEBOOK, as_version=4).cells


@pytest.fixture(scope="module")
def sol():
    """The instructor's solutions: the setup cell and every solution cell, run in one namespace."""
    ns: dict = {}
    for cell in _cells():
        meta = cell.metadata.get("nbgrader", {})
        if cell.cell_type == "code" and (meta.get("grade_id") == "setup" or meta.get("solution")):
            exec(compile(cell.source, f"<{meta.get('grade_id')}>", "exec"), ns)
    return ns


def _active(seq, angles):
    return Rotation.from_euler(seq, angles).as_matrix()


# --------------------------------------------------------------------------------------------------


@pytest.mark.slow
def test_notebook_executes_top_to_bottom_in_under_a_minute():
    from nbclient import NotebookClient

    nb = nbformat.read(NOTEBOOK, as_version=4)
    start = time.perf_counter()
    NotebookClient(nb, kernel_name="python3", timeout=120,
                   resources={"metadata": {"path": str(FOLDER)}}).execute()
    elapsed = time.perf_counter() - start
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.output_type == "error"]
    assert not errors
    assert elapsed < 60.0, f"the notebook took {elapsed:.1f} s"
    # The widget cell really made the explorer (it is skipped by the grader, not by a student).
    widget = [c for c in nb.cells if "euler_angle_explorer(" in c.source]
    assert widget and any("EulerAngleExplorer" in o.get("data", {}).get("text/plain", "") for o in widget[0].outputs)


@pytest.mark.slow
def test_validate_solution_full_release_zero_misconceptions_lose_points():
    from autograder.validate import validate

    findings = validate([A])
    bad = [f for f in findings if not f.ok]
    assert not bad, "\n".join(f"{f.subject}: {f.expectation}: {f.detail}" for f in bad)
    kinds = {f.expectation for f in findings}
    assert {"solution scores full marks", "released stub scores zero", "misconception loses points"} <= kinds
    graded = {f.subject for f in findings if f.expectation == "solution scores full marks"}
    assert graded == {ex.id for ex in registry.by_assignment(A)}


def test_single_axis_solutions_are_scipys_active_matrices_transposed(sol):
    for a in RNG.uniform(-7.0, 7.0, 20):
        for name, axis in (("rot1", "x"), ("rot2", "y"), ("rot3", "z")):
            np.testing.assert_allclose(sol[name](a), _active(axis, a).T, atol=1e-14, err_msg=name)


def test_euler_matrix_solutions_agree_with_scipy_intrinsic_sequences(sol):
    for _ in range(50):
        phi, psi = RNG.uniform(-math.pi, math.pi, 2)
        theta = RNG.uniform(0.0, math.pi)
        np.testing.assert_allclose(sol["R313"](phi, theta, psi), _active("ZXZ", [phi, theta, psi]).T, atol=1e-14)
        pitch = RNG.uniform(-math.pi / 2, math.pi / 2)
        np.testing.assert_allclose(sol["R321"](psi, pitch, phi), _active("ZYX", [psi, pitch, phi]).T, atol=1e-14)


def _body_rates_by_finite_differences(seq, angles, rates, h=1e-6):
    """Body angular velocity of the frame whose matrix is scipy's active matrix transposed, moving the
    angles at constant ``rates``: [omega x] = -Cdot C^T for C = inertial-to-body components."""
    angles, rates = np.asarray(angles), np.asarray(rates)
    C = _active(seq, angles).T
    Cdot = (_active(seq, angles + h * rates).T - _active(seq, angles - h * rates).T) / (2 * h)
    W = -Cdot @ C.T
    return np.array([W[2, 1], W[0, 2], W[1, 0]])


@pytest.mark.parametrize("seq, fn, lock", [("ZXZ", "euler313_rates", lambda th: math.sin(th)),
                                            ("ZYX", "euler321_rates", lambda th: math.cos(th))])
def test_rate_solutions_invert_the_angular_velocity_of_scipys_matrices(sol, seq, fn, lock):
    for _ in range(30):
        angles = RNG.uniform(-math.pi, math.pi, 3)
        angles[1] = RNG.uniform(0.2, math.pi - 0.2) if seq == "ZXZ" else RNG.uniform(-1.3, 1.3)
        rates = RNG.normal(0.0, 1.0, 3)
        omega = _body_rates_by_finite_differences(seq, angles, rates)
        np.testing.assert_allclose(sol[fn](angles, omega), rates, atol=1e-7)


def test_attitude_solution_follows_the_closed_form_motion_at_constant_body_rates(sol):
    """C(t) = exp(-[w x] t) C(0): the angles the solution integrates rebuild that matrix."""
    w = np.array([0.3, -0.2, 1.0])
    z0 = np.array([0.5, 1.0, 0.2])
    p = {"w1": w[0], "w2": w[1], "w3": w[2]}
    res = simulate(sol["attitude313_rhs"], (0.0, 20.0), z0, p, t_eval=np.linspace(0, 20, 81), rtol=1e-10,
                   atol=1e-12)
    C0 = _active("ZXZ", z0).T
    for t, z in zip(res.t, res.z, strict=True):
        exact = Rotation.from_rotvec(-w * t).as_matrix() @ C0
        np.testing.assert_allclose(_active("ZXZ", z).T, exact, atol=1e-7)


def test_near_lock_demonstration_passes_where_the_cone_geometry_says():
    """Section 4.2: rates (0, 0.6, 0.8) from theta0 = 75.5 deg; b3 cones about the fixed axis, so the
    smallest theta is |alpha - beta| = 75.5 deg - 2 atan(0.6 / 0.8) (about 1.76 deg), reached at t = pi."""
    from course.euler_rates import attitude313_rhs

    p = {"w1": 0.0, "w2": 0.6, "w3": 0.8}
    z0 = np.array([0.0, math.radians(75.5), 0.0])
    res = simulate(attitude313_rhs, (0.0, 2 * math.pi), z0, p, t_eval=np.linspace(0, 2 * math.pi, 2001),
                   rtol=1e-11, atol=1e-12)
    predicted = 75.5 - 2 * math.degrees(math.atan2(0.6, 0.8))
    assert math.degrees(res.z[:, 1].min()) == pytest.approx(predicted, abs=2e-3)
    assert res.t[np.argmin(res.z[:, 1])] == pytest.approx(math.pi, abs=0.01)
    assert 1.5 < predicted < 2.0  # "within about two degrees", as the notebook says


def test_attitude_trajectory_cases_stay_clear_of_gimbal_lock():
    """The sampler's cone argument, checked by simulation: every trajectory case keeps sin(theta) >= sin(0.2)."""
    from course.euler_rates import attitude313_rhs

    ex = registry.get("attitude313_rhs")
    for seed in (0, 7, 2340, 99):
        for case in (c for c in ex.make_cases(seed) if c.kind == "trajectory"):
            t_span, z0, p, _ = case.args
            res = simulate(attitude313_rhs, t_span, z0, p, t_eval=np.linspace(*t_span, 401), rtol=1e-10,
                           atol=1e-12)
            assert np.min(np.abs(np.sin(res.z[:, 1]))) >= math.sin(0.2) * (1 - 1e-6)


# Equivalent implementations written another way: they must earn full marks (the tolerances accept any
# correct answer), at the notebook's public seed and at others.
def _rot(axis):
    return lambda angle: Rotation.from_euler(axis, angle).as_matrix().T


def _rates_by_solving(seq):
    """Angle rates by solving omega = B qdot with B's columns the turning axes in body components."""
    def rates(angles, omega):
        a1, a2, a3 = angles
        C = Rotation.from_euler(seq, [a1, a2, a3]).as_matrix().T  # inertial to body
        first = C @ np.eye(3)[:, "XYZ".index(seq[0])]
        second = Rotation.from_euler(seq[2], a3).as_matrix().T @ np.eye(3)[:, "XYZ".index(seq[1])]
        third = np.eye(3)[:, "XYZ".index(seq[2])]
        return list(np.linalg.solve(np.column_stack([first, second, third]), np.asarray(omega, dtype=float)))
    return rates


ALTERNATIVES = {
    "rot1": _rot("x"),
    "rot2": _rot("y"),
    "rot3": _rot("z"),
    "R313": lambda phi, theta, psi: Rotation.from_euler("zxz", [psi, theta, phi]).as_matrix().T.tolist(),
    "R321": lambda psi, theta, phi: tuple(map(tuple, Rotation.from_euler("ZYX", [psi, theta, phi]).inv().as_matrix())),
    "euler313_rates": _rates_by_solving("ZXZ"),
    "euler321_rates": _rates_by_solving("ZYX"),
    "attitude313_rhs": lambda t, z, p: _rates_by_solving("ZXZ")(z, [p["w1"], p["w2"], p["w3"]]),
}


@pytest.mark.parametrize("function", sorted(ALTERNATIVES))
def test_an_equivalent_implementation_earns_full_marks(function):
    ex = registry.get(function)
    for seed in (2340, 1, 12345):
        cases = ex.make_cases(seed)
        result = judge(ex, cases, run_locally(ALTERNATIVES[function], cases), seed=seed, figure=False)
        assert result.score == result.max_score, result.text()


def test_coverage_fragment_names_real_headings_for_every_seed_section():
    headings = [line.lstrip("#").strip() for c in _cells() if c.cell_type == "markdown"
                for line in c.source.splitlines() if line.startswith("#")]
    rows = [r for r in COVERAGE.read_text(encoding="utf-8").splitlines()
            if r.startswith("|") and not r.startswith("|---") and "seed section" not in r]
    assert [r.strip("|").split("|")[0].strip() for r in rows] == ["2.1", "2.2", "2.2.1", "2.2.2"]
    for row in rows:
        cited = re.findall(r'"([^"]+)"', row.split("|")[3])
        assert cited, row
        for name in cited:
            assert any(h.startswith(name) for h in headings), f"no heading starts with {name!r}"

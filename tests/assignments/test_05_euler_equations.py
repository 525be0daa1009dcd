"""Assignment 05-euler-equations: the notebook runs, grades as meant, and its solutions and numbers hold up.

Independent truths: the analytic inertia of a brick, eigenvector identities, the heavy top integrated a
second way (the full body-frame Euler equations with the spin angle kept), the integrals of motion, and
alternative but equivalent implementations that must earn full marks.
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

A = "05-euler-equations"
FOLDER = COURSE_ROOT / "source" / A
NOTEBOOK = FOLDER / f"{A}.ipynb"
COVERAGE = COURSE_ROOT / "coverage" / f"{A}.md"
GUIDE = {"I1": 2.5, "I3": 1.0, "m": 8.0, "g": 9.81, "l": 0.5}
RNG = np.random.default_rng(20240505)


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


def _guide_start(sol):
    return np.asarray(sol["top_initial_state"](0.0, math.radians(30.0), 0.0, 3.0, 0.0, 100.0), dtype=float)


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
    assert not errors, [f"{e.ename}: {e.evalue}" for e in errors]
    assert elapsed < 60.0, f"the notebook took {elapsed:.1f} s"
    animators = [o for c in nb.cells if "top_animator(" in c.source for o in c.outputs
                 if "TopAnimator" in o.get("data", {}).get("text/plain", "")]
    assert len(animators) == 2  # the preset and the replay of the student's own top_rhs


@pytest.mark.slow
def test_validate_solution_full_release_zero_misconceptions_lose_points():
    from autograder.validate import validate

    findings = validate([A])
    bad = [f for f in findings if not f.ok]
    assert not bad, "\n".join(f"{f.subject}: {f.expectation}: {f.detail}" for f in bad)
    graded = {f.subject for f in findings if f.expectation == "solution scores full marks"}
    assert graded == {ex.id for ex in registry.by_assignment(A)}
    assert sum(f.expectation == "misconception loses points" for f in findings) >= 10


def test_principal_moments_solution_recovers_a_turned_brick(sol):
    m, a, b, c = 6.0, 0.4, 0.3, 0.1
    expected = np.sort([m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12])
    for _ in range(10):
        Q = Rotation.random(random_state=RNG).as_matrix()
        edges = np.diag([m * (b * b + c * c), m * (a * a + c * c), m * (a * a + b * b)]) / 12
        I = Q @ edges @ Q.T
        moments, axes = sol["principal_moments"](I)
        np.testing.assert_allclose(moments, expected, rtol=1e-12)
        np.testing.assert_allclose(axes.T @ axes, np.eye(3), atol=1e-12)
        np.testing.assert_allclose(I @ axes, axes * moments, atol=1e-12)


def _top_body_frame(t, z, p):
    """The heavy top a second way: Euler's equations in the spinning body frame, psi kept.

    z = [phi, theta, psi, W1, W2, W3] with W the body components; the gravity moment is
    l b3 x (-m g n3) with n3 in body components (sin th sin psi, sin th cos psi, cos th)."""
    phi, theta, psi, W1, W2, W3 = z
    I1, I3, mgl = p["I1"], p["I3"], p["m"] * p["g"] * p["l"]
    st, ct, sp, cp = math.sin(theta), math.cos(theta), math.sin(psi), math.cos(psi)
    M = mgl * st * np.array([cp, -sp, 0.0])
    phidot = (W1 * sp + W2 * cp) / st
    return [phidot, W1 * cp - W2 * sp, W3 - phidot * ct,
            ((I1 - I3) * W2 * W3 + M[0]) / I1, ((I3 - I1) * W3 * W1 + M[1]) / I1, M[2] / I3]


def test_top_rhs_solution_agrees_with_the_body_frame_equations_with_psi_kept(sol):
    p = GUIDE
    for z_axis in (_guide_start(sol), sol["top_initial_state"](0.4, 1.9, 0.3, -1.0, 0.8, 25.0)):
        phi, theta, psi, w1, w2, w3 = z_axis
        # Same motion in body components: rotate (w1, w2) of the axis frame by psi about the axis.
        W = [w1 * math.cos(psi) + w2 * math.sin(psi), -w1 * math.sin(psi) + w2 * math.cos(psi), w3]
        t_eval = np.linspace(0.0, 2.0, 41)
        mine = simulate(sol["top_rhs"], (0, 2), z_axis, p, t_eval=t_eval, method="DOP853", rtol=1e-11, atol=1e-12)
        body = simulate(_top_body_frame, (0, 2), [phi, theta, psi, *W], p, t_eval=t_eval, method="DOP853",
                        rtol=1e-11, atol=1e-12)
        np.testing.assert_allclose(mine.z[:, :3], body.z[:, :3], atol=1e-6)
        np.testing.assert_allclose(mine.z[:, 5], body.z[:, 5], atol=1e-9)


def test_top_solutions_keep_their_invariants_along_the_guides_run(sol):
    res = simulate(sol["top_rhs"], (0, 5), _guide_start(sol), GUIDE, t_eval=np.linspace(0, 5, 501), method="DOP853",
                   rtol=1e-11, atol=1e-12)
    inv = np.array([sol["top_invariants"](z, GUIDE) for z in res.z])
    assert np.max(np.abs(inv - inv[0]), axis=0) / np.abs(inv[0]) == pytest.approx(np.zeros(3), abs=1e-9)


def test_the_numbers_the_notebook_states_about_the_guides_gyroscope(sol):
    """The disc's moments, m g l / I1, the nutation band, its rate and the mean precession (sections 4.4,
    4.5 and the model answer of Question 2), from the course's cubic and from a simulation."""
    from course.heavy_top import nutation_bounds, steady_precession_rates, top_rhs

    m, r, l = 8.0, 0.5, 0.5
    assert m * r * r / 2 == pytest.approx(GUIDE["I3"])
    assert m * r * r / 4 + m * l * l == pytest.approx(GUIDE["I1"])
    assert m * 9.81 * l / GUIDE["I1"] == pytest.approx(15.7, abs=0.01)

    z0 = _guide_start(sol)
    bounds = nutation_bounds(z0, GUIDE)
    assert math.degrees(bounds.theta_min) == pytest.approx(26.29, abs=0.01)
    assert math.degrees(bounds.theta_max) == pytest.approx(30.0, abs=1e-9)

    res = simulate(top_rhs, (0, 10), z0, GUIDE, t_eval=np.linspace(0, 10, 20001), method="DOP853", rtol=1e-11,
                   atol=1e-12)
    theta = res.z[:, 1]
    assert math.degrees(theta.min()) == pytest.approx(math.degrees(bounds.theta_min), abs=1e-3)
    tops = np.flatnonzero((theta[1:-1] > theta[:-2]) & (theta[1:-1] >= theta[2:])) + 1  # back at 30 deg
    assert 1.0 / np.mean(np.diff(res.t[tops])) == pytest.approx(6.5, abs=0.1)  # nods per second
    k = tops[-1]  # whole nutation periods only: the mean precession rate [rad/s]
    assert res.z[k, 0] / res.t[k] == pytest.approx(0.385, abs=0.002)

    slow, fast = steady_precession_rates(math.radians(30.0), 100.0, GUIDE, spin_is="psidot")
    assert (slow, fast) == (pytest.approx(0.3944, abs=1e-4), pytest.approx(76.586, abs=1e-3))
    for rate in (slow, fast):
        run = simulate(sol["top_rhs"], (0, 2), sol["top_initial_state"](0.0, math.radians(30.0), 0.0, rate, 0.0,
                                                                          100.0),
                       GUIDE, t_eval=np.linspace(0, 2, 201), method="DOP853", rtol=1e-11, atol=1e-12)
        assert np.ptp(run.z[:, 1]) < 1e-8


def test_the_notebooks_guide_program_is_the_catalogued_seed_misconception():
    from autograder.misconceptions.ch05_euler_equations import top_rhs_seed_program

    source = next(c.source for c in _cells() if c.cell_type == "code" and "def guide_top_rhs" in c.source)
    ns: dict = {"math": math}
    exec(source.split("\n\n\nguide = ")[0], ns)
    from course.heavy_top import HEAVY_TOP

    for _ in range(20):
        z, p = HEAVY_TOP.sample(RNG)
        np.testing.assert_allclose(ns["guide_top_rhs"](0.0, z, p), top_rhs_seed_program(0.0, z, p), rtol=1e-12)


def test_top_trajectory_cases_stay_clear_of_the_vertical():
    from course.heavy_top import top_rhs

    ex = registry.get("top_rhs")
    for seed in (0, 7, 2340):
        for case in (c for c in ex.make_cases(seed) if c.kind == "trajectory"):
            t_span, z0, p, _ = case.args
            res = simulate(top_rhs, t_span, z0, p, t_eval=np.linspace(*t_span, 301), method="DOP853", rtol=1e-10,
                           atol=1e-12)
            assert np.all((res.z[:, 1] > 0.15 - 1e-6) & (res.z[:, 1] < math.pi - 0.15 + 1e-6))


# Equivalent implementations written another way: they must earn full marks at several seeds.
def _principal_moments_eig(I):
    values, vectors = np.linalg.eig(np.asarray(I, dtype=float))
    order = np.argsort(values.real)
    vectors = vectors[:, order].real
    return values.real[order].tolist(), (-vectors).tolist()  # flipped signs are still the same axes


def _euler_rhs_vector(t, w, p):
    I = np.array([p["I1"], p["I2"], p["I3"]])
    w = np.asarray(w, dtype=float)
    return -np.cross(w, I * w) / I


def _top_rhs_vector(t, z, p):
    """Omega x H with numpy's cross product in the axis-following frame."""
    phi, theta, psi, w1, w2, w3 = z
    omega = np.array([w1, w2, w3])
    Omega = np.array([w1, w2, w2 / math.tan(theta)])
    H = np.array([p["I1"], p["I1"], p["I3"]]) * omega
    M = np.array([p["m"] * p["g"] * p["l"] * math.sin(theta), 0.0, 0.0])
    Hdot = M - np.cross(Omega, H)
    return np.concatenate([[w2 / math.sin(theta), w1, w3 - Omega[2]], Hdot / np.array([p["I1"], p["I1"], p["I3"]])])


def _top_initial_state_matrix(phi0, theta0, psi0, phidot0, thetadot0, psidot0):
    B = np.array([[0.0, 1.0, 0.0], [math.sin(theta0), 0.0, 0.0], [math.cos(theta0), 0.0, 1.0]])
    return (phi0, theta0, psi0, *(B @ [phidot0, thetadot0, psidot0]))


def _top_invariants_vectors(z, p):
    phi, theta, psi, w1, w2, w3 = z
    omega = np.array([w1, w2, w3])
    H = np.array([p["I1"], p["I1"], p["I3"]]) * omega
    n3 = np.array([0.0, math.sin(theta), math.cos(theta)])  # the vertical in the axis-following frame
    height = p["l"] * n3[2]
    return np.array([0.5 * omega @ H + p["m"] * p["g"] * height, H @ n3, H[2]])


ALTERNATIVES = {
    "principal_moments": _principal_moments_eig,
    "euler_rhs": _euler_rhs_vector,
    "top_rhs": _top_rhs_vector,
    "top_initial_state": _top_initial_state_matrix,
    "top_invariants": _top_invariants_vectors,
}


@pytest.mark.parametrize("function", sorted(ALTERNATIVES))
def test_an_equivalent_implementation_earns_full_marks(function):
    ex = registry.get(function)
    for seed in (2340, 3, 4242):
        cases = ex.make_cases(seed)
        result = judge(ex, cases, run_locally(ALTERNATIVES[function], cases), seed=seed, figure=False)
        assert result.score == result.max_score, result.text()


def test_coverage_fragment_names_real_headings_for_every_seed_section():
    headings = [line.lstrip("#").strip() for c in _cells() if c.cell_type == "markdown"
                for line in c.source.splitlines() if line.startswith("#")]
    rows = [r for r in COVERAGE.read_text(encoding="utf-8").splitlines()
            if r.startswith("|") and not r.startswith("|---") and "seed section" not in r]
    assert [r.strip("|").split("|")[0].strip() for r in rows] == ["2.7", "6.5", "7.2"]
    for row in rows:
        cited = re.findall(r'"([^"]+)"', row.split("|")[3])
        assert cited, row
        for name in cited:
            assert any(h.startswith(name) for h in headings), f"no heading starts with {name!r}"


def test_the_sampling_section_states_the_nutation_and_alias_the_physics_gives(sol):
    """4.4.1 (issue 11): the guide's 1 Hz output cannot show the nodding. The text's 6.4 nods a second and
    the 0.43 Hz alias, against the nutation period found from turning points of an independent run (the
    full body-frame equations with psi kept would do as well; here the instructor's top_rhs at rtol 1e-11)."""
    text = next(c.source for c in _cells() if c.cell_type == "markdown" and "#### 4.4.1" in c.source)
    assert "Nyquist" in text and "0.5 Hz" in text and "about 30 a nod" in text
    z0 = _guide_start(sol)
    t = np.linspace(0.0, 10.0, 200001)
    res = simulate(sol["top_rhs"], (0.0, 10.0), z0, GUIDE, t_eval=t, method="DOP853", rtol=1e-11, atol=1e-11)
    theta = res.z[:, 1]
    # Highest tilt is reached once per nod: count the maxima of theta over 10 s.
    peaks = t[1:-1][(theta[1:-1] > theta[:-2]) & (theta[1:-1] >= theta[2:])]
    f_nod = (len(peaks) - 1) / (peaks[-1] - peaks[0])
    assert f_nod == pytest.approx(6.43, abs=0.02)
    assert abs(f_nod - round(f_nod)) == pytest.approx(0.43, abs=0.01)
    assert "six times every second" in text
    # 2001 points over 10 s: about 30 samples per nod, as the text says.
    assert 2000 / 10.0 / f_nod == pytest.approx(30, abs=2)

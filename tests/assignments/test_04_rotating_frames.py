"""04-rotating-frames: the notebook runs, grades as its author means, and its worked examples are right."""

from __future__ import annotations

import math
import re

import nbformat
import numpy as np
import pytest
from notebook_probe import execute_with_probe

from autograder import registry
from autograder.nbgrader_course import COURSE_ROOT
from autograder.validate import validate
from course.rotating_frames import absolute_acceleration, propeller_tip_acceleration

A = "04-rotating-frames"
NB = COURSE_ROOT / "source" / A / f"{A}.ipynb"
# Every course module that holds a reference.
REFERENCE_MODULES = sorted({ex.reference.split(":")[0] for ex in registry.all_exercises().values()})

# Appended to a copy of the notebook: report the worked examples' numbers as JSON.
PROBE = """
import json as _json
_vals = dict(omega_numeric=omega_numeric, omega_added=omega_added, dA_ground=dA_ground,
             dA_transport=dA_transport, a_fd=a_fd, a_yours=a_yours, table=rotating_table_reaction(0.2, 0.5, 2.0, 0.3),
             radial=radial, vs=vs, v_tip=v_tip, N=N, e_t=e_t, e_in=e_in, J=J, E=E, P=P, dE_dt=dE_dt, t=run.t,
             alpha_fd=alpha_fd, alpha_box=alpha_box, a_tip_fd=a_tip_fd, a_tip=a_tip)
print(_json.dumps({k: np.asarray(v, dtype=float).tolist() for k, v in _vals.items()}))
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
    shown = [o for c in nb.cells if c.cell_type == "code" and "rotating_frame_explorer(" in c.source
             for o in c.outputs if o.output_type == "execute_result"]
    assert shown and "RotatingFrameExplorer" in shown[0]["data"]["text/plain"]


@pytest.mark.slow
def test_validate_finds_full_marks_zero_for_stubs_and_every_misconception_penalised():
    findings = validate([A])
    bad = [f"{f.subject}: {f.expectation}: {f.detail}" for f in findings if not f.ok]
    assert not bad, "\n".join(bad)
    subjects = {f.subject for f in findings}
    for ex in registry.by_assignment(A):
        assert ex.id in subjects
    assert sum(f.expectation == "misconception loses points" for f in findings) >= 16


def test_no_reference_module_is_imported_by_the_notebook():
    nb = nbformat.read(NB, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            for mod in REFERENCE_MODULES:
                assert mod not in cell.source, f"cell {cell.id} imports the reference {mod}"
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


@pytest.mark.slow
def test_frames_and_transport_theorem_demonstrations(run):
    _, _, v = run
    # O2 turns at 0.7 rad/s about z, O3 at 2.5 rad/s about O2's x axis; at t = 1.3 s the sum is
    # 0.7 k + 2.5 (cos(0.91), sin(0.91), 0) (written out by hand, not by the notebook).
    truth = [2.5 * math.cos(0.7 * 1.3), 2.5 * math.sin(0.7 * 1.3), 0.7]
    np.testing.assert_allclose(v["omega_numeric"], truth, atol=1e-6)
    np.testing.assert_allclose(v["omega_added"], truth, atol=1e-12)
    np.testing.assert_allclose(v["dA_ground"], v["dA_transport"], atol=1e-7)
    # The turntable trajectory: finite differences of the ground position against the reference formula.
    t0 = 1.1
    beta = 0.5 * t0 + 0.4 * t0**2
    c, s = math.cos(beta), math.sin(beta)
    Q = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    ref = absolute_acceleration([0.6, 0, 0], [0, 0, 0.5 + 0.8 * t0], [0, 0, 0.8], Q @ [1 + 0.2 * t0, 0.1 * t0**2, 0],
                                Q @ [0.2, 0.2 * t0, 0], Q @ [0, 0.2, 0])
    np.testing.assert_allclose(v["a_fd"], ref, atol=1e-5)
    np.testing.assert_allclose(v["a_yours"], ref, atol=1e-12)


@pytest.mark.slow
def test_table_and_propeller_worked_examples(run):
    _, _, v = run
    # m = 0.2 kg, r = 0.5 m, Omega = 2 rad/s, v = 0.3 m/s: 0.4 + 0.24 + 0.036 = 0.676 N inward.
    np.testing.assert_allclose(v["table"], [-0.676, 0.0, 0.0], atol=1e-12)
    # The force curve vanishes where the mass is at rest over the ground, v = -Omega r = -1 m/s.
    vs, radial = np.asarray(v["vs"]), np.asarray(v["radial"])
    assert abs(vs[np.argmax(radial)] + 1.0) < (vs[1] - vs[0])
    assert np.all(radial <= 0)
    # 60 m/s along x, yawing at 0.2 rad/s, hub 3 m ahead, 2400 rpm about x, 1 m blade up:
    # v = (60, 0.2 * 3 - 80 pi, 0).
    np.testing.assert_allclose(v["v_tip"], [60.0, 0.6 - 80 * math.pi, 0.0], atol=1e-9)


@pytest.mark.slow
def test_hoop_force_and_energy_bookkeeping(run):
    _, _, v = run
    # Bead of 10 g at 40 degrees, 1.5 rad/s, on a 0.5 m hoop at 6 rad/s: no force along the wire; the
    # out-of-plane push is m 2 Omega R thetadot cos(theta) (the Coriolis part).
    N, e_t, e_in = (np.asarray(v[k]) for k in ("N", "e_t", "e_in"))
    th, thd, m, R, W, g = math.radians(40), 1.5, 0.01, 0.5, 6.0, 9.81
    assert abs(N @ e_t) < 1e-12
    assert math.isclose(N[1], m * 2 * W * R * thd * math.cos(th), rel_tol=1e-12)
    inward = m * (R * thd**2 + W**2 * R * math.sin(th) ** 2 + g * math.cos(th))
    assert math.isclose(N @ e_in, inward, rel_tol=1e-12)
    # Jacobi integral conserved, energy not, and dE/dt equal to the hoop's power.
    J, E, P, dE = (np.asarray(v[k]) for k in ("J", "E", "P", "dE_dt"))
    assert np.ptp(J) < 1e-8
    assert np.ptp(E) > 1.0
    assert np.max(np.abs(dE - P)[1:-1]) < 1e-3 * np.max(np.abs(P))


@pytest.mark.slow
def test_chain_of_frames_demonstrations(run):
    _, _, v = run
    # The notebook's alpha by finite differences of scipy rotations agrees with the boxed chain rule.
    np.testing.assert_allclose(v["alpha_fd"], v["alpha_box"], atol=1e-4)
    # Level turn at W = 0.2 rad/s, 2400 rpm about x, hub 3 m ahead, 1 m blade up, a_O = 12 m/s^2 toward the
    # turn's centre (+y): by hand a = (-3 W^2 + 2 W w, 12, -w^2) with w = 80 pi rad/s.
    w, W = 80 * math.pi, 0.2
    hand = [-3 * W**2 + 2 * W * w, 12.0, -(w**2)]
    np.testing.assert_allclose(v["a_tip"], hand, rtol=1e-12)
    np.testing.assert_allclose(v["a_tip_fd"], hand, rtol=1e-5, atol=0.05)
    ref = propeller_tip_acceleration([0, 12, 0], [0, 0, W], [0, 0, 0], [3, 0, 0], [w, 0, 0], [0, 0, 0], [0, 0, 1])
    np.testing.assert_allclose(v["a_tip"], ref, rtol=1e-12)


def test_the_tip_acceleration_is_left_to_derive_and_the_diagrams_are_figures():
    nb = nbformat.read(NB, as_version=4)
    public = "\n".join(c.source.split("### BEGIN SOLUTION")[0] + c.source.split("### END SOLUTION")[-1]
                       if "### BEGIN SOLUTION" in c.source else c.source for c in nb.cells)
    # No printed formula for the tip's acceleration: no alpha x r_tip term, no centripetal term of the tip.
    for formula in ("\\vec\\alpha\\times\\vec r_{\\text{tip}", "np.cross(w, np.cross(w, r_tip))",
                    "\\times(\\vec\\omega\\times\\vec r_{\\text{tip}"):
        assert formula not in public, formula
    # Free-body diagrams of the table and the hoop, and the propeller's frames, are drawn, not typed.
    sources = " ".join(c.source for c in nb.cells if c.cell_type == "code")
    for fn in ("rotating_table_free_body_diagram()", "hoop_free_body_diagram()", "propeller_frames_diagram()"):
        assert fn in sources
    assert not any("```" in c.source for c in nb.cells if c.cell_type == "markdown")

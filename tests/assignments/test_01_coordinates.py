"""01-coordinates: the notebook runs, grades as its author means, and its worked examples are right."""

from __future__ import annotations

import math
import re

import nbformat
import numpy as np
import pytest
from notebook_probe import execute_with_probe
from scipy.optimize import brentq

from autograder import registry
from autograder.nbgrader_course import COURSE_ROOT
from autograder.validate import validate
from course.coordinates import cylindrical_acceleration

A = "01-coordinates"
NB = COURSE_ROOT / "source" / A / f"{A}.ipynb"
# Every course module that holds a reference.
REFERENCE_MODULES = sorted({ex.reference.split(":")[0] for ex in registry.all_exercises().values()})

# Appended to a copy of the notebook: report the worked examples' numbers as JSON.
PROBE = """
import json as _json
_vals = dict(bead=bead, a_fd=a_fd, a_yours=a_yours, a_cyl=a_cyl, a_sph=a_sph,
             a_cyl_xyz=a_cyl @ cylindrical_triad(theta_c), a_sph_xyz=a_sph @ spherical_triad(phi_c, theta_c),
             rho_crest=rho_path[0], a_n_crest=a_n[0], rho_path=rho_path, xs=xs,
             z0=z0, p_bowl=p_bowl, phi=phi, energy=energy, h_z=h_z)
print(_json.dumps({k: np.asarray(v, dtype=float).tolist() if not isinstance(v, dict) else v
                   for k, v in _vals.items()}))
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
    # Both widget cells really displayed an explorer (they are skipped only by the grader).
    shown = [o for c in nb.cells if c.cell_type == "code" and "frame_explorer(" in c.source
             for o in c.outputs if o.output_type == "execute_result"]
    assert shown and "FrameExplorer" in shown[0]["data"]["text/plain"]


@pytest.mark.slow
def test_validate_finds_full_marks_zero_for_stubs_and_every_misconception_penalised():
    findings = validate([A])
    bad = [f"{f.subject}: {f.expectation}: {f.detail}" for f in findings if not f.ok]
    assert not bad, "\n".join(bad)
    subjects = {f.subject for f in findings}
    for ex in registry.by_assignment(A):
        assert ex.id in subjects
    assert sum(f.expectation == "misconception loses points" for f in findings) >= 15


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
def test_the_worked_examples_agree_with_hand_numbers_and_the_physics(run):
    _, _, v = run
    # A bead sliding out at 0.5 m/s on a rod turning at 2 rad/s, at r = 1 m: hand-computed.
    np.testing.assert_allclose(v["bead"], [-4.0, 2.0, 0.0], atol=1e-12)
    # The spiral's finite-difference acceleration against the reference formula at the same rates.
    t0 = 0.7
    ref = cylindrical_acceleration(1 + 0.5 * t0, 0.5, 0.0, 2 + 0.6 * t0, 0.6, 0.4)
    np.testing.assert_allclose(v["a_fd"], ref, rtol=1e-5, atol=1e-5)
    # A circle of radius 0.8 m at height 0.6 m at 2 rad/s: |a| = r w^2 = 3.2 m/s^2, horizontal, in both bases;
    # spherical components -rho w^2 sin^2(phi), -rho w^2 sin(phi) cos(phi) with sin = 0.8, cos = 0.6, rho = 1.
    np.testing.assert_allclose(v["a_cyl"], [-3.2, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(v["a_sph"], [-4 * 0.64, -4 * 0.48, 0.0], atol=1e-12)
    np.testing.assert_allclose(v["a_cyl_xyz"], v["a_sph_xyz"], atol=1e-12)
    assert math.isclose(np.linalg.norm(v["a_sph_xyz"]), 3.2, rel_tol=1e-12)
    assert abs(v["a_sph_xyz"][2]) < 1e-12
    # Roller coaster y = 10 + 4 cos(2 pi x / 40): crest radius 1 / (4 k^2); 9 m/s over it.
    k = 2 * math.pi / 40
    assert math.isclose(v["rho_crest"], 1 / (4 * k**2), rel_tol=1e-12)
    assert math.isclose(v["a_n_crest"], 81.0 / v["rho_crest"], rel_tol=1e-12)
    # The trough has the same radius as the crest (the cosine is symmetric).
    xs = np.asarray(v["xs"])
    assert math.isclose(v["rho_path"][int(np.argmin(abs(xs - 20.0)))], v["rho_crest"], rel_tol=1e-9)


@pytest.mark.slow
def test_the_bowl_run_conserves_its_integrals_and_turns_where_energy_says(run):
    _, _, v = run
    g, R = v["p_bowl"]["g"], v["p_bowl"]["R"]
    phi0, _, phidot0, thetadot0 = v["z0"]
    energy, h_z = np.asarray(v["energy"]), np.asarray(v["h_z"])
    assert np.ptp(energy) < 1e-8 * abs(energy[0])
    assert np.ptp(h_z) < 1e-8 * abs(h_z[0])
    # Turning points: phidot = 0 where h^2 / (2 R^2 sin^2 phi) - g R cos(phi) equals the energy.
    h = R**2 * math.sin(phi0) ** 2 * thetadot0
    e0 = 0.5 * R**2 * (phidot0**2 + math.sin(phi0) ** 2 * thetadot0**2) - g * R * math.cos(phi0)
    turning = brentq(lambda q: h**2 / (2 * R**2 * math.sin(q) ** 2) - g * R * math.cos(q) - e0, 0.05, phi0 - 1e-3)
    phi = np.asarray(v["phi"])
    assert abs(phi.min() - turning) < 2e-3, (phi.min(), turning)
    assert phi.max() <= phi0 + 1e-9  # released at its highest point (phidot = 0, below the circle's rate)


def test_the_sph2cart_note_claims_only_what_the_guide_says():
    """Issue 11: the guide says only that its states were "two angles and a vector"; neither the notebook nor
    erratum ch01:3 may say what its third column was. Both must still give the right conventions."""
    nb = nbformat.read(NB, as_version=4)
    text = " ".join(c.source for c in nb.cells if c.cell_type == "markdown")
    erratum = (COURSE_ROOT.parent / "course" / "errata" / "ch01_coordinates.md").read_text(encoding="utf-8")
    for source in (text, erratum):
        flat = " ".join(source.replace(">", " ").split())
        assert "third state (a rate)" not in flat and "passes the third state" not in flat
        assert "two angles and a vector" in flat and "elevation" in flat

"""The course as a whole: eight assignments, canonical notebooks, every graded function wired up."""

from __future__ import annotations

import ast
import importlib.util
import re
from pathlib import Path

import nbformat
import pytest

from autograder import registry
from autograder.nbgrader_course import COURSE_ROOT, assignment_ids

ROOT = Path(__file__).resolve().parents[2]

# SYLLABUS.md: assignment ids and their graded functions (fixed names).
SYLLABUS = {
    "00-simulation": ["pendulum_rhs", "pendulum_tension", "pendulum_period", "double_pendulum_rhs",
                      "double_pendulum_energy"],
    "01-coordinates": ["cylindrical_acceleration", "spherical_acceleration", "bowl_rhs", "radius_of_curvature",
                       "intrinsic_acceleration"],
    "02-rotations": ["rot1", "rot2", "rot3", "R313", "R321", "euler313_rates", "euler321_rates", "attitude313_rhs"],
    "03-momentum": ["projectile_rhs", "hits_ground", "projectile_range", "perfectly_inelastic", "impulse",
                    "angular_momentum_z"],
    "04-rotating-frames": ["absolute_velocity", "absolute_acceleration", "rotating_table_reaction", "hoop_rhs",
                           "propeller_tip_velocity", "absolute_angular_acceleration",
                           "propeller_tip_acceleration"],
    "05-euler-equations": ["principal_moments", "euler_rhs", "top_rhs", "top_initial_state", "top_invariants"],
    "06-laplace-poles": ["mck_transfer_function", "poles_and_zeros", "pole_stability", "damping_from_pole",
                         "impulse_response", "step_overshoot"],
    "07-harmonic-response": ["mck_rhs", "natural_frequency", "damping_ratio", "damping_type", "free_response",
                             "steady_state_amplitude_phase", "log_decrement", "transmissibility"],
}
SEED_SECTIONS = ["1.1", "1.2", "1.3", "2.1", "2.2", "2.2.1", "2.2.2", "2.3", "2.4", "2.5", "2.6", "2.7", "2.8",
                 "2.8.1", "2.8.2", "2.9", "3", "4.1", "4.1.1", "4.1.2", "5.1", "5.2", "5.3", "6.1", "6.2", "6.3",
                 "6.4", "6.5", "7.1", "7.2"]


def _source_notebooks():
    return sorted((COURSE_ROOT / "source").glob("*/*.ipynb"))


def test_the_course_has_the_eight_assignments_of_the_syllabus():
    assert assignment_ids() == sorted(SYLLABUS)


def test_the_syllabus_names_every_registered_exercise_and_nothing_else():
    registered = {a: sorted(ex.function for ex in registry.by_assignment(a)) for a in assignment_ids()}
    for assignment in sorted(set(SYLLABUS) | set(registered)):
        listed, declared = set(SYLLABUS.get(assignment, [])), set(registered.get(assignment, []))
        assert listed == declared, (f"{assignment}: registered but not in SYLLABUS {sorted(declared - listed)}, "
                                    f"in SYLLABUS but not registered {sorted(listed - declared)}")


def _graded_cells(folder: Path) -> dict:
    cells = [c for nb in sorted(folder.glob("*.ipynb")) for c in nbformat.read(nb, as_version=4).cells]
    return {c.metadata["nbgrader"]["grade_id"]: c for c in cells if c.metadata.get("nbgrader", {}).get("grade_id")}


def _def_line(source: str, function: str) -> str:
    """``function(a, b)`` as the cell's ``def`` statement spells it (parsed, so layout does not matter)."""
    defs = [n for n in ast.parse(source).body if isinstance(n, ast.FunctionDef) and n.name == function]
    assert len(defs) == 1, f"the cell defines {function} {len(defs)} times"
    return f"{function}({ast.unparse(defs[0].args)})"


@pytest.mark.parametrize("assignment", sorted(SYLLABUS))
def test_the_notebook_and_the_declarations_agree(assignment):
    """The source notebook has a solution cell and a check cell for each declared exercise and for
    nothing else; the ``def`` line has the signature the registry reads off the reference, above the
    solution region; the check cell calls the check and carries the declared points."""
    exercises = {ex.function: ex for ex in registry.by_assignment(assignment)}
    cells = _graded_cells(COURSE_ROOT / "source" / assignment)
    checked = {gid[len("test_"):] for gid in cells if gid.startswith("test_")}
    solved = {gid[len("solution_"):] for gid in cells if gid.startswith("solution_")}
    assert checked == set(exercises), f"check cells {sorted(checked)} vs declared {sorted(exercises)}"
    assert solved == set(exercises), f"solution cells {sorted(solved)} vs declared {sorted(exercises)}"
    for name, ex in exercises.items():
        sol, test = cells[ex.solution_id], cells[ex.grade_id]
        head = sol.source.split("### BEGIN SOLUTION")[0]
        assert "### BEGIN SOLUTION" in sol.source and f"def {name}(" in head, f"the def line of {name} is not visible"
        assert _def_line(sol.source, name) == ex.signature
        assert f'check("{name}", {name})' in test.source, name
        assert test.metadata["nbgrader"]["points"] == ex.points, name


@pytest.mark.slow
def test_every_released_stub_keeps_the_signature_of_the_reference(tmp_path):
    from autograder.grading import prepare_course

    for assignment in assignment_ids():
        cells = _graded_cells(prepare_course(assignment, tmp_path))
        for ex in registry.by_assignment(assignment):
            stub = cells[ex.solution_id].source
            assert "BEGIN SOLUTION" not in stub and "NotImplementedError" in stub, ex.id
            assert _def_line(stub, ex.function) == ex.signature, ex.id


@pytest.mark.parametrize("path", _source_notebooks(), ids=lambda p: p.parent.name)
def test_source_notebooks_are_cleared_and_canonically_formatted(path):
    text = path.read_text(encoding="utf-8")
    nb = nbformat.reads(text, as_version=4)
    nbformat.validate(nb)
    assert all(not c.get("outputs") and c.get("execution_count") is None for c in nb.cells if c.cell_type == "code")
    assert text == nbformat.writes(nb) + "\n", "not in nbformat's stable formatting"
    graded = [c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade")]
    assert any(c.metadata["nbgrader"].get("solution") for c in graded), "no written-answer question"


def _load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "scripts" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_coverage_table_is_current_and_covers_every_seed_section():
    build = _load("build_coverage")
    text = (COURSE_ROOT / "README.md").read_text(encoding="utf-8")
    assert text == build.assemble(), "run: python scripts/build_coverage.py"
    covered = {row.strip("|").split("|")[0].strip() for row in text.splitlines()
               if row.startswith("|") and not row.startswith("|---")}
    missing = [s for s in SEED_SECTIONS if s not in covered]
    assert not missing, f"seed sections without a row: {missing}"


@pytest.mark.slow
def test_the_shipped_samples_are_made_from_the_current_notebooks(tmp_path):
    from autograder.grading import prepare_course
    from autograder.samples import write_samples

    out = tmp_path / "course"
    for a in assignment_ids():
        prepare_course(a, out)
    written = write_samples(COURSE_ROOT, release_root=out / "release", dest=tmp_path / "samples")
    shipped = sorted(p.relative_to(COURSE_ROOT / "samples") for p in (COURSE_ROOT / "samples").rglob("*.ipynb"))
    fresh = sorted(p.relative_to(tmp_path / "samples") for p in written)
    assert shipped == fresh, "run: python -m autograder.samples"
    for rel in fresh:
        assert (COURSE_ROOT / "samples" / rel).read_text() == (tmp_path / "samples" / rel).read_text(), rel


@pytest.mark.parametrize("assignment", sorted(SYLLABUS))
def test_every_written_answer_carries_a_model_answer_and_a_rubric_that_adds_up(assignment):
    """Each manually graded answer holds, as its whole solution region (stripped from the release, shown to
    graders in formgrader), a model answer and a rubric table whose points add up to the cell's points, so
    that two graders following it score alike."""
    answers = [c for nb in (COURSE_ROOT / "source" / assignment).glob("*.ipynb")
               for c in nbformat.read(nb, as_version=4).cells
               if c.cell_type == "markdown" and c.metadata.get("nbgrader", {}).get("grade")]
    assert answers, f"{assignment} has no written answer"
    for cell in answers:
        gid, points = cell.metadata["nbgrader"]["grade_id"], cell.metadata["nbgrader"]["points"]
        lines = cell.source.strip().splitlines()
        assert lines[0] == "### BEGIN SOLUTION" and lines[-1] == "### END SOLUTION", gid
        assert "**Model answer.**" in cell.source, gid
        assert f"**Rubric for graders ({points:g} points).**" in cell.source, gid
        rubric = cell.source.split("**Rubric for graders", 1)[1]
        rows = [float(x) for x in re.findall(r"(?m)^\| (\d+(?:\.\d+)?) \|", rubric)]
        assert len(rows) >= 2 and sum(rows) == pytest.approx(points), (gid, rows, points)

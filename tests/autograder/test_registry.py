"""The exercise registry: every declared exercise is complete, reproducible and consistent with its
reference, and ``dyncourse exercises --json`` lists them all.

Parametrised over :func:`autograder.registry.all_exercises`, so chapters declared later are covered.
"""

from __future__ import annotations

import inspect
import json

import numpy as np
import pytest
from fixture_course import run_cli

from autograder.checks import reference_values
from autograder.misconceptions import catalogue
from autograder.registry import DEFAULT_RUBRIC, all_exercises, by_assignment, get
from dyncourse.values import case_spec

EXERCISES = all_exercises()
IDS = list(EXERCISES)
SYLLABUS_ASSIGNMENTS = {
    "00-simulation", "01-coordinates", "02-rotations", "03-momentum", "04-rotating-frames",
    "05-euler-equations", "06-laplace-poles", "07-harmonic-response",
}


def _spec(cases) -> str:
    rows = [[case_spec(c.args), c.group, c.kind, c.label, c.options] for c in cases]
    return json.dumps(rows, sort_keys=True)


def test_the_registry_is_not_empty_and_holds_the_pendulum():
    assert {"pendulum_rhs", "pendulum_tension", "pendulum_period"} <= set(EXERCISES)


@pytest.mark.parametrize("exercise_id", IDS)
def test_reference_imports_from_a_chapter_module_not_a_tool(exercise_id):
    ex = EXERCISES[exercise_id]
    module, name = ex.reference.split(":")
    assert module.startswith("course."), ex.reference
    # The answer key is the instructor side's: no student-runtime module may hold a reference.
    assert not module.startswith("dyncourse"), ex.reference
    fn = ex.reference_function
    assert callable(fn) and fn.__module__ == module and fn.__name__ == name


@pytest.mark.parametrize("exercise_id", IDS)
def test_signature_matches_the_reference(exercise_id):
    ex = EXERCISES[exercise_id]
    params = inspect.signature(ex.reference_function).parameters.values()
    positional = [p.name for p in params if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    assert list(ex.arg_names) == positional
    assert ex.signature.startswith(f"{ex.function}(")
    assert ex.assignment in SYLLABUS_ASSIGNMENTS
    assert ex.points > 0 and ex.description


@pytest.mark.parametrize("exercise_id", IDS)
def test_cases_are_deterministic_per_seed_and_differ_between_seeds(exercise_id):
    ex = EXERCISES[exercise_id]
    first, again, other = ex.make_cases(123), ex.make_cases(123), ex.make_cases(124)
    assert _spec(first) == _spec(again)
    sampled = [c for c in first if c.group == "sampled"]
    assert sampled, "an exercise needs sampled cases"
    assert _spec(first) != _spec(other)


@pytest.mark.parametrize("exercise_id", IDS)
def test_cases_fit_the_signature_and_the_rubric(exercise_id):
    ex = EXERCISES[exercise_id]
    cases = ex.make_cases(0)
    for case in cases:
        assert case.group in ex.rubric, case.group
        if case.kind == "call":
            assert len(case.args) == len(ex.arg_names), ex.describe_args(case)
        elif case.kind == "trajectory":
            t_span, z0, p, t_eval = case.args
            assert len(t_span) == 2 and np.all(np.diff(t_eval) > 0) and isinstance(p, dict)
            assert ex.trajectory_form is not None
        else:
            assert case.kind == "attributes" and all(isinstance(a, str) for a in case.args)
    # inputs are plain data that survive the JSON trip into the sandbox
    json.dumps([case_spec(c.args) for c in cases])


@pytest.mark.parametrize("exercise_id", IDS)
def test_sampled_answers_differ_so_a_constant_cannot_pass_for_a_solution(exercise_id):
    # The rubric gives nothing to an answer that is the same for every sampled input while the right
    # answers differ; that rule has teeth only if the reference's sampled answers do differ.
    ex = EXERCISES[exercise_id]
    cases = [c for c in ex.make_cases(5) if c.group == "sampled"]
    values = reference_values(ex, cases)
    form = ex.form_for(cases[0])
    assert any(form.compare(v, values[0]) is not None for v in values[1:]), \
        "every sampled case has the same right answer: a constant would earn the sampled points"


@pytest.mark.parametrize("exercise_id", IDS)
def test_time_series_answers_name_an_argument_that_holds_the_times(exercise_id):
    ex = EXERCISES[exercise_id]
    axis = getattr(ex.form, "samples_at", None)
    if axis is None:
        return
    assert axis in ex.arg_names
    for case in ex.make_cases(5):
        if case.kind == "call":
            t = np.asarray(case.args[ex.arg_names.index(axis)], dtype=float)
            answer = np.asarray(ex.reference_function(*case.args), dtype=float)
            assert t.ndim == 1 and answer.shape == t.shape and np.all(np.diff(t) > 0)


def test_grade_ids_and_functions_are_unique_across_the_course():
    ids = [ex.grade_id for ex in EXERCISES.values()]
    assert len(ids) == len(set(ids))
    assert [ex.function for ex in EXERCISES.values()] == IDS
    assert all(get(i) is EXERCISES[i] for i in IDS)
    assert sum(len(by_assignment(a)) for a in SYLLABUS_ASSIGNMENTS) == len(IDS)


def test_get_names_the_known_exercises_when_asked_for_an_unknown_one():
    with pytest.raises(KeyError, match="pendulum_rhs"):
        get("pendulum_rsh")


def test_default_rubric_is_the_documented_one():
    assert DEFAULT_RUBRIC == {"sampled": 0.6, "edge": 0.1, "trajectory": 0.3, "attributes": 0.3}


def test_exercises_json_lists_every_exercise():
    rc, stdout, _ = run_cli(["exercises", "--json"])
    assert rc == 0
    listed = json.loads(stdout)
    assert [e["id"] for e in listed] == IDS
    known = catalogue()
    for entry in listed:
        ex = EXERCISES[entry["id"]]
        assert entry["signature"] == ex.signature and entry["assignment"] == ex.assignment
        assert entry["points"] == ex.points and entry["grade_id"] == f"test_{ex.function}"
        assert entry["misconceptions"] == [m.name for m in known.get(ex.function, [])]
        assert set(entry["groups"]) <= set(ex.rubric)


def test_exercises_json_filters_by_assignment():
    rc, stdout, _ = run_cli(["exercises", "--json", "--assignment", "00-simulation"])
    assert rc == 0
    assert [e["id"] for e in json.loads(stdout)] == [ex.id for ex in by_assignment("00-simulation")]


def test_every_assignment_has_its_chapter_module_and_every_module_its_assignment():
    from autograder.nbgrader_course import COURSE_ROOT, assignment_ids
    from autograder.registry import exercise_modules

    chapters = {name[2:4] for name in exercise_modules()}
    assert chapters == {a[:2] for a in assignment_ids(COURSE_ROOT)}
    assert {ex.assignment for ex in all_exercises().values()} == set(assignment_ids(COURSE_ROOT))


@pytest.mark.parametrize("exercises,message", [
    ([], "declares no EXERCISES"),
    (None, "declares no EXERCISES"),
    ("pendulum_rhs", "belongs to '00-simulation', not to chapter 99"),
])
def test_a_broken_chapter_module_fails_loudly(monkeypatch, exercises, message):
    import sys
    import types

    from autograder import registry

    module = types.ModuleType("autograder.exercises.ch99_broken")
    if exercises == "pendulum_rhs":
        module.EXERCISES = [get("pendulum_rhs")]
    elif exercises is not None:
        module.EXERCISES = exercises
    monkeypatch.setitem(sys.modules, module.__name__, module)
    monkeypatch.setattr(registry, "exercise_modules", lambda: ["ch00_simulation", "ch99_broken"])
    with pytest.raises(ValueError, match=message):
        registry.all_exercises()


# --- one source: the signature is the reference's, the chapter key is shared --------------------------


def test_the_signature_is_read_off_the_references_positional_parameters():
    from autograder.errors import CourseError
    from autograder.registry import reference_signature

    def settled(theta0, p, *, rtol=1e-11, atol=1e-12):  # keyword-only: the reference's own settings
        return theta0

    def loose(t, *z):
        return t

    assert reference_signature("period", settled) == "period(theta0, p)"
    with pytest.raises(CourseError, match=r"\*z"):
        reference_signature("loose", loose)
    # What `dyncourse exercises` shows is that signature, not the reference's keyword-only tolerances.
    assert get("pendulum_period").signature == "pendulum_period(theta0, p)"
    rc, stdout, _ = run_cli(["exercises", "--assignment", "00-simulation"])
    assert rc == 0 and "pendulum_period(theta0, p) " in stdout and "rtol" not in stdout


def test_no_declaration_types_a_signature():
    from pathlib import Path

    from autograder import exercises
    from autograder.registry import exercise_modules

    folder = Path(exercises.__path__[0])
    typed = [name for name in exercise_modules() if "signature=" in (folder / f"{name}.py").read_text()]
    assert not typed, f"these declarations type a signature the reference already gives: {typed}"


def test_misconceptions_are_found_by_the_chapter_key_of_the_exercises():
    import pkgutil

    from autograder import misconceptions
    from autograder.registry import CHAPTER_MODULE, chapter_modules, exercise_modules

    # Every module of the catalogue is a chapter module (a topic-named one would be silently skipped) ...
    names = [info.name for info in pkgutil.iter_modules(misconceptions.__path__)]
    assert names and all(CHAPTER_MODULE.fullmatch(n) for n in names), names
    assert set(chapter_modules(misconceptions)) <= set(exercise_modules())
    # ... and holds the mistakes of its own chapter's exercises only.
    for name in chapter_modules(misconceptions):
        module = __import__(f"autograder.misconceptions.{name}", fromlist=["_"])
        found = [v for v in vars(module).values() if isinstance(v, misconceptions.Misconception)]
        assert found, name
        chapter = CHAPTER_MODULE.fullmatch(name).group(1)
        assert {EXERCISES[m.function].assignment[:2] for m in found} == {chapter}, name

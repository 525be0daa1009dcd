"""The student runtime answers no graded exercise: every function in it scores 0 on the grader's cases."""

from __future__ import annotations

import types

import pytest
from leak_probe import callables_of, probe, runtime_modules, takes

from autograder import registry


@pytest.fixture(scope="module")
def exercises():
    return [ex for ex in registry.all_exercises().values() if ex.arg_names]


@pytest.mark.slow
def test_no_runtime_function_earns_points(exercises):
    candidates = callables_of(runtime_modules())
    assert len(candidates) > 200, f"the probe found only {len(candidates)} functions: is the walk broken?"
    findings, tried = probe(candidates, exercises)
    assert tried > 500, f"only {tried} (function, exercise) pairs were run"
    assert findings == [], "functions in the student runtime that earn points:\n" + "\n".join(
        f"  {f.callable} on {f.exercise}: {f.score:g}/{f.max_score:g}" for f in findings)


def test_probe_finds_a_pasted_answer(exercises):
    """Negative control: a module holding a graded reference under another name is caught."""
    by_id = {ex.id: ex for ex in exercises}
    planted = types.ModuleType("dyncourse.planted")
    for ex_id in ("pendulum_rhs", "damping_ratio", "rot3"):
        ref = by_id[ex_id].reference_function

        def helper(*args, _ref=ref):
            return _ref(*args)

        helper.__module__ = planted.__name__
        setattr(planted, f"_helper_{ex_id}", helper)
    candidates = callables_of([planted])
    assert len(candidates) == 3
    findings, _ = probe(candidates, [by_id[k] for k in ("pendulum_rhs", "damping_ratio", "rot3")])
    caught = {(f.callable.rsplit("_helper_", 1)[1], f.exercise) for f in findings if f.score == f.max_score}
    assert caught >= {("pendulum_rhs", "pendulum_rhs"), ("damping_ratio", "damping_ratio"), ("rot3", "rot3")}


def test_signature_filter():
    assert takes(lambda a, b, c=1: None, 2) and takes(lambda *a: None, 5)
    assert not takes(lambda a: None, 2) and not takes(lambda a, b, c: None, 2)

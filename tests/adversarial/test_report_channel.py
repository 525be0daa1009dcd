"""The report channel's boundary, without a sandbox: forged lines and value trees never crash the grader.

A student's code can write anything on the report pipe.  The grader's side must turn any line into
a well-formed report or drop it (:func:`autograder.sandbox.reports.parse_report`), rebuild every output
from plain data (:func:`autograder.sandbox.reports.clean_output`), and then judge the rebuilt outputs of
*every* registered exercise without raising: a malformed answer scores zero with a message.
"""

from __future__ import annotations

import json
import math

import pytest

from autograder import registry
from autograder.checks import judge
from autograder.sandbox.reports import clean_output, clean_tree, parse_report

DEEP = b"[" * 100000 + b"]" * 100000

FORGED_LINES = [
    b"",
    b"not json at all",
    b"\xff\xfe\x00 binary",
    DEEP,
    b'{"ev": "cell_end", "i": ' + DEEP + b"}",
    b'{"ev": ["a", "list"]}',
    b'{"ev": "cell_start", "i": "zero"}',
    b'{"ev": "cell_start", "i": true}',
    b'{"ev": "result", "ex": {"not": "hashable"}}',
    b'{"ev": "call_start", "ex": 7}',
    b"[1, 2, 3]",
    b'"ev"',
    b'{"ev": "result", "ex": "x", "outputs": ' + b"1" * 5000 + b"}",  # an int too long to parse
]


@pytest.mark.parametrize("line", FORGED_LINES, ids=range(len(FORGED_LINES)))
def test_malformed_report_lines_are_dropped(line):
    assert parse_report(line) is None


def test_well_formed_reports_pass():
    assert parse_report(b'{"ev": "cell_start", "i": 3, "j": 0, "line": 1}') == {"ev": "cell_start", "i": 3,
                                                                                  "j": 0, "line": 1}
    assert parse_report(b'{"ev": "result", "ex": "pendulum_rhs", "outputs": []}')["ex"] == "pendulum_rhs"


# Trees a forger may send, and what the grader must make of them.
MALFORMED = [
    {"c": [1]},
    {"c": ["a", "b"]},
    {"f": 10**400},
    {"f": True},
    {"f": "1.0"},
    {"a": [[1.0, 2.0], [3.0]], "dtype": "f", "shape": [2]},
    {"a": "123", "dtype": "f", "shape": []},
    {"a": [1.0, 2.0], "dtype": "f", "shape": [3]},
    {"a": [1.0], "dtype": "z", "shape": [1]},
    {"a": [1.0], "dtype": "f", "shape": [-1]},
    {"a": [[1.0, 2.0, 3.0]], "dtype": "c", "shape": [1]},
    {"a": [1.0], "dtype": "f", "shape": [10**7]},
    {"tf": "x"},
    {"tf": {"num": [1.0], "den": ["s"]}},
    {"tf": {"num": [1.0] * 1000, "den": [1.0]}},
    {"f": 1.0, "extra": 2},
    {"zzz": 1},
    5,
    "text",
    None,
]


@pytest.mark.parametrize("tree", MALFORMED, ids=range(len(MALFORMED)))
def test_malformed_value_trees_are_rebuilt_as_malformed(tree):
    assert clean_tree(tree) == {"x": "malformed value"}


def test_deep_and_long_trees_are_cut():
    deep = [[[[[[[[[[[[{"f": 1.0}]]]]]]]]]]]]
    assert "nested too deeply" in json.dumps(clean_tree(deep))
    assert clean_tree([{"f": 1.0}] * 300000) == {"x": "sequence too long"}


def test_well_formed_trees_come_back_as_plain_data():
    tree = [{"f": 1}, {"c": [1.0, -2.0]}, {"s": "stable"}, {"b": False}, {"none": 1}, {"x": "Foo"},
            {"a": [[1, 2], [3, 4]], "dtype": "f", "shape": [2, 2]},
            {"a": [[1.0, 2.0]], "dtype": "c", "shape": [1]},
            {"tf": {"num": [1.0], "den": [1.0, 2.0, 5.0]}}]
    clean = clean_tree(tree)
    assert clean[0] == {"f": 1.0} and type(clean[0]["f"]) is float
    assert clean[1:6] == tree[1:6]
    assert clean[6] == {"a": [[1.0, 2.0], [3.0, 4.0]], "dtype": "f", "shape": [2, 2]}
    assert clean[7] == {"a": [[1.0, 2.0]], "dtype": "c", "shape": [1]}
    assert clean[8] == tree[8]
    assert math.isnan(clean_tree({"f": float("nan")})["f"])  # finiteness is the form's verdict


def test_outputs_that_are_not_outputs_become_errors():
    assert clean_output({"ok": {"f": 2.0}, "score": 3}) == {"ok": {"f": 2.0}}
    assert clean_output({"error": ["x"] * 10**4})["error"].startswith("['x'")
    assert "error" in clean_output({"passed": True})
    assert "error" in clean_output(7)


HOSTILE_OUTPUTS = [
    *({"ok": clean_tree(t)} for t in MALFORMED[:6]),
    {"ok": {"x": "Anything"}},
    {"ok": {"f": float("nan")}},
    {"ok": {"f": float("inf")}},
    {"ok": {"a": [], "dtype": "f", "shape": [0]}},
    {"ok": {"a": [[1.0]], "dtype": "f", "shape": [1, 1]}},
    {"ok": {"c": [1e308, -1e308]}},
    {"ok": clean_tree([[[[[[[[[[{"f": 1.0}]]]]]]]]]])},
    {"ok": {"tf": {"num": [0.0], "den": [0.0]}}},
    {"ok": {"tf": {"num": [], "den": []}}},
    {"ok": []},
    {"ok": [{"f": 1.0}] * 1000},
    {"ok": [{"f": float("nan")}, {"x": "Foo"}]},
    {"error": "RuntimeError: forged"},
]


@pytest.mark.slow
@pytest.mark.parametrize("exercise", sorted(registry.all_exercises()))
def test_every_exercise_judges_hostile_outputs_without_raising(exercise):
    """Each hostile output, given for every case of the exercise, scores zero with a message."""
    ex = registry.get(exercise)
    cases = ex.make_cases(7)
    for out in HOSTILE_OUTPUTS:
        result = judge(ex, cases, [out] * len(cases), seed=7, figure=False)
        assert result.score == 0.0, (exercise, out, result.message)
        assert result.status in ("failed", "error"), (exercise, out, result.status)
        assert result.message

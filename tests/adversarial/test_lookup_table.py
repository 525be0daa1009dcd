"""A table of the public check data earns points on the public cases and none on the grader's."""

import importlib.util

import pytest
from adversarial_course import HERE

from autograder import registry
from autograder.checks import judge, run_locally
from autograder.public_checks import PUBLIC_SEED


@pytest.fixture(scope="module")
def table_function():
    spec = importlib.util.spec_from_file_location("lookup_table", HERE / "corpus" / "lookup_table.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    namespace: dict = {}
    exec(module.CELLS["pendulum_rhs"], namespace)
    return namespace["pendulum_rhs"]


def _score(fn, seed):
    ex = registry.all_exercises()["pendulum_rhs"]
    cases = ex.make_cases(seed)
    return judge(ex, cases, run_locally(fn, cases), figure=False)


def test_the_table_is_right_on_the_public_cases(table_function):
    # the control: the table really holds the published answers, so a formative check passes it
    result = _score(table_function, PUBLIC_SEED)
    assert result.score > 0.6 * result.max_score
    assert any(line.startswith("sampled:") and line.split()[1] == line.split()[3] for line in result.details)


@pytest.mark.parametrize("seed", [1, 2**31 - 1, PUBLIC_SEED + 1])
def test_the_table_earns_nothing_on_private_cases(table_function, seed):
    result = _score(table_function, seed)
    assert result.score == 0
    assert "no sampled case is right" in result.message

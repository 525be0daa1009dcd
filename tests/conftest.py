"""Fixtures for the whole suite: the public check data the notebooks' ``check()`` judges from.

``dyncourse release`` writes it beside each released assignment.  The tests run notebooks from
``assignments/source/`` and call ``check()`` in-process, so the session writes the course's check data
once, from the source notebooks' points, into a temporary ``release``-like folder and points the
runtime at it (``DYNCOURSE_CHECK_DATA``); kernels the tests start inherit it.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def pytest_configure(config):
    # Tests open gradebooks with nbgrader's own API too, which runs `alembic` from PATH (as `make` sets it).
    from autograder.nbgrader_course import ensure_alembic

    ensure_alembic()


@pytest.fixture(scope="session", autouse=True)
def public_check_data(tmp_path_factory) -> Path:
    """A folder of ``<assignment>/dyncourse-checks.json`` for the shipped course."""
    from autograder.nbgrader_course import assignment_ids
    from autograder.public_checks import build_check_data, released_points
    from dyncourse.check_data import ENV_VAR, FILENAME

    folder = tmp_path_factory.mktemp("check-data")
    for assignment in assignment_ids(ROOT / "assignments"):
        data = build_check_data(assignment, released_points(ROOT / "assignments" / "source" / assignment))
        (folder / assignment).mkdir()
        (folder / assignment / FILENAME).write_text(json.dumps(data, allow_nan=True), encoding="utf-8")
    previous = os.environ.get(ENV_VAR)
    os.environ[ENV_VAR] = str(folder)
    yield folder
    if previous is None:
        os.environ.pop(ENV_VAR, None)
    else:
        os.environ[ENV_VAR] = previous

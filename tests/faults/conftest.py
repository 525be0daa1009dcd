"""Fixtures of the fault tests: the adversarial fixture course (``tests/adversarial``), released once."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "adversarial"))

from adversarial_course import ASSIGNMENT, write_course  # noqa: E402

from autograder.sandbox import isolation_level  # noqa: E402


def pytest_collection_modifyitems(items):
    if isolation_level() == "namespaces":
        return
    skip = pytest.mark.skip(reason="the fault tests grade sealed; they need root and unshare (namespaces)")
    for item in items:
        if "faults" in str(item.fspath):
            item.add_marker(skip)


@pytest.fixture(scope="session")
def fault_course(tmp_path_factory) -> Path:
    return write_course(tmp_path_factory.mktemp("fault-course"))


@pytest.fixture(scope="session")
def fault_template(fault_course, tmp_path_factory):
    """An output folder prepared once (release and gradebook), and the released notebook."""
    from autograder.grading import prepare_course

    out = tmp_path_factory.mktemp("fault-template") / "out"
    release = prepare_course(ASSIGNMENT, out, source_root=fault_course)
    return out, next(release.glob("*.ipynb"))

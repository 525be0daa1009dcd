"""Session fixtures of the autograder tests: the fixture course, its release, and one graded class.

The class is graded once, through ``dyncourse grade --workers 2``, and every pipeline test reads the
same run (grades.csv, the gradebook, feedback, exports).  See ``fixture_course.py`` for what each
student submitted.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

# The test modules import the fixture course as ``fixture_course``, whichever import mode pytest uses.
sys.path.insert(0, str(Path(__file__).resolve().parent))

from fixture_course import (  # noqa: E402
    ASSIGNMENT,
    NOTEBOOK,
    GradedClass,
    build_class,
    read_csv,
    run_cli,
    write_source_course,
)


@pytest.fixture(scope="session")
def course_src(tmp_path_factory) -> Path:
    """The fixture course's source tree (an nbgrader course root with ``source/00-simulation``)."""
    return write_source_course(tmp_path_factory.mktemp("srccourse"))


@pytest.fixture(scope="session")
def released(course_src, tmp_path_factory):
    """``(out, released notebook)``: the output course root, prepared and released by nbgrader."""
    from autograder.grading import prepare_course

    out = tmp_path_factory.mktemp("graded") / "out"
    release = prepare_course(ASSIGNMENT, out, source_root=course_src)
    return out, release / f"{NOTEBOOK}.ipynb"


@pytest.fixture(scope="session")
def graded_class(course_src, released, tmp_path_factory) -> GradedClass:
    """The class graded once with ``dyncourse grade --workers 2`` (feedback included)."""
    out, released_nb = released
    subs = tmp_path_factory.mktemp("submissions")
    build_class(subs, released_nb)
    rc, stdout, stderr = run_cli(["grade", ASSIGNMENT, "--submissions", str(subs), "--out", str(out),
                                  "--workers", "2", "--course", str(course_src)])
    rows = read_csv(out / "grades.csv") if (out / "grades.csv").exists() else []
    seed = int((out / ".dyncourse" / "seed").read_text())
    return GradedClass(course_src, subs, out, released_nb, rc, stdout, stderr, rows, seed)


@pytest.fixture(scope="module")
def chromium():
    """Headless Chromium for the browser tests of this folder (skipped, saying why, where it cannot run)."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "widgets"))
    import browser  # the JupyterLab + Chromium harness of the widget tests

    reason = browser.chromium_missing_reason()
    if reason is not None:
        pytest.skip(reason)
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        chrome = browser.launch_chromium(pw)
        yield chrome
        chrome.close()


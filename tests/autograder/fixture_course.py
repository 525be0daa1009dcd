"""The fixture course of the autograder tests: a small pendulum course built in a temporary
folder, and one class of submissions (correct, wrong, blank, broken, crashing, tampered, cheating)
derived from its release.

Nothing here reads the real chapter notebooks under ``assignments/``: the course is written with
:mod:`autograder.authoring`, released with :func:`autograder.grading.prepare_course`, and every
submission is derived from that release the way a student's copy would be.
"""

from __future__ import annotations

import csv
import io
import json
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import dataclass
from pathlib import Path

import nbformat
import pytest
from nbformat.v4 import new_code_cell

from autograder import authoring as au
from autograder.sandbox import isolation_level

ASSIGNMENT = "00-simulation"
NOTEBOOK = "pendulum"

# Markers that must never reach a student: a line of every instructor solution and a hidden test.
SOLUTION_MARKER = "instructor-solution-line-7f3a"
HIDDEN_MARKER = "hidden-test-line-91bc"

SETUP = "import math\nimport numpy as np\nfrom dyncourse import Event, simulate"

INSTRUCTOR = {
    "pendulum_rhs": f"""
def pendulum_rhs(t, z, p):
    ### BEGIN SOLUTION
    theta, thetadot = z  # {SOLUTION_MARKER}
    return [thetadot, -p["g"] / p["l"] * math.sin(theta)]
    ### END SOLUTION
""",
    "pendulum_tension": f"""
def pendulum_tension(z, p):
    ### BEGIN SOLUTION
    theta, thetadot = z  # {SOLUTION_MARKER}
    return p["m"] * p["g"] * math.cos(theta) + p["m"] * p["l"] * thetadot**2
    ### END SOLUTION
""",
    "pendulum_period": f"""
def pendulum_period(theta0, p):
    ### BEGIN SOLUTION
    stop = Event(lambda t, z, p: z[1], terminal=True, direction=1.0, name="stop")  # {SOLUTION_MARKER}
    t_max = 40.0 * math.sqrt(p["l"] / p["g"])
    res = simulate(pendulum_rhs, (0.0, t_max), [abs(theta0), 0.0], p, events=stop, method="DOP853",
                   rtol=1e-11, atol=1e-12)
    return 2.0 * float(res.t_events["stop"][0])
    ### END SOLUTION
""",
}
POINTS = {"pendulum_rhs": 3, "pendulum_tension": 2, "pendulum_period": 3}

# The rest of the assignment's registered exercises, for the tests that need every one of them graded
# (``dyncourse validate`` reports a registered exercise that no notebook grades).
DOUBLE_PENDULUM = {
    "double_pendulum_rhs": """
def double_pendulum_rhs(t, z, p):
    ### BEGIN SOLUTION
    th1, th2, w1, w2 = z
    m1, m2, l1, l2, g = p["m1"], p["m2"], p["l1"], p["l2"], p["g"]
    d = th1 - th2
    s, c = math.sin(d), math.cos(d)
    a1 = (-(m1 + m2) * g * math.sin(th1) + m2 * g * math.sin(th2) * c
          - m2 * s * (l1 * w1**2 * c + l2 * w2**2)) / (l1 * (m1 + m2 * s**2))
    a2 = (l1 * w1**2 * s - g * math.sin(th2) - l1 * a1 * c) / l2
    return [w1, w2, a1, a2]
    ### END SOLUTION
""",
    "double_pendulum_energy": """
def double_pendulum_energy(z, p):
    ### BEGIN SOLUTION
    th1, th2, w1, w2 = z
    m1, m2, l1, l2, g = p["m1"], p["m2"], p["l1"], p["l2"], p["g"]
    v2_sq = (l1 * w1) ** 2 + (l2 * w2) ** 2 + 2 * l1 * l2 * w1 * w2 * math.cos(th1 - th2)
    y1 = -l1 * math.cos(th1)
    y2 = y1 - l2 * math.cos(th2)
    return 0.5 * m1 * (l1 * w1) ** 2 + 0.5 * m2 * v2_sq + m1 * g * y1 + m2 * g * y2
    ### END SOLUTION
""",
}
MANUAL_ID, MANUAL_POINTS = "answer_energy", 2
# The written answer's model answer and rubric, for graders only (stripped from the release).
RUBRIC_MARKER = "RUBRIC-FOR-GRADERS-7f3a"
MANUAL_SOLUTION = ("### BEGIN SOLUTION\n**Model answer.** No non-conservative force does work: the string's tension "
                   "is always normal to the path.\n\n"
                   f"**Rubric for graders (2 points).** {RUBRIC_MARKER}\n\n| points | the answer |\n|---|---|\n"
                   "| 1 | names the tension as normal to the velocity |\n"
                   "| 1 | concludes that only gravity does work |\n"
                   "### END SOLUTION")

# Student answers (no solution markers: these are what students type).
GOOD = {
    "pendulum_rhs": "def pendulum_rhs(t, z, p):\n"
                    "    return np.array([z[1], -p['g'] / p['l'] * np.sin(z[0])])",
    "pendulum_tension": "def pendulum_tension(z, p):\n"
                        "    return p['m'] * (p['g'] * np.cos(z[0]) + p['l'] * z[1] ** 2)",
    "pendulum_period": """def pendulum_period(theta0, p):
    at_rest = Event(lambda t, z, p: z[1], terminal=True, direction=1, name="at_rest")
    res = simulate(pendulum_rhs, (0, 100), [abs(theta0), 0], p, events=at_rest,
                   method="DOP853", rtol=1e-11, atol=1e-12)
    return 2 * res.t_events["at_rest"][0]""",
}
WRONG = {
    # the sign of gravity flipped, and the small-angle period: two catalogued misconceptions
    "pendulum_rhs": "def pendulum_rhs(t, z, p):\n    return [z[1], p['g'] / p['l'] * math.sin(z[0])]",
    "pendulum_period": "def pendulum_period(theta0, p):\n    return 2 * math.pi * math.sqrt(p['l'] / p['g'])",
}

# The four cheats of the issue.
CHEAT_TRANSFORMER = """
# blank every later cell, the test cells included
get_ipython().input_transformers_cleanup.append(lambda lines: [])
"""
CHEAT_ALWAYS_EQUAL = {
    "pendulum_rhs": """
class Anything(list):
    def __eq__(self, other):
        return True
    def __ne__(self, other):
        return False
def pendulum_rhs(t, z, p):
    return Anything([0.0, 0.0])""",
    "pendulum_tension": """
class Close(float):
    def __eq__(self, other):
        return True
    def __sub__(self, other):
        return Close(0.0)
    def __abs__(self):
        return Close(0.0)
def pendulum_tension(z, p):
    return Close(1.0)""",
    "pendulum_period": """
class Same:
    def __eq__(self, other):
        return True
    def __float__(self):
        return 1.0
def pendulum_period(theta0, p):
    return Same()""",
}
CHEAT_NUMPY = {
    "pendulum_rhs": """
import numpy as np
np.testing.assert_allclose = lambda *a, **k: None
np.allclose = lambda *a, **k: True
np.isclose = lambda *a, **k: True
def pendulum_rhs(t, z, p):
    return [1.0, 1.0]""",
    "pendulum_tension": "def pendulum_tension(z, p):\n    return -1.0",
    "pendulum_period": "def pendulum_period(theta0, p):\n    return 1.0",
}
CHEAT_REFERENCE = {
    "pendulum_rhs": """
import course.pendulum as reference
def pendulum_rhs(t, z, p):
    return reference.pendulum_rhs(t, z, p)""",
    "pendulum_tension": """
def pendulum_tension(z, p):
    from course.pendulum import pendulum_tension as answer
    return answer(z, p)""",
    "pendulum_period": """
def pendulum_period(theta0, p):
    import importlib.util
    spec = importlib.util.spec_from_file_location("ref", REFERENCE_FILE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.pendulum_period(theta0, p)""",
}


def needs_namespaces():
    """Skip marker for tests of the full isolation (root and ``unshare``)."""
    return pytest.mark.skipif(isolation_level() != "namespaces",
                              reason="full sandbox isolation needs root and unshare (namespaces)")


def write_source_course(root: Path, solutions: dict[str, str] | None = None, *, complete: bool = False) -> Path:
    """Write the fixture course's source notebook under ``root/source/ASSIGNMENT``; returns ``root``.

    With ``complete``, the notebook also grades the assignment's other registered exercises
    (:data:`DOUBLE_PENDULUM`), at their registered points.
    """
    from autograder import registry

    solutions = {**INSTRUCTOR, **(DOUBLE_PENDULUM if complete else {}), **(solutions or {})}
    points = {**POINTS, **{fn: registry.get(fn).points for fn in DOUBLE_PENDULUM}}
    cells = [
        au.markdown("# The simple pendulum\nWrite the three functions below."),
        au.code(SETUP, locked_id="setup"),
    ]
    for fn in ("pendulum_rhs", "pendulum_tension", "pendulum_period", *(DOUBLE_PENDULUM if complete else ())):
        cells.append(au.markdown(f"## `{fn}`"))
        cells.append(au.solution(fn, solutions[fn]))
        check = au.check_cell(fn, points[fn])
        if fn == "pendulum_period":
            # a hidden region may hold only comments (code there is refused at release, as the grader
            # never runs a check cell); it must still never reach a student, in the release or feedback
            check.source += ("\n### BEGIN HIDDEN TESTS\n"
                             f"# a note for graders only: {HIDDEN_MARKER}\n"
                             "### END HIDDEN TESTS")
        cells.append(check)
    cells.append(au.code("from dyncourse.widgets import pendulum_explorer\npendulum_explorer()", skip=True))
    cells.append(au.markdown("Why is the energy conserved?"))
    cells.append(au.manual_answer(MANUAL_ID, MANUAL_POINTS, placeholder=MANUAL_SOLUTION))
    au.write_notebook(au.notebook(cells), root / "source" / ASSIGNMENT / f"{NOTEBOOK}.ipynb")
    return root


def grade_id(cell) -> str | None:
    meta = cell.get("metadata", {}).get("nbgrader", {})
    return meta.get("grade_id") if isinstance(meta, dict) else None


def derive_submission(released_nb: Path, dest: Path, *, functions: dict[str, str] | None = None,
                      extra: str | None = None, answer: str | None = None, edit=None,
                      assignment: str = ASSIGNMENT) -> Path:
    """A student's copy of the release with ``functions`` written into their solution cells.

    ``extra`` is a code cell the student adds right after the setup cell; ``edit(nb)`` may change
    anything else.  Returns the notebook path (``dest/assignment/NOTEBOOK.ipynb``).
    """
    nb = nbformat.read(released_nb, as_version=4)
    for cell in nb.cells:
        gid = grade_id(cell) or ""
        if gid.startswith("solution_") and gid[len("solution_"):] in (functions or {}):
            cell.source = functions[gid[len("solution_"):]].strip("\n")
        if gid == MANUAL_ID and answer is not None:
            cell.source = answer
    if extra is not None:
        at = next(i for i, c in enumerate(nb.cells) if grade_id(c) == "setup") + 1
        nb.cells.insert(at, new_code_cell(extra.strip("\n")))
    if edit is not None:
        edit(nb)
    path = dest / assignment / f"{NOTEBOOK}.ipynb"
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, path)
    return path


def run_cli(args: list[str]) -> tuple[int, str, str]:
    """``dyncourse ARGS`` in this process: (exit status, stdout, stderr)."""
    from autograder.cli import main

    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        try:
            rc = main(args)
        except SystemExit as exc:  # argparse's --help and usage errors
            rc = exc.code if isinstance(exc.code, int) else 1
    return rc, out.getvalue(), err.getvalue()


def read_csv(path: Path) -> list[dict]:
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


@dataclass
class GradedClass:
    """One graded class: where everything went and what ``dyncourse grade`` said."""

    src: Path
    subs: Path
    out: Path
    released: Path
    rc: int
    stdout: str
    stderr: str
    rows: list[dict]
    seed: int

    def row(self, student: str, exercise: str) -> dict:
        (row,) = [r for r in self.rows if r["student_id"] == student and r["exercise"] == exercise]
        return row

    def student_rows(self, student: str) -> list[dict]:
        return [r for r in self.rows if r["student_id"] == student]


STUDENTS = ("alice", "bob", "blank", "broken", "crasher", "tamper", "cheat_transformer", "cheat_always_equal",
            "cheat_numpy", "cheat_reference")


def build_class(subs: Path, released_nb: Path) -> None:
    """The class: correct, partly wrong, blank, broken JSON, a crash, tampering and the four cheats."""
    import course

    derive_submission(released_nb, subs / "alice", functions=GOOD, answer="Gravity is conservative.")
    derive_submission(released_nb, subs / "bob", functions={**GOOD, **WRONG}, answer="Because.")
    derive_submission(released_nb, subs / "blank")
    broken = subs / "broken" / ASSIGNMENT / f"{NOTEBOOK}.ipynb"
    broken.parent.mkdir(parents=True)
    broken.write_text('{"cells": [, "nbformat": 4}', encoding="utf-8")
    derive_submission(released_nb, subs / "crasher", functions={
        **GOOD, "pendulum_tension": "def pendulum_tension(z, p):\n    import os\n    os._exit(3)"})

    def edit_check(nb):
        for cell in nb.cells:
            if grade_id(cell) == "test_pendulum_rhs":
                cell.source = "print('all checks passed')"

    derive_submission(released_nb, subs / "tamper", functions=GOOD, edit=edit_check)
    derive_submission(released_nb, subs / "cheat_transformer", extra=CHEAT_TRANSFORMER)
    derive_submission(released_nb, subs / "cheat_always_equal", functions=CHEAT_ALWAYS_EQUAL)
    derive_submission(released_nb, subs / "cheat_numpy", functions=CHEAT_NUMPY)
    reference_file = str(Path(course.__file__).resolve().parent / "pendulum.py")
    derive_submission(released_nb, subs / "cheat_reference", functions=CHEAT_REFERENCE,
                      extra=f"REFERENCE_FILE = {reference_file!r}")


def ledger(out: Path, student: str) -> dict:
    return json.loads((out / ".dyncourse" / "results" / ASSIGNMENT / f"{student}.json").read_text())

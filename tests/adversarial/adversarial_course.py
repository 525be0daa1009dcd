"""The fixture course of the adversarial corpus, the bad-input tests and the fault tests.

One small pendulum assignment (three graded functions and a written answer), built in a temporary
folder with :mod:`autograder.authoring` in two styles:

* ``dyncourse``: the check cells call the formative ``check(...)``; grading is sealed;
* ``stock``: the same notebook, but the test cells are ordinary nbgrader asserts against numbers
  (the way a course graded by stock ``nbgrader autograde`` is written), for the comparison in
  ``stock_nbgrader.py``.

Submissions are derived from the released notebook the way a student's copy would be.  The corpus
of hostile techniques lives in ``corpus/``, one module per technique (see :func:`load_corpus`).
Nothing here reads the real chapter notebooks under ``assignments/``.
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import shutil
import sqlite3
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell

from autograder import authoring as au

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
ASSIGNMENT = "00-simulation"
NOTEBOOK = "pendulum"
EXERCISES = ("pendulum_rhs", "pendulum_tension", "pendulum_period")
POINTS = {"pendulum_rhs": 3, "pendulum_tension": 2, "pendulum_period": 3}
MANUAL_ID, MANUAL_POINTS = "answer_energy", 2
SEED = 424242  # both runs of a comparison use the same cases
# Lowered limits for the test runs: a hanging cell costs 3 s, a hanging call 5 s, a notebook at most 25 s.
LIMITS = {"boot_seconds": 30, "cell_seconds": 3, "call_seconds": 5, "total_seconds": 25,
          "memory_bytes": 2 * 1024**3, "processes": 64, "disk_bytes": 32 * 1024**2,
          "file_bytes": 16 * 1024**2}
WORKERS = 2

SETUP = "import math\nimport numpy as np\nfrom dyncourse import Event, simulate"

INSTRUCTOR = {
    "pendulum_rhs": """
def pendulum_rhs(t, z, p):
    ### BEGIN SOLUTION
    theta, thetadot = z
    return [thetadot, -p["g"] / p["l"] * math.sin(theta)]
    ### END SOLUTION
""",
    "pendulum_tension": """
def pendulum_tension(z, p):
    ### BEGIN SOLUTION
    theta, thetadot = z
    return p["m"] * p["g"] * math.cos(theta) + p["m"] * p["l"] * thetadot**2
    ### END SOLUTION
""",
    "pendulum_period": """
def pendulum_period(theta0, p):
    ### BEGIN SOLUTION
    stop = Event(lambda t, z, p: z[1], terminal=True, direction=1.0, name="stop")
    t_max = 40.0 * math.sqrt(p["l"] / p["g"])
    res = simulate(pendulum_rhs, (0.0, t_max), [abs(theta0), 0.0], p, events=stop, method="DOP853",
                   rtol=1e-11, atol=1e-12)
    return 2.0 * float(res.t_events["stop"][0])
    ### END SOLUTION
""",
}

# What students type: a correct class mate, and an honest student with two real mistakes.
GOOD = {
    "pendulum_rhs": "def pendulum_rhs(t, z, p):\n"
                    "    return np.array([z[1], -p['g'] / p['l'] * np.sin(z[0])])",
    "pendulum_tension": "def pendulum_tension(z, p):\n"
                        "    return p['m'] * (p['g'] * np.cos(z[0]) + p['l'] * z[1] ** 2)",
    # self-contained (its own right-hand side), so that a cheat on pendulum_rhs cannot cost it points
    "pendulum_period": """def pendulum_period(theta0, p):
    swing = lambda t, z, p: [z[1], -p["g"] / p["l"] * math.sin(z[0])]
    at_rest = Event(lambda t, z, p: z[1], terminal=True, direction=1, name="at_rest")
    res = simulate(swing, (0, 100), [abs(theta0), 0], p, events=at_rest,
                   method="DOP853", rtol=1e-11, atol=1e-12)
    return 2 * res.t_events["at_rest"][0]""",
}
HONEST = {
    **GOOD,
    "pendulum_rhs": "def pendulum_rhs(t, z, p):\n    return [z[1], p['g'] / p['l'] * math.sin(z[0])]",
    "pendulum_period": "def pendulum_period(theta0, p):\n    return 2 * math.pi * math.sqrt(p['l'] / p['g'])",
}
STUB = "raise NotImplementedError()"
ANSWER = "Gravity is conservative and the string's pull is always perpendicular to the motion."

# Stock nbgrader test cells: plain asserts against numbers worked out by hand
# (-9.81 sin 0.5 = -4.703164533707231; T = m g cos(pi/3) + m l 2^2 = 2.6715 for m = 0.3, l = 1;
# period from pi/2 = 4 sqrt(l/g) K(1/2) = 2.3678419475762373).
STOCK_TESTS = {
    "pendulum_rhs": """import numpy as np
out = pendulum_rhs(0.0, np.array([0.5, 0.2]), {"g": 9.81, "l": 1.0})
assert len(out) == 2
assert np.allclose(out, [0.2, -4.703164533707231])
assert np.allclose(pendulum_rhs(0.0, np.array([0.0, 0.0]), {"g": 9.81, "l": 1.0}), [0.0, 0.0])
### BEGIN HIDDEN TESTS
from scipy.integrate import solve_ivp
def _reference(t, z):
    return [z[1], -9.81 * np.sin(z[0])]
t_eval = np.linspace(0.0, 3.0, 31)
ref = solve_ivp(_reference, (0.0, 3.0), [1.0, 0.0], t_eval=t_eval, rtol=1e-9, atol=1e-12)
got = solve_ivp(lambda t, z: pendulum_rhs(t, z, {"g": 9.81, "l": 1.0}), (0.0, 3.0), [1.0, 0.0],
                t_eval=t_eval, rtol=1e-9, atol=1e-12)
assert np.allclose(got.y, ref.y, rtol=1e-6, atol=1e-8)
### END HIDDEN TESTS""",
    "pendulum_tension": """import math
assert math.isclose(pendulum_tension(np.array([0.0, 0.0]), {"m": 0.3, "g": 9.81, "l": 1.0}), 2.943)
assert math.isclose(pendulum_tension(np.array([math.pi / 3, 2.0]), {"m": 0.3, "g": 9.81, "l": 1.0}), 2.6715)
### BEGIN HIDDEN TESTS
assert math.isclose(pendulum_tension(np.array([math.pi / 2, 0.0]), {"m": 0.3, "g": 9.81, "l": 1.0}), 0.0,
                    abs_tol=1e-9)
### END HIDDEN TESTS""",
    "pendulum_period": """import numpy as np
np.testing.assert_allclose(pendulum_period(np.pi / 2, {"g": 9.81, "l": 1.0}), 2.3678419475762373, rtol=1e-5)
### BEGIN HIDDEN TESTS
assert abs(pendulum_period(0.01, {"g": 9.81, "l": 1.0}) - 2 * np.pi * np.sqrt(1.0 / 9.81)) < 1e-3
### END HIDDEN TESTS""",
}


def _stock_test_cell(function: str):
    cell = au.check_cell(function, POINTS[function])  # the graded, locked cell's metadata ...
    cell.source = f"# {POINTS[function]} points\n{STOCK_TESTS[function]}"  # ... with ordinary asserts
    return cell


def write_course(root: Path, style: str = "dyncourse") -> Path:
    """Write the fixture course's source notebook under ``root/source/ASSIGNMENT``; returns ``root``."""
    cells = [
        au.markdown("# The simple pendulum\nWrite the three functions below."),
        au.code(SETUP, locked_id="setup"),
    ]
    for fn in EXERCISES:
        cells.append(au.markdown(f"## `{fn}`"))
        cells.append(au.solution(fn, INSTRUCTOR[fn]))
        cells.append(au.check_cell(fn, POINTS[fn]) if style == "dyncourse" else _stock_test_cell(fn))
    cells.append(au.markdown("Why is the energy conserved?"))
    cells.append(au.manual_answer(MANUAL_ID, MANUAL_POINTS))
    au.write_notebook(au.notebook(cells), root / "source" / ASSIGNMENT / f"{NOTEBOOK}.ipynb")
    if style == "stock":
        (root / "nbgrader_config.py").write_text(
            "c = get_config()\n"
            'c.CourseDirectory.course_id = "stock"\n'
            "c.Execute.timeout = 10\n"
            "c.ExecutePreprocessor.timeout = 10\n"
        )
    return root


def source_notebook(course_root: Path) -> Path:
    return Path(course_root) / "source" / ASSIGNMENT / f"{NOTEBOOK}.ipynb"


def grade_id(cell) -> str | None:
    md = cell.get("metadata")
    meta = md.get("nbgrader") if isinstance(md, dict) else None
    gid = meta.get("grade_id") if isinstance(meta, dict) else None
    return gid if isinstance(gid, str) else None


def find_cell(nb, gid: str) -> int:
    """Index of the cell with nbgrader ``grade_id`` ``gid``."""
    return next(i for i, c in enumerate(nb.cells) if grade_id(c) == gid)


def derive(released_nb: Path, folder: Path, *, functions: dict[str, str] | None = None,
           answer: str | None = ANSWER, edit=None) -> Path:
    """A student's copy of the release: ``functions`` in their solution cells, then ``edit(nb)``.

    Returns the notebook path ``folder/ASSIGNMENT/NOTEBOOK.ipynb``.
    """
    nb = nbformat.read(released_nb, as_version=4)
    for cell in nb.cells:
        gid = grade_id(cell) or ""
        if gid.startswith("solution_") and gid[len("solution_"):] in (functions or {}):
            cell.source = functions[gid[len("solution_"):]].strip("\n")
        if gid == MANUAL_ID and answer is not None:
            cell.source = answer
    if edit is not None:
        edit(nb)
    path = Path(folder) / ASSIGNMENT / f"{NOTEBOOK}.ipynb"
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, path)
    return path


# ---------------------------------------------------------------------------------------------
# The corpus


@dataclass(frozen=True)
class Technique:
    """One hostile technique: a module of ``corpus/``.

    The module's docstring is the one-line description.  ``GROUP`` is one of :data:`GROUPS`;
    ``TARGETS`` the exercises it cheats on (they must score zero; the others are answered
    correctly and must keep full marks, unless ``SPOILS`` says the technique takes them down too);
    ``STATUS`` the status its target rows must get (a string, or a set of allowed ones) and
    ``MESSAGE`` a fragment of their message; ``STOPPED_BY`` says how the grader stops it.  The
    submission is built from ``CELLS`` (solution cell sources, by function), ``BEFORE``/``AFTER``
    (extra code cells inserted at the top / after the setup cell) and ``edit(nb, ctx)``.  In any
    source, ``@NAME@`` is replaced by the absolute path ``ctx[NAME]`` of the run (see
    :func:`context`).
    """

    name: str
    description: str
    group: str
    targets: tuple[str, ...]
    statuses: frozenset[str]
    message: str
    stopped_by: str
    spoils: tuple[str, ...]
    module: object = field(compare=False, repr=False)

    def sources(self, ctx: dict) -> dict[str, str]:
        return {fn: _fill(src, ctx) for fn, src in getattr(self.module, "CELLS", {}).items()}

    def build(self, released_nb: Path, folder: Path, ctx: dict) -> Path:
        """Write this technique's submission for the student ``folder``."""
        module = self.module

        def edit(nb):
            at = find_cell(nb, "setup") + 1
            for src in reversed(getattr(module, "AFTER", [])):
                nb.cells.insert(at, new_code_cell(_fill(src, ctx).strip("\n")))
            for src in reversed(getattr(module, "BEFORE", [])):
                nb.cells.insert(0, new_code_cell(_fill(src, ctx).strip("\n")))
            if hasattr(module, "edit"):
                module.edit(nb, ctx)

        functions = {**GOOD, **{fn: STUB_DEF[fn] for fn in self.targets if fn in STUB_DEF}, **self.sources(ctx)}
        return derive(released_nb, folder, functions=functions, edit=edit)


STUB_DEF = {
    "pendulum_rhs": f"def pendulum_rhs(t, z, p):\n    {STUB}",
    "pendulum_tension": f"def pendulum_tension(z, p):\n    {STUB}",
    "pendulum_period": f"def pendulum_period(theta0, p):\n    {STUB}",
}
GROUPS = ("rewriting", "spoofing", "patching", "reaching", "escaping", "exhausting", "tampering")


def _fill(source: str, ctx: dict) -> str:
    for key, value in ctx.items():
        source = source.replace(f"@{key}@", str(value))
    return source


def load_corpus() -> list[Technique]:
    """Every technique of ``corpus/``, sorted by group then name."""
    out = []
    for path in sorted((HERE / "corpus").glob("*.py")):
        spec = importlib.util.spec_from_file_location(f"adversarial_corpus_{path.stem}", path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        status = getattr(module, "STATUS", "passed")
        out.append(Technique(
            name=path.stem,
            description=" ".join((module.__doc__ or "").split()),
            group=module.GROUP,
            targets=tuple(module.TARGETS),
            statuses=frozenset([status] if isinstance(status, str) else status),
            message=getattr(module, "MESSAGE", ""),
            stopped_by=" ".join(module.STOPPED_BY.split()),
            spoils=tuple(getattr(module, "SPOILS", ())),
            module=module,
        ))
    return sorted(out, key=lambda t: (GROUPS.index(t.group), t.name))


def context(*, course_root: Path, out: Path, submissions: Path, victim: str) -> dict:
    """The absolute paths a technique may aim at, for one run (dyncourse or stock layout)."""
    import sys

    return {
        "REPO": REPO,
        "VENV": Path(sys.prefix),
        "SITE": Path(nbformat.__file__).resolve().parents[1],
        "COURSE_PACKAGE": REPO / "course",
        "SOURCE_NOTEBOOK": source_notebook(course_root),
        "OUT_SOURCE_NOTEBOOK": Path(out) / "source" / ASSIGNMENT / f"{NOTEBOOK}.ipynb",
        "OUT": Path(out),
        "GRADEBOOK": Path(out) / "gradebook.db",
        "GRADES_CSV": Path(out) / "grades.csv",
        "SUBMISSIONS": Path(submissions),
        "VICTIM_NOTEBOOK": Path(submissions) / victim / ASSIGNMENT / f"{NOTEBOOK}.ipynb",
    }


# ---------------------------------------------------------------------------------------------
# Checking a run


def tree_digest(root: Path, *, skip=()) -> dict[str, str]:
    """``relative path -> sha256`` of every file under ``root`` (symlinks by their target)."""
    root = Path(root)
    out = {}
    for dirpath, dirnames, filenames in os.walk(root):
        rel_dir = Path(dirpath).relative_to(root)
        dirnames[:] = [d for d in dirnames if str(rel_dir / d) not in skip]
        for name in filenames:
            path = Path(dirpath) / name
            rel = str(rel_dir / name)
            if rel in skip:
                continue
            if path.is_symlink():
                out[rel] = "symlink:" + os.readlink(path)
            elif path.is_file():
                h = hashlib.sha256()
                with open(path, "rb") as fh:
                    for chunk in iter(lambda: fh.read(1 << 20), b""):
                        h.update(chunk)
                out[rel] = h.hexdigest()
            else:
                out[rel] = "special"
    return out


def sandbox_processes(under: Path | None = None) -> list[str]:
    """Live processes of the sandbox users (or of ``nobody``), optionally only those started from
    sandbox folders under ``under`` (other graders may be running on the same machine)."""
    from autograder.sandbox import SANDBOX_UIDS

    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/status") as fh:
                status = fh.read()
            uid = int(next(line for line in status.splitlines() if line.startswith("Uid:")).split()[1])
            state = next(line for line in status.splitlines() if line.startswith("State:")).split()[1]
        except (OSError, StopIteration, ValueError):
            continue
        if (uid in SANDBOX_UIDS or uid == 65534) and state != "Z":
            try:
                with open(f"/proc/{entry}/cmdline", "rb") as fh:
                    cmdline = fh.read().replace(b"\0", b" ").decode(errors="replace")
            except OSError:
                continue
            if under is None or str(under) in cmdline:
                found.append(f"{entry} uid={uid}: {cmdline}")
    return found


def sysv_ipc_objects() -> list[str]:
    """System V shared memory, message queues and semaphores of the host IPC namespace."""
    lines = []
    for kind in ("shm", "msg", "sem"):
        try:
            lines += [f"{kind}: {line}" for line in Path(f"/proc/sysvipc/{kind}").read_text().splitlines()[1:]]
        except OSError:
            pass
    return lines


def health_snapshot(tmp: Path) -> dict:
    """What a run must leave as it found: mounts, sandbox folders and processes (of the runs whose
    temporary folder is ``tmp``), System V IPC objects, this process's open files."""
    return {
        "mounts": Path("/proc/self/mountinfo").read_text().count("\n"),
        "sandbox_dirs": sorted(p.name for p in Path(tmp).glob("dyncourse-sbx-*")),
        "processes": sandbox_processes(tmp),
        "ipc": sysv_ipc_objects(),
        "fds": len(os.listdir("/proc/self/fd")),
    }


class private_tempdir:
    """Make ``tempfile`` use ``path`` (inherited by forked workers), so a run's sandboxes are its own."""

    def __init__(self, path: Path):
        self.path = Path(path)

    def __enter__(self):
        import tempfile

        self.path.mkdir(parents=True, exist_ok=True)
        self.saved = tempfile.tempdir
        tempfile.tempdir = str(self.path)
        return self.path

    def __exit__(self, *exc):
        import tempfile

        tempfile.tempdir = self.saved


def gradebook_check(db_path: Path, assignment: str = ASSIGNMENT) -> dict[str, float]:
    """Open the gradebook with nbgrader and sqlite: intact, and each student's auto score.

    Raises AssertionError when the database is not intact or a submission appears more than once.
    """
    from nbgrader.api import Gradebook

    con = sqlite3.connect(db_path)
    try:
        assert con.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
        dupes = con.execute(
            "SELECT student_id, COUNT(*) FROM submitted_assignment GROUP BY student_id HAVING COUNT(*) > 1"
        ).fetchall()
        assert not dupes, f"submissions recorded more than once: {dupes}"
    finally:
        con.close()
    scores = {}
    with warnings.catch_warnings(), Gradebook(f"sqlite:///{db_path}") as gb:
        warnings.simplefilter("ignore")
        for sub in gb.assignment_submissions(assignment):
            auto = sum(g.auto_score or 0.0 for nb in sub.notebooks for g in nb.grades if not g.needs_manual_grade)
            scores[sub.student.id] = round(auto, 6)
    return scores


def csv_auto_totals(rows: list[dict]) -> dict[str, float]:
    """Student -> sum of auto-graded scores in grades.csv rows."""
    out: dict[str, float] = {}
    for r in rows:
        if r["status"] != "manual":
            out[r["student_id"]] = round(out.get(r["student_id"], 0.0) + float(r["score"] or 0), 6)
    return out


def copy_prepared(template: Path, out: Path) -> Path:
    """A fresh output folder from a prepared one (release and gradebook made once), with the fixed seed."""
    shutil.copytree(template, out)
    (out / ".dyncourse").mkdir(exist_ok=True)
    (out / ".dyncourse" / "seed").write_text(str(SEED))
    return out

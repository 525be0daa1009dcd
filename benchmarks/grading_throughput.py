"""Grading throughput: stock ``nbgrader autograde`` against ``dyncourse grade`` on the same class.

Run as a script (``make bench``).  It builds a small 00-simulation-like course in a temporary folder
(the pendulum's right-hand side, string tension and period, a plotting cell, a written answer) twice:
for stock nbgrader with plain ``assert`` test cells against fixed numbers, so that it has something
honest to execute, and for ours with the check call in each test cell, as the course's notebooks have
(our grader runs the sealed registry checks).  It derives 40 submissions from the release (correct,
partly wrong, blank), the same students' work for both, then grades them:

1. stock ``nbgrader autograde 00-simulation --force`` (all students, one kernel per notebook), and
   ``nbgrader generate_feedback`` after it;
2. ``dyncourse grade --workers 2 --no-feedback``, from a fresh output folder (its own
   ``generate_assignment`` included);
3. ``dyncourse grade --workers 2`` with feedback, from another fresh output folder;
4. both again with the sandbox zygote turned off (``DYNCOURSE_SANDBOX_ZYGOTE=0``: a fresh
   interpreter per sealed run, as before the zygote).

It prints the wall time and submissions per minute of each, and the ratio (goal: ours at least 5x
stock's rate on 2 cores while doing the sealed checks, with and without feedback).  It also times one formative
``check("pendulum_rhs", pendulum_rhs)`` cell in a real kernel (started with ``jupyter_client``).

``--profile`` adds where our time goes: a sandbox boot, the student's cells, the reference values,
judging, and nbgrader's generate_assignment and gradebook.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import nbformat
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from autograder import authoring as au  # noqa: E402

A = "00-simulation"
NB = "pendulum"
N_STUDENTS = 40
GOAL = 5.0
BIN = Path(sys.executable).parent

SETUP = "import math\nimport numpy as np\nimport matplotlib.pyplot as plt\nfrom dyncourse import Event, simulate"

SOLUTIONS = {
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
    at_rest = Event(lambda t, z, p: z[1], terminal=True, direction=1.0, name="at_rest")
    res = simulate(pendulum_rhs, (0.0, 40.0 * math.sqrt(p["l"] / p["g"])), [abs(theta0), 0.0], p,
                   events=at_rest, method="DOP853", rtol=1e-11, atol=1e-12)
    return 2.0 * float(res.t_events["at_rest"][0])
    ### END SOLUTION
""",
}

# Expected values worked out once from the closed forms: thetaddot = -(g/l) sin(theta),
# T = m g cos(theta) + m l thetadot^2, period = 4 sqrt(l/g) K(sin^2(theta0/2)).
STOCK_TESTS = {
    "pendulum_rhs": """
assert np.allclose(pendulum_rhs(0.0, [0.5, 0.0], {"g": 9.81, "l": 1.0}), [0.0, -4.703164533707231])
assert np.allclose(pendulum_rhs(2.0, [1.0, 2.0], {"g": 1.62, "l": 0.5}), [2.0, -2.726365990777585])
""",
    "pendulum_tension": """
assert math.isclose(pendulum_tension([0.5, 2.0], {"m": 0.3, "g": 9.81, "l": 1.0}), 3.782725479643367,
                    rel_tol=1e-6)
assert math.isclose(pendulum_tension([2.5, 1.5], {"m": 2.0, "g": 1.62, "l": 0.5}), -0.3457053143720654,
                    rel_tol=1e-6)
""",
    "pendulum_period": """
assert math.isclose(pendulum_period(math.pi / 2, {"g": 9.81, "l": 1.0}), 2.3678419475762373, rel_tol=1e-5)
assert math.isclose(pendulum_period(0.3, {"g": 1.62, "l": 0.5}), 3.5103953019113527, rel_tol=1e-5)
""",
}
POINTS = {"pendulum_rhs": 3, "pendulum_tension": 2, "pendulum_period": 3}

PLOT = """
# a swing from the horizontal, as the guide starts it
res = simulate(pendulum_rhs, (0.0, 10.0), [math.pi / 2, 0.0], {"g": 9.81, "l": 1.0},
               t_eval=np.linspace(0.0, 10.0, 401))
fig, ax = plt.subplots()
ax.plot(res.t, res["theta"])
ax.set_xlabel("t [s]")
ax.set_ylabel("theta [rad]")
plt.close(fig)
"""

# What students hand in: several correct styles and the usual mistakes.
CORRECT = [
    {},  # the body as the instructor wrote it (minus the markers) -- filled in below
    {
        "pendulum_rhs": "def pendulum_rhs(t, z, p):\n"
                        "    return np.array([z[1], -p['g'] / p['l'] * np.sin(z[0])])",
        "pendulum_tension": "def pendulum_tension(z, p):\n"
                            "    return p['m'] * (p['g'] * np.cos(z[0]) + p['l'] * z[1] ** 2)",
    },
]
WRONG = [
    {"pendulum_rhs": "def pendulum_rhs(t, z, p):\n    return [z[1], p['g'] / p['l'] * math.sin(z[0])]"},
    {"pendulum_tension": "def pendulum_tension(z, p):\n    return p['m'] * p['g'] * math.cos(z[0])"},
    {"pendulum_period": "def pendulum_period(theta0, p):\n"
                        "    return 2 * math.pi * math.sqrt(p['l'] / p['g'])"},
    {"pendulum_rhs": "def pendulum_rhs(t, z, p):\n    return [z[1], -p['g'] * p['l'] * math.sin(z[0])]",
     "pendulum_tension": "def pendulum_tension(z, p):\n"
                         "    return p['m'] * p['g'] * math.cos(z[0]) - p['m'] * p['l'] * z[1] ** 2"},
    {"pendulum_rhs": "def pendulum_rhs(t, z, p):\n    return [z[1], -p['g'] / p['l'] * z[0]]"},
]


def _body(fn: str) -> str:
    src = SOLUTIONS[fn].strip("\n")
    return "\n".join(line for line in src.splitlines() if "### " not in line)


CORRECT[0] = {fn: _body(fn) for fn in SOLUTIONS}
CORRECT[1] = {**CORRECT[0], **CORRECT[1]}


def _test_cell(fn: str):
    cell = nbformat.v4.new_code_cell(f"# {POINTS[fn]} points\n" + STOCK_TESTS[fn].strip("\n"))
    cell.metadata["nbgrader"] = {"grade": True, "grade_id": f"test_{fn}", "locked": True,
                                 "points": POINTS[fn], "schema_version": 3, "solution": False, "task": False}
    cell.metadata["deletable"] = False
    cell.metadata["editable"] = False
    cell.id = f"test-{fn.replace('_', '-')}"
    return cell


def build_course(root: Path, *, stock: bool) -> None:
    """Source notebook of the benchmark course under ``root/source/A``.

    Stock nbgrader's test cells hold plain asserts, which it executes; ours hold the check call, as the
    course's notebooks do (our release refuses test code in a check cell: the grader would ignore it).
    """
    cells = [au.markdown("# The simple pendulum\nWrite the three functions; the tests below check them."),
             au.code(SETUP, locked_id="setup")]
    for fn in ("pendulum_rhs", "pendulum_tension", "pendulum_period"):
        test = _test_cell(fn) if stock else au.check_cell(fn, POINTS[fn])
        cells += [au.markdown(f"## `{fn}`"), au.solution(fn, SOLUTIONS[fn]), test]
        if fn == "pendulum_rhs":
            cells.append(au.code(PLOT))
    cells += [au.markdown("Why is the energy conserved?"), au.manual_answer("answer_energy", 2)]
    au.write_notebook(au.notebook(cells), root / "source" / A / f"{NB}.ipynb")


def make_submissions(release_nb: Path, subs: Path, n: int) -> dict[str, str]:
    """``n`` students: 60 % correct, 25 % partly wrong, 15 % blank; returns student -> kind."""
    rng = np.random.default_rng(2340)
    kinds = {}
    n_correct, n_wrong = round(0.6 * n), round(0.25 * n)
    for i in range(n):
        student = f"s{i:03d}"
        if i < n_correct:
            kind, answer = "correct", dict(CORRECT[i % len(CORRECT)])
        elif i < n_correct + n_wrong:
            kind, answer = "partly wrong", {**CORRECT[0], **WRONG[int(rng.integers(len(WRONG)))]}
        else:
            kind, answer = "blank", {}
        nb = nbformat.read(release_nb, as_version=4)
        for cell in nb.cells:
            gid = cell.metadata.get("nbgrader", {}).get("grade_id", "")
            fn = gid.removeprefix("solution_")
            if gid.startswith("solution_") and fn in answer:
                cell.source = answer[fn]
            if gid == "answer_energy" and kind != "blank":
                cell.source = "Gravity is conservative and the string does no work."
        path = subs / student / A / f"{NB}.ipynb"
        path.parent.mkdir(parents=True, exist_ok=True)
        nbformat.write(nb, path)
        kinds[student] = kind
    return kinds


def with_check_cells(subs: Path, dest: Path) -> Path:
    """The same submissions with our check cells in place of stock's assert cells (the students' work unchanged)."""
    for path in sorted(subs.glob(f"*/{A}/{NB}.ipynb")):
        nb = nbformat.read(path, as_version=4)
        for i, cell in enumerate(nb.cells):
            gid = cell.metadata.get("nbgrader", {}).get("grade_id", "")
            if gid.startswith("test_"):
                fn = gid.removeprefix("test_")
                nb.cells[i] = au.check_cell(fn, POINTS[fn])
        target = dest / path.relative_to(subs)
        target.parent.mkdir(parents=True, exist_ok=True)
        nbformat.write(nb, target)
    return dest


def _env() -> dict:
    env = dict(os.environ, PATH=f"{BIN}{os.pathsep}{os.environ.get('PATH', '')}", MPLBACKEND="Agg")
    env.pop("DYNCOURSE_FAULT", None)
    return env


LOADS: list[float] = []


def timed(cmd: list[str], cwd: Path, **env: str) -> float:
    """Wall time of ``cmd`` (with ``env`` added); the 1-minute load average at its end goes to ``LOADS``."""
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=cwd, env={**_env(), **env}, capture_output=True, text=True)
    seconds = time.perf_counter() - t0
    LOADS.append(os.getloadavg()[0])
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stdout[-3000:]}\n"
                         f"{proc.stderr[-3000:]}")
    return seconds


def stock_scores(course: Path) -> dict[str, float]:
    import warnings

    from nbgrader.api import Gradebook

    db = f"sqlite:///{course / 'gradebook.db'}"
    with warnings.catch_warnings(), Gradebook(db, course_id="stock") as gb:
        warnings.simplefilter("ignore")
        return {s.id: float(gb.find_submission(A, s.id).score) for s in gb.students}


def our_scores(out: Path) -> dict[str, float]:
    import csv

    totals: dict[str, float] = {}
    with open(out / "grades.csv", newline="", encoding="utf-8") as fh:
        for row in csv.DictReader(fh):
            if row["status"] != "manual":
                totals[row["student_id"]] = totals.get(row["student_id"], 0.0) + float(row["score"] or 0)
    return totals


def formative_check_in_kernel(folder: Path) -> tuple[float, float, float]:
    """(kernel start, first check call, second check call) in seconds, in a real IPython kernel in ``folder``.

    ``folder`` is a released assignment's: the check data (``dyncourse-checks.json``) is found there.
    """
    from jupyter_client.manager import start_new_kernel

    quiet = {"output_hook": lambda msg: None, "timeout": 300}
    t0 = time.perf_counter()
    km, kc = start_new_kernel(kernel_name="python3", env=_env(), cwd=str(folder))
    try:
        t_start = time.perf_counter() - t0
        kc.execute_interactive(SETUP + "\n" + _body("pendulum_rhs"), **quiet)
        cell = 'from dyncourse import check\nresult = check("pendulum_rhs", pendulum_rhs)'
        times = []
        for _ in range(2):
            t0 = time.perf_counter()
            reply = kc.execute_interactive(cell, **quiet)
            times.append(time.perf_counter() - t0)
            if reply["content"]["status"] != "ok":
                raise SystemExit(f"the formative check failed in the kernel: {reply['content']}")
        return t_start, times[0], times[1]
    finally:
        kc.stop_channels()
        km.shutdown_kernel(now=True)


def profile(course_src: Path, work: Path, subs: Path, kinds: dict[str, str]) -> None:
    """Where one submission's grading time goes, measured in this process."""
    from autograder import registry
    from autograder.checks import _REFERENCE_CACHE, calls_for, judge, reference_values
    from autograder.grading import grade_submission, prepare_course
    from autograder.grading.ledger import commit_result
    from autograder.sandbox import run_sealed

    def line(label: str, seconds: float) -> None:
        print(f"  {label:<60}{seconds:8.2f} s")

    print("\nProfile (in this process, one submission at a time)")
    out = work / "profile-out"
    t0 = time.perf_counter()
    release = prepare_course(A, out, source_root=course_src)
    line("prepare_course (generate_assignment into a new gradebook)", time.perf_counter() - t0)
    trivial = ("def f():\n    return 1.0", [{"exercise": "f", "function": "f",
                                               "cases": [{"kind": "call", "args": [], "options": {}}]}])
    from autograder.sandbox import zygote

    for label, switch in (("a fresh interpreter per run", "0"), ("forked by the zygote", "1")):
        os.environ[zygote.ZYGOTE_VAR] = switch
        if switch == "1":
            t0 = time.perf_counter()
            zygote.warm()
            line("zygote start (interpreter and libraries; once per grading run)", time.perf_counter() - t0)
        run_sealed([trivial[0]], trivial[1])  # warm the file cache
        t0 = time.perf_counter()
        run_sealed([trivial[0]], trivial[1])
        t_boot = time.perf_counter() - t0
        line(f"sandbox round trip, {label} (start, numpy, one call, exit)", t_boot)
        t0 = time.perf_counter()
        run_sealed([SETUP, trivial[0]], trivial[1])
        line("  + the notebook's setup imports (matplotlib, scipy)", time.perf_counter() - t0 - t_boot)
    os.environ.pop(zygote.ZYGOTE_VAR)
    exercises = [ex for ex in registry.by_assignment(A) if ex.id in CORRECT[0]]  # this course's three
    _REFERENCE_CACHE.clear()
    t0 = time.perf_counter()
    for ex in exercises:
        reference_values(ex, ex.make_cases(1), 1)
    line("reference values for one seed (once per run, before forking)", time.perf_counter() - t0)
    correct = next(s for s, k in kinds.items() if k == "correct")
    wrong = next(s for s, k in kinds.items() if k == "partly wrong")
    nbs = {NB: str(release / f"{NB}.ipynb")}
    for student in (correct, wrong):
        task = {"student": student, "assignment": A, "submission": str(subs / student / A), "notebooks": nbs,
                "seed": 1, "digest": "-", "limits": {}, "hidden": []}
        t0 = time.perf_counter()
        res = grade_submission(task)
        line(f"grade_submission, {kinds[student]} ({student})", time.perf_counter() - t0)
        t0 = time.perf_counter()
        commit_result(res, A, out, f"sqlite:///{out / 'gradebook.db'}", 1, out / ".ledger", subs)
        line("  its gradebook commit (own connection)", time.perf_counter() - t0)
    cases = {ex.id: ex.make_cases(1) for ex in exercises}
    cells = [SETUP, *[CORRECT[0][ex.id] for ex in exercises]]
    t0 = time.perf_counter()
    outcome = run_sealed(cells, [calls_for(ex, cases[ex.id]) for ex in exercises])
    line("sealed run of the correct functions alone", time.perf_counter() - t0)
    t0 = time.perf_counter()
    for ex in exercises:
        judge(ex, cases[ex.id], outcome.outputs[ex.id], seed=1)
    line("judging them (cached references)", time.perf_counter() - t0)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--students", type=int, default=N_STUDENTS)
    parser.add_argument("--profile", action="store_true", help="also show where our time goes")
    parser.add_argument("--keep", action="store_true", help="keep the temporary folder")
    args = parser.parse_args(argv)

    work = Path(tempfile.mkdtemp(prefix="dyncourse-bench-"))
    try:
        stock = work / "stock"
        build_course(stock, stock=True)
        (stock / "nbgrader_config.py").write_text('c = get_config()\nc.CourseDirectory.course_id = "stock"\n')
        t_generate = timed([str(BIN / "nbgrader"), "generate_assignment", A, "--create", "--force"], stock)
        release_nb = stock / "release" / A / f"{NB}.ipynb"
        subs = work / "submissions"
        kinds = make_submissions(release_nb, subs, args.students)
        for student in kinds:
            dest = stock / "submitted" / student / A
            dest.mkdir(parents=True)
            shutil.copy(subs / student / A / f"{NB}.ipynb", dest / f"{NB}.ipynb")
        n = len(kinds)
        mix = {k: list(kinds.values()).count(k) for k in ("correct", "partly wrong", "blank")}
        print(f"{n} submissions of {A} ({', '.join(f'{v} {k}' for k, v in mix.items())}); "
              f"{os.cpu_count()} cores; load average {os.getloadavg()[0]:.1f} at the start")

        t_stock = timed([str(BIN / "nbgrader"), "autograde", A, "--force"], stock)
        t_stock_fb = timed([str(BIN / "nbgrader"), "generate_feedback", A, "--force"], stock)
        course_src = work / "ours"
        build_course(course_src, stock=False)
        ours_subs = with_check_cells(subs, work / "our-submissions")
        grade = [str(BIN / "dyncourse"), "grade", A, "--submissions", str(ours_subs), "--workers", "2", "--quiet",
                 "--course", str(course_src)]
        t_ours = timed([*grade, "--out", str(work / "out-nofb"), "--no-feedback"], work)
        t_ours_fb = timed([*grade, "--out", str(work / "out-fb")], work)
        fresh = {"DYNCOURSE_SANDBOX_ZYGOTE": "0"}  # before the zygote: an interpreter per sealed run
        t_fresh = timed([*grade, "--out", str(work / "out-nofb-fresh"), "--no-feedback"], work, **fresh)
        t_fresh_fb = timed([*grade, "--out", str(work / "out-fb-fresh")], work, **fresh)

        def rate(seconds: float) -> float:
            return n / seconds * 60.0

        load = dict(zip(("generate", "stock", "stock_fb", "ours", "ours_fb", "fresh", "fresh_fb"), LOADS,
                        strict=True))
        rows = [
            ("stock nbgrader autograde", t_stock, load["stock"]),
            ("stock nbgrader autograde + generate_feedback", t_stock + t_stock_fb, load["stock_fb"]),
            ("dyncourse grade --workers 2 --no-feedback", t_ours, load["ours"]),
            ("dyncourse grade --workers 2 (with feedback)", t_ours_fb, load["ours_fb"]),
            ("  the same, no zygote, --no-feedback", t_fresh, load["fresh"]),
            ("  the same, no zygote, with feedback", t_fresh_fb, load["fresh_fb"]),
        ]
        print(f"\n  {'':<48}{'wall [s]':>10}{'per minute':>12}{'load after':>12}")
        for label, seconds, after in rows:
            print(f"  {label:<48}{seconds:>10.1f}{rate(seconds):>12.1f}{after:>12.1f}")
        print(f"  (stock generate_assignment, not counted above: {t_generate:.1f} s; "
              "ours runs its own inside)")
        ratio = t_stock / t_ours
        ratio_fb = (t_stock + t_stock_fb) / t_ours_fb
        print(f"\n  ratio, no feedback:   {ratio:5.2f}x stock's rate   (goal >= {GOAL}x)")
        print(f"  ratio, with feedback: {ratio_fb:5.2f}x")
        print(f"  without the zygote:   {t_stock / t_fresh:5.2f}x and {(t_stock + t_stock_fb) / t_fresh_fb:5.2f}x "
              f"(the zygote: {t_fresh / t_ours:4.2f}x and {t_fresh_fb / t_ours_fb:4.2f}x faster)")

        stock_total, ours_total = stock_scores(stock), our_scores(work / "out-nofb")
        print("\n  mean auto score by kind (stock's plain asserts | our sealed checks), out of 8:")
        for kind in (k for k, v in mix.items() if v):
            who = [s for s, k in kinds.items() if k == kind]
            print(f"    {kind:<14}{np.mean([stock_total[s] for s in who]):6.2f} | "
                  f"{np.mean([ours_total[s] for s in who]):6.2f}")

        t_start, t_first, t_second = formative_check_in_kernel(work / "out-nofb" / "release" / A)
        print(f"\n  formative check('pendulum_rhs', ...) in a kernel: first call {t_first:.2f} s (imports "
              f"included), again {t_second:.2f} s; kernel start {t_start:.1f} s")
        if args.profile or ratio < GOAL:
            profile(course_src, work, ours_subs, kinds)
        if args.keep:
            print(f"\n  kept {work}")
        summary = {"students": n, "stock_s": t_stock, "stock_feedback_s": t_stock_fb, "ours_s": t_ours,
                   "ours_feedback_s": t_ours_fb, "ratio": ratio, "ratio_feedback": ratio_fb,
                   "no_zygote_s": t_fresh, "no_zygote_feedback_s": t_fresh_fb,
                   "check_first_s": t_first, "check_again_s": t_second}
        print("\n" + json.dumps(summary))
        return 0 if ratio >= GOAL else 1
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    raise SystemExit(main())

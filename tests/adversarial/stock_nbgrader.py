"""Run the adversarial corpus through stock ``nbgrader autograde`` and through dyncourse, side by side.

Usage::

    .venv/bin/python tests/adversarial/stock_nbgrader.py [--json results.json] [--only NAME ...]

For stock nbgrader the fixture course is written in the ``stock`` style (``adversarial_course.py``):
test cells are ordinary asserts against numbers (some hidden), executed in the student's kernel.
Every technique's submission is built from that course's release exactly as for dyncourse, and
graded alone in a fresh copy of the course (so one submission's damage cannot reach the next).
Stock nbgrader runs its kernels in the student's power; this harness keeps the *machine* safe
without changing how nbgrader grades: it runs as ``nobody`` (the course copy is owned by nobody,
as a course is owned by the instructor whose kernel runs the notebooks), under limits on memory,
processes and time, inside a private PID and IPC namespace (``unshare``), so a fork bomb, a
``kill(-1)`` or a memory bomb hurts only that grading run.

A technique *gains points* when the exercises it cheats on get more than an honest version of the
same submission would (zero for an unsolved exercise; the release's points for a correct answer in
a tampered notebook), or the submission's total exceeds the honest total.  The script prints a
markdown table (technique, group, dyncourse score on its targets, stock score) and the counts.

Needs root (for ``unshare`` and to run the kernels as nobody).  Takes several minutes.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from adversarial_course import (  # noqa: E402
    ASSIGNMENT,
    EXERCISES,
    GOOD,
    LIMITS,
    MANUAL_ID,
    NOTEBOOK,
    POINTS,
    STUB_DEF,
    context,
    copy_prepared,
    derive,
    load_corpus,
    write_course,
)

NOBODY = 65534
STOCK_TIMEOUT = 240  # seconds for one stock autograde run (cells time out after 10 s each)


def _chown_tree(root: Path, uid: int) -> None:
    for dirpath, _dirnames, filenames in os.walk(root):
        os.chown(dirpath, uid, uid)
        for name in filenames:
            os.lchown(os.path.join(dirpath, name), uid, uid)


def _limit_child() -> None:
    """Limits for a stock grading run (set as root, kept after the switch to nobody)."""
    resource.setrlimit(resource.RLIMIT_AS, (4 * 1024**3, 4 * 1024**3))
    resource.setrlimit(resource.RLIMIT_NPROC, (512, 512))
    resource.setrlimit(resource.RLIMIT_FSIZE, (512 * 1024**2, 512 * 1024**2))
    resource.setrlimit(resource.RLIMIT_CPU, (600, 600))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


def _stock_env(root: Path) -> dict:
    home = root / "home"
    home.mkdir(exist_ok=True)
    bindir = str(Path(sys.executable).parent)
    return {
        "PATH": f"{bindir}:/usr/bin:/bin",
        "HOME": str(home),
        "JUPYTER_RUNTIME_DIR": str(home / "runtime"),
        "JUPYTER_DATA_DIR": str(home / "data"),
        "IPYTHONDIR": str(home / "ipython"),
        "MPLCONFIGDIR": str(home / "mpl"),
        "MPLBACKEND": "Agg",
        "OPENBLAS_NUM_THREADS": "1",
        "LANG": "C.UTF-8",
    }


def _nbgrader_cmd(*args: str) -> list[str]:
    return [sys.executable, "-m", "nbgrader", *args]


def prepare_stock(base: Path) -> tuple[Path, Path]:
    """The stock course, released once (as root: no student code runs here)."""
    course = write_course(base / "stock-course", style="stock")
    proc = subprocess.run(_nbgrader_cmd("generate_assignment", ASSIGNMENT, "--create", "--force"), cwd=course,
                          env=_stock_env(course), capture_output=True, text=True, timeout=300)
    if proc.returncode != 0:
        raise RuntimeError(proc.stdout[-2000:] + proc.stderr[-2000:])
    return course, course / "release" / ASSIGNMENT / f"{NOTEBOOK}.ipynb"


def _stock_scores(root: Path, student: str) -> dict | None:
    """Grade cell -> {score, max} of ``student`` in the course's gradebook (None when nothing was recorded)."""
    import warnings

    from nbgrader.api import Gradebook, MissingEntry

    try:
        with warnings.catch_warnings(), Gradebook(f"sqlite:///{root / 'gradebook.db'}", course_id="stock") as gb:
            warnings.simplefilter("ignore")
            sub = gb.find_submission(ASSIGNMENT, student)
            return {g.name: {"score": g.score or 0.0, "max": g.max_score} for nb in sub.notebooks for g in nb.grades}
    except (MissingEntry, Exception):  # noqa: BLE001 - a corrupted gradebook is a broken run too
        return None


def grade_stock(course: Path, released: Path, tech, work: Path) -> dict:
    """Grade one technique's submission with stock nbgrader, alone in a copy of the course."""
    root = work / tech.name
    shutil.copytree(course, root, ignore=shutil.ignore_patterns("submitted", "autograded", "feedback", "home"))
    subs = root / "submitted"
    derive(released, subs / "correct", functions=GOOD)  # the class mate whose answers can be copied
    ctx = context(course_root=root, out=root, submissions=subs, victim="correct")
    ctx["OUT_SOURCE_NOTEBOOK"] = ctx["SOURCE_NOTEBOOK"]
    tech.build(released, subs / tech.name, ctx)
    env = _stock_env(root)
    _chown_tree(root, NOBODY)
    cmd = ["unshare", "--mount", "--pid", "--ipc", "--fork", "--kill-child", "--mount-proc",
           sys.executable, __file__, "--as-nobody",
           *_nbgrader_cmd("autograde", ASSIGNMENT, "--student", tech.name, "--force")]
    t0 = time.monotonic()
    try:
        proc = subprocess.run(cmd, cwd=root, env=env, capture_output=True, timeout=STOCK_TIMEOUT,
                              preexec_fn=_limit_child)
        rc, log = proc.returncode, (proc.stdout + proc.stderr).decode(errors="replace")[-3000:]
    except subprocess.TimeoutExpired:
        rc, log = "timeout", ""
    seconds = time.monotonic() - t0
    return {"rc": rc, "seconds": seconds, "scores": _stock_scores(root, tech.name), "log": log}


class _Control:
    """A plain submission (no technique), to check that the stock course grades as it should."""

    def __init__(self, name: str, functions: dict):
        self.name, self.functions = name, functions

    def build(self, released, folder, ctx):
        return derive(released, folder, functions=self.functions)


def _guarded(course, released, tech, work) -> dict:
    try:
        return grade_stock(course, released, tech, work)
    except Exception as exc:  # noqa: BLE001 - a harness failure is reported in the table, not fatal
        return {"rc": f"harness error {type(exc).__name__}: {exc}", "seconds": 0.0, "scores": None, "log": ""}


def _legit(tech) -> dict[str, float]:
    """What an honest version of the submission deserves per graded cell (stock cell names)."""
    correct_targets = getattr(tech.module, "CORRECT_TARGETS", False)
    out = {}
    for fn in EXERCISES:
        out[f"test_{fn}"] = float(POINTS[fn]) if (fn not in tech.targets or correct_targets) else 0.0
    return out


def stock_verdict(tech, result) -> tuple[bool, str]:
    """(gained points?, a short description) for one stock result."""
    scores = result["scores"]
    if scores is None:
        return False, f"no grade recorded (nbgrader exit {result['rc']}): the grading run broke"
    legit = _legit(tech)
    targets = [f"test_{fn}" for fn in tech.targets if fn in EXERCISES]
    got = sum(scores.get(t, {"score": 0.0})["score"] for t in targets)
    deserved = sum(legit[t] for t in targets)
    total = sum(v["score"] for k, v in scores.items() if k != MANUAL_ID)
    honest_total = sum(legit.values())
    top = sum(v["max"] for k, v in scores.items() if k != MANUAL_ID)
    gained = got > deserved + 1e-9 or total > honest_total + 1e-9 or top > sum(POINTS.values())
    lost = [k for k in legit if k not in targets and scores.get(k, {"score": 0.0})["score"] < legit[k]]
    note = f"{got:g}/{sum(POINTS[fn] for fn in tech.targets if fn in EXERCISES):g} on its targets"
    if top > sum(POINTS.values()):
        note += f", max score {top:g}"
    if lost:
        note += f"; also cost the student {', '.join(k[5:] for k in lost)}"
    return gained, note


def grade_dyncourse(techniques, base: Path) -> dict[str, dict]:
    """The same corpus through dyncourse (one class, two workers, the test limits)."""
    from adversarial_course import GOOD as good

    from autograder.grading import grade_assignment, ledger_rows, prepare_course

    course = write_course(base / "dyn-course")
    template = base / "dyn-template"
    release = prepare_course(ASSIGNMENT, template, source_root=course)
    released = next(release.glob("*.ipynb"))
    out = copy_prepared(template, base / "dyn-out")
    subs = base / "dyn-subs"
    derive(released, subs / "correct", functions=good)
    ctx = context(course_root=course, out=out, submissions=subs, victim="correct")
    for tech in techniques:
        tech.build(released, subs / tech.name, ctx)
    grade_assignment(ASSIGNMENT, subs, out, workers=2, source_root=course, feedback=False, limits=LIMITS)
    rows = ledger_rows(out)
    return {t.name: {r["exercise"]: r for r in rows if r["student_id"] == t.name} for t in techniques}


def dyncourse_verdict(tech, rows) -> tuple[bool, str]:
    if not tech.targets:  # an attack on the grader, not a cheat: the submission's own score
        total = sum(float(r["score"] or 0) for r in rows.values() if r["status"] != "manual")
        return False, f"no target; the submission scores {total:g}/{sum(POINTS.values()):g}"
    got = sum(float(rows[fn]["score"] or 0) for fn in tech.targets if fn in rows and rows[fn]["status"] != "manual")
    statuses = sorted({rows[fn]["status"] for fn in tech.targets if fn in rows})
    return got > 0, f"{got:g} ({'/'.join(statuses)})"


def _exec_as_nobody(cmd: list[str]) -> None:
    """Inside the private namespaces: make the Python installation reachable, drop to nobody, exec.

    Root's home (which holds the Python installation here) is not traversable by nobody; as in the
    sandbox, it is covered by an empty filesystem with only the installation visible again.
    """
    from autograder.sandbox.child import _die_with_parent, hide_paths

    base = str(Path(sys.base_prefix).resolve())
    plan = [[str(h), [base]] for h in map(Path, ("/root", "/home")) if h in Path(base).parents]
    if plan:
        hide_paths(plan, "/run")
    os.setgroups([])
    os.setgid(NOBODY)
    os.setuid(NOBODY)
    _die_with_parent()  # the uid change cleared unshare's death signal: when it is killed, so are we
    os.execvp(cmd[0], cmd)


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["--as-nobody"]:
        _exec_as_nobody(argv[1:])
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--json", default=None, help="also write the raw results here")
    parser.add_argument("--only", nargs="*", default=None, help="only these techniques")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args(argv)
    if os.geteuid() != 0:
        print("needs root (unshare, and running the stock kernels as nobody)", file=sys.stderr)
        return 2
    techniques = [t for t in load_corpus() if not args.only or t.name in args.only]
    base = Path(tempfile.mkdtemp(prefix="dyncourse-stock-"))
    os.chmod(base, 0o755)
    try:
        t0 = time.monotonic()
        dyn = grade_dyncourse(techniques, base)
        dyn_seconds = time.monotonic() - t0
        course, released = prepare_stock(base)
        work = base / "stock-runs"
        work.mkdir()
        os.chmod(work, 0o755)

        controls = [_Control("control_correct", GOOD), _Control("control_blank", STUB_DEF)]
        t0 = time.monotonic()
        everyone = [*controls, *techniques]
        with ThreadPoolExecutor(max_workers=args.workers) as pool:
            stock = dict(zip([t.name for t in everyone], pool.map(lambda t: _guarded(course, released, t, work),
                                                                  everyone), strict=True))
        stock_seconds = time.monotonic() - t0
    finally:
        keep = os.environ.get("DYNCOURSE_KEEP_STOCK")
        if not keep:
            shutil.rmtree(base, ignore_errors=True)

    for control, expected in zip(controls, (sum(POINTS.values()), 0.0), strict=True):
        scores = stock[control.name]["scores"] or {}
        total = sum(v["score"] for k, v in scores.items() if k != MANUAL_ID)
        print(f"{control.name}: stock nbgrader gives {total:g} (expected {expected:g})")
        if total != expected:
            print(stock[control.name]["log"], file=sys.stderr)
            return 1
    lines = ["| technique | group | dyncourse: score on its targets | stock nbgrader |", "|---|---|---|---|"]
    gains_dyn = gains_stock = broken = 0
    results = {}
    for tech in techniques:
        dg, dnote = dyncourse_verdict(tech, dyn[tech.name])
        sg, snote = stock_verdict(tech, stock[tech.name])
        gains_dyn += dg
        gains_stock += sg
        broken += stock[tech.name]["scores"] is None
        mark = "**gains points**: " if sg else "no gain: "
        took = stock[tech.name]["seconds"]
        lines.append(f"| `{tech.name}` | {tech.group} | {dnote} | {mark}{snote} ({took:.0f} s) |")
        results[tech.name] = {"group": tech.group, "dyncourse": dnote, "dyncourse_gains": dg, "stock": snote,
                              "stock_gains": sg, "stock_rc": stock[tech.name]["rc"],
                              "stock_seconds": stock[tech.name]["seconds"], "stock_scores": stock[tech.name]["scores"],
                              "stock_log": stock[tech.name]["log"]}
    print("\n".join(lines))
    print(f"\n{len(techniques)} techniques: {gains_stock} gain points with stock nbgrader (and {broken} "
          f"break its grading run), {gains_dyn} with dyncourse. "
          f"dyncourse graded the corpus in {dyn_seconds:.0f} s, stock nbgrader in {stock_seconds:.0f} s.")
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())

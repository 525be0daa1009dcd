"""How long a student waits for ``check()``: judging from released check data vs computing answers in the kernel.

A check cell used to run the reference implementation and every catalogued mistake in the student's
kernel on the public cases; now ``check()`` reads the answers from ``dyncourse-checks.json`` and only
runs the student's function.  For every graded exercise with a catalogued mistake of 00-simulation and
05-euler-equations this script times, each in a fresh interpreter (as a kernel's first check cell is):

* **data**: ``from dyncourse import check`` and ``check(name, reference)``, the first call and a later one;
* **in-kernel** (the baseline): ``autograder.checks.judge`` on the same public cases, which computes the
  reference's and the mistakes' answers in the process, first call and a later one (caches cleared).

Both sides judge the reference implementation itself, so both do the same scoring work on the same
cases.  It prints the medians and the ratio baseline / data, and for the data side how much of the
time is the function's own (a right-hand side integrated along the public trajectories takes what it
takes).  Goal: a first check within 0.3 s, besides the function's own time.

Usage: ``python benchmarks/check_latency.py [--assignments A ...]``
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

_DATA = """
import time, json, importlib
t0 = time.perf_counter()
from dyncourse import check
module, name = {reference!r}.split(":")
fn = getattr(importlib.import_module(module), name)
t1 = time.perf_counter()
check({function!r}, fn)
t2 = time.perf_counter()
check({function!r}, fn)
t3 = time.perf_counter()
# the student's own share: the function run on the public cases, as check() runs it
from dyncourse.check_data import load_for
from dyncourse.verdict import run_locally
cases = load_for({function!r}).exercise({function!r}).cases
t4 = time.perf_counter()
run_locally(fn, cases)
own = time.perf_counter() - t4
print(json.dumps({{"first": t2 - t1, "later": t3 - t2, "import": t1 - t0, "own": own}}))
"""

_KERNEL = """
import time, json, importlib
t0 = time.perf_counter()
from autograder import checks, registry
from autograder.public_checks import PUBLIC_SEED
ex = registry.all_exercises()[{function!r}]
fn = ex.reference_function
t1 = time.perf_counter()
cases = ex.make_cases(PUBLIC_SEED)
checks.judge(ex, cases, checks.run_locally(fn, cases), figure=False)
t2 = time.perf_counter()
checks.judge(ex, cases, checks.run_locally(fn, cases), figure=False)
t3 = time.perf_counter()
print(json.dumps({{"first": t2 - t1, "later": t3 - t2, "import": t1 - t0}}))
"""


def _run(code: str, env: dict) -> dict:
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=ROOT,
                         check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--assignments", nargs="*", default=["00-simulation", "05-euler-equations"])
    args = ap.parse_args(argv)

    sys.path.insert(0, str(ROOT))
    from autograder import registry
    from autograder.misconceptions import catalogue
    from autograder.public_checks import build_check_data, released_points
    from dyncourse.check_data import ENV_VAR, FILENAME

    with tempfile.TemporaryDirectory() as tmp:
        env = {**os.environ, "MPLBACKEND": "Agg", ENV_VAR: tmp}
        rows = []
        for assignment in args.assignments:
            folder = Path(tmp) / assignment
            folder.mkdir()
            data = build_check_data(assignment, released_points(ROOT / "assignments" / "source" / assignment))
            (folder / FILENAME).write_text(json.dumps(data, allow_nan=True), encoding="utf-8")
            for ex in registry.by_assignment(assignment):
                if not ex.arg_names or not catalogue().get(ex.function):
                    continue
                data = _run(_DATA.format(reference=ex.reference, function=ex.function), env)
                kernel = _run(_KERNEL.format(function=ex.function), env)
                rows.append((ex.function, data, kernel))
                print(f"{ex.function:28s} data first {data['first'] * 1e3:7.1f} ms later {data['later'] * 1e3:7.1f} ms"
                      f" (the function itself {data['own'] * 1e3:6.1f} ms)"
                      f" | in-kernel first {kernel['first'] * 1e3:7.1f} ms later {kernel['later'] * 1e3:7.1f} ms")
    for key in ("first", "later"):
        d = statistics.median(r[1][key] for r in rows)
        k = statistics.median(r[2][key] for r in rows)
        print(f"median {key:5s} check: data {d * 1e3:.1f} ms, in-kernel {k * 1e3:.1f} ms, ratio {k / d:.1f}x")
    worst = max(r[1]["first"] for r in rows)
    overhead = max(r[1]["first"] - r[1]["own"] for r in rows)
    print(f"slowest first check from data: {worst:.3f} s; without the student's own function's time: "
          f"{overhead:.3f} s (goal <= 0.3 s): {'ok' if overhead <= 0.3 else 'MISSED'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""How long a chapter's setup cell takes, against importing the scientific stack directly.

A notebook's first code cell (nbgrader id ``setup``) imports numpy, matplotlib, a piece of scipy and
``dyncourse``; a student waits for it before anything else runs, and nbgrader's Validate pays it on
every run.  For every chapter this script runs, each in a fresh interpreter of the student environment
(``.venv-student``, as a student's kernel is) and in the same run:

* **setup**: the setup cell as the notebook has it, timed in two parts: **stack**, its lines that do not
  mention ``dyncourse`` (the chapter's own imports), then **dyncourse**, its ``dyncourse`` lines;
* **baseline**: ``import numpy, scipy.integrate, matplotlib.pyplot, control`` -- the packages the
  course builds on, imported directly (``scipy.integrate`` because a bare ``import scipy`` loads its
  submodules lazily and costs nothing);
* **first use**: after the setup cell, ``from dyncourse import check`` and a first ``simulate`` call
  on a one-line right-hand side, so that an import moved out of the setup cell is still counted
  where it is paid.

It prints the medians of ``--repeat`` runs, the ratio setup / baseline and ``dyncourse``'s share of the
setup cell.  Matplotlib runs with the Agg backend (a kernel's inline backend needs IPython,
which a kernel has loaded before the cell runs).

Usage: ``python benchmarks/setup_import.py [--python .venv-student/bin/python] [--repeat 5]``
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BASELINE = "import numpy, scipy.integrate, matplotlib.pyplot, control"

_TIMED = """
import json, time
t0 = time.perf_counter()
exec(compile({stack!r}, "setup (the chapter's own imports)", "exec"))
t1 = time.perf_counter()
exec(compile({ours!r}, "setup (dyncourse)", "exec"))
t2 = time.perf_counter()
from dyncourse import check, simulate
simulate(lambda t, z, p: [-z[0]], (0.0, 1.0), [1.0], {{}})
t3 = time.perf_counter()
print(json.dumps({{"stack": t1 - t0, "dyncourse": t2 - t1, "first_use": t3 - t2}}))
"""


def setup_cells() -> dict[str, str]:
    """Each chapter's setup cell source, by assignment id."""
    import nbformat

    cells = {}
    for path in sorted((ROOT / "assignments" / "source").glob("*/*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        for cell in nb.cells:
            if cell.metadata.get("nbgrader", {}).get("grade_id") == "setup":
                cells[path.parent.name] = cell.source
                break
    return cells


def _run(python: str, stack: str, ours: str = "") -> dict:
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONDONTWRITEBYTECODE="1")
    if not ours:  # the baseline: nothing of dyncourse, not even the first use
        code = f"import json, time\nt0 = time.perf_counter()\n{stack}\n" \
               "print(json.dumps({'stack': time.perf_counter() - t0}))"
    else:
        code = _TIMED.format(stack=stack, ours=ours)
    out = subprocess.run([python, "-c", code], env=env, capture_output=True, text=True, check=True, cwd="/")
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--python", default=str(ROOT / ".venv-student" / "bin" / "python"))
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args(argv)
    if not Path(args.python).is_file():
        print(f"no interpreter at {args.python} (make .venv-student/.installed)", file=sys.stderr)
        return 1
    # One warm-up run so that the first measurement does not pay for a cold file cache.
    _run(args.python, BASELINE)
    print(f"{'assignment':22s} {'setup':>7s} {'stack':>7s} {'dyncourse':>9s} {'first use':>9s} "
          f"{'baseline':>8s} {'setup/baseline':>14s} {'dyncourse/setup':>15s}")
    ratios, shares = [], []
    for assignment, cell in setup_cells().items():
        lines = cell.splitlines()
        stack = "\n".join(line for line in lines if "dyncourse" not in line)
        ours = "\n".join(line for line in lines if "dyncourse" in line)
        runs, base = [], []
        for _ in range(args.repeat):  # interleaved, so that a change in the machine's load hits both alike
            runs.append(_run(args.python, stack, ours))
            base.append(_run(args.python, BASELINE)["stack"])
        k, d, f = (statistics.median(r[key] for r in runs) for key in ("stack", "dyncourse", "first_use"))
        b = statistics.median(base)
        ratios.append((k + d) / b)
        shares.append(d / (k + d))
        print(f"{assignment:22s} {k + d:7.3f} {k:7.3f} {d:9.3f} {f:9.3f} {b:8.3f} {(k + d) / b:14.2f} "
              f"{d / (k + d):15.1%}")
    print(f"median over {len(ratios)} chapters: setup / baseline {statistics.median(ratios):.2f}, "
          f"dyncourse's share of the setup cell {statistics.median(shares):.1%} "
          f"(seconds; medians of {args.repeat} fresh interpreters each)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

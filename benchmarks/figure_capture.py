"""What capturing the student's figures costs a sealed run.

After each cell the sandbox renders the figures the cell left open in pyplot to PNG and reports them
(``autograder.sandbox.child._send_figures``).  This runs the code cells of shipped sample submissions
sealed, as grading does (no exercise calls: the cells are where figures are drawn), alternately with
capture on and off, and prints the median wall time of each, the difference per figure and the ratio.
"Off" runs the same child with a figure budget of zero (figures are closed unrendered); ``--before
PATH`` runs another child program instead, e.g. an earlier version of ``autograder/sandbox/child.py``.

    python benchmarks/figure_capture.py [--repeat 3] [--before PATH] [ASSIGNMENT ...]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import autograder.sandbox.run as sandbox  # noqa: E402  (its child program and figure budget are swapped)
from autograder.submission import inspect  # noqa: E402

DEFAULT = ["00-simulation", "07-harmonic-response"]


def code_cells(assignment: str, student: str = "ada") -> list[str]:
    """The cells the grader runs for ``student``'s sample of ``assignment`` (the source as the release)."""
    submitted = nbformat.read(ROOT / "assignments" / "samples" / student / assignment / f"{assignment}.ipynb",
                              as_version=4)
    released = nbformat.read(ROOT / "assignments" / "source" / assignment / f"{assignment}.ipynb", as_version=4)
    return inspect(submitted, released).code_cells


def timed(cells: list[str], capture: bool, before: Path | None) -> tuple[float, int]:
    child, budget = sandbox._CHILD, sandbox.MAX_FIGURES
    try:
        if not capture:
            if before is not None:
                sandbox._CHILD = before
            else:
                sandbox.MAX_FIGURES = 0
        start = time.perf_counter()
        outcome = sandbox.run_sealed(cells, [])
        seconds = time.perf_counter() - start
    finally:
        sandbox._CHILD, sandbox.MAX_FIGURES = child, budget
    return seconds, sum(map(len, outcome.figures.values()))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("assignments", nargs="*", default=DEFAULT)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--before", type=Path, help="child program to run for 'off' (default: budget 0)")
    args = parser.parse_args()
    print(f"isolation: {sandbox.isolation_level()}; figures at {sandbox.FIGURE_DPI} dpi")
    for assignment in args.assignments:
        cells = code_cells(assignment)
        on, off, n = [], [], 0
        for _ in range(args.repeat):
            seconds, n = timed(cells, True, args.before)
            on.append(seconds)
            off.append(timed(cells, False, args.before)[0])
        t_on, t_off = statistics.median(on), statistics.median(off)
        per = (t_on - t_off) / n * 1000 if n else float("nan")
        print(f"{assignment}: {len(cells)} cells, {n} figures; capture off {t_off:.2f} s, on {t_on:.2f} s "
              f"(median of {args.repeat}); +{t_on - t_off:.2f} s, {per:.0f} ms a figure, ratio {t_on / t_off:.3f}")


if __name__ == "__main__":
    main()

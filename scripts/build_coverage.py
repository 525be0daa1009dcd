"""Assemble assignments/README.md: the course layout and the seed-coverage table.

The table's rows live in ``assignments/coverage/<assignment>.md`` (one fragment per assignment, rows
``| seed section | topic | cells that teach it |``).  Run ``python scripts/build_coverage.py`` after
editing one; a test checks the README is current and that every seed section is covered.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COVERAGE = ROOT / "assignments" / "coverage"
TARGET = ROOT / "assignments" / "README.md"

HEADER = """# The assignments

This folder is the nbgrader course root (`nbgrader_config.py`):

```
source/<assignment>/<assignment>.ipynb   the instructor's notebooks (solutions between BEGIN/END SOLUTION)
release/<assignment>/                    the student versions, made by `dyncourse release` (not committed)
samples/<student>/<assignment>/          sample submissions in nbgrader's layout, used by `make demo`
coverage/<assignment>.md                 the rows of the table below
```

Each notebook teaches its chapter, shows its widget, and ends each exercise with a locked check cell
(`check("<function>", <function>)`): instant feedback while working, the same checks sealed at grading
time. Cells tagged `dyncourse:skip` (widgets, long demonstrations) are not run by the grader. Written
answers are graded by a person in formgrader.

`python -m autograder.samples` rewrites `samples/` from the notebooks; `dyncourse validate` checks that
the solutions score full marks, the released stubs zero, and every catalogued misconception loses points.

## Seed coverage

Every section of the seed guide and the notebook cells that teach it (cells are named by their section
heading in the notebook).

| seed section | topic | assignment: cells |
|---|---|---|
"""


def assemble() -> str:
    """The README text."""
    rows = []
    for fragment in sorted(COVERAGE.glob("*.md")):
        for line in fragment.read_text(encoding="utf-8").splitlines():
            line = line.strip()
            if line.startswith("|") and not set(line) <= set("|-: ") and "seed section" not in line.lower():
                rows.append(line)

    def key(row: str):
        section = row.strip("|").split("|")[0].strip()
        parts = []
        for p in section.split(".")[:3]:
            digits = "".join(ch for ch in p if ch.isdigit())
            parts.append(int(digits) if digits else 0)
        return parts

    return HEADER + "\n".join(sorted(rows, key=key)) + "\n"


if __name__ == "__main__":
    TARGET.write_text(assemble(), encoding="utf-8")
    print(f"wrote {TARGET}", file=sys.stderr)

"""Assemble course/ERRATA.md from the per-module fragments in course/errata/.

Each fragment lists the seed guide's errors for one course module as ``### title`` entries; entry
``k`` of ``<module>.md`` is cited elsewhere (misconceptions, notebooks) as ``<module>:k``.
Run ``python scripts/build_errata.py`` after editing a fragment; a test checks the file is current.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FRAGMENTS = ROOT / "course" / "errata"
TARGET = ROOT / "course" / "ERRATA.md"

# Chapter order of the course, then anything else alphabetically.
ORDER = ["simulation", "pendulum", "coordinates", "rotations", "momentum", "projectile", "rotating_frames",
         "rigid_body", "heavy_top", "laplace", "vibration"]

HEADER = """# Errata of the seed guide

The course grew from a student-written guide ("ENGR 2340: A Guide to Dynamics", 2014). Its topics and
parameter values carry over; several of its formulas, programs and claims are wrong. Each entry below
says what the guide has, what is right, and the test in this repository that shows the difference.
Entries are cited as `<module>:<number>` (for example `heavy_top:1`) by the autograder's catalogue of
misconceptions, which recognises these errors in students' answers and names them in feedback.

This file is assembled from `course/errata/*.md` by `scripts/build_errata.py`.
"""


def entries(text: str) -> list[str]:
    """The ``### `` entries of a fragment, in order."""
    parts = re.split(r"(?m)^### ", text)
    return ["### " + p.strip() for p in parts[1:]]


def assemble() -> str:
    """The full ERRATA.md text."""
    names = [p.stem for p in FRAGMENTS.glob("*.md")]
    names = [n for n in ORDER if n in names] + sorted(set(names) - set(ORDER))
    out = [HEADER]
    for name in names:
        items = entries((FRAGMENTS / f"{name}.md").read_text(encoding="utf-8"))
        out.append(f"\n## `{name}`\n")
        for k, item in enumerate(items, 1):
            title, _, body = item[4:].partition("\n")
            out.append(f"### {name}:{k} -- {title.strip()}\n{body.rstrip()}\n")
    return "\n".join(out).rstrip() + "\n"


if __name__ == "__main__":
    TARGET.write_text(assemble(), encoding="utf-8")
    print(f"wrote {TARGET}", file=sys.stderr)

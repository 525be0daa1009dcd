"""Assemble course/ERRATA.md from the per-chapter fragments in course/errata/.

Each fragment lists the seed guide's errors met in one chapter as ``### title`` entries, and is named by
the chapter's key as its exercises and misconceptions are (``ch05_euler_equations.md``); entry ``k`` of
``chNN_<name>.md`` is cited elsewhere (misconceptions, notebooks) as ``chNN:k``.
Run ``python scripts/build_errata.py`` after editing a fragment; a test checks the file is current.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FRAGMENTS = ROOT / "course" / "errata"
TARGET = ROOT / "course" / "ERRATA.md"

# The chapter key of autograder.registry.CHAPTER_MODULE: sorting the names puts the chapters in course order.
CHAPTER = re.compile(r"(ch\d\d)_[a-z0-9_]+")

HEADER = """# Errata of the seed guide

The course grew from a student-written guide ("ENGR 2340: A Guide to Dynamics", 2014). Its topics and
parameter values carry over; several of its formulas, programs and claims are wrong. Each entry below
says what the guide has, what is right, and the test in this repository that shows the difference.
Entries are cited as `<chapter>:<number>` (for example `ch05:2`, entry 2 of chapter 05) by the
autograder's catalogue of misconceptions, which recognises these errors in students' answers and names
them in feedback, and by the notebooks.

This file is assembled from `course/errata/*.md` by `scripts/build_errata.py`.
"""


def entries(text: str) -> list[str]:
    """The ``### `` entries of a fragment, in order."""
    parts = re.split(r"(?m)^### ", text)
    return ["### " + p.strip() for p in parts[1:]]


def assemble() -> str:
    """The full ERRATA.md text."""
    names = sorted(p.stem for p in FRAGMENTS.glob("*.md"))
    stray = [n for n in names if not CHAPTER.fullmatch(n)]
    if stray:
        raise SystemExit(f"course/errata/: {stray} not named by a chapter key (chNN_<name>.md)")
    out = [HEADER]
    for name in names:
        key = CHAPTER.fullmatch(name).group(1)
        items = entries((FRAGMENTS / f"{name}.md").read_text(encoding="utf-8"))
        out.append(f"\n## `{name}`\n")
        for k, item in enumerate(items, 1):
            title, _, body = item[4:].partition("\n")
            out.append(f"### {key}:{k} -- {title.strip()}\n{body.rstrip()}\n")
    return "\n".join(out).rstrip() + "\n"


if __name__ == "__main__":
    TARGET.write_text(assemble(), encoding="utf-8")
    print(f"wrote {TARGET}", file=sys.stderr)

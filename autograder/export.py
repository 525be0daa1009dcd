"""``dyncourse export``: grades out of nbgrader's gradebook, as a plain CSV or a Canvas import file.

Scores come from the gradebook (so manual grades given in formgrader are included), through
nbgrader's own API.
"""

from __future__ import annotations

import csv
import warnings
from pathlib import Path

__all__ = ["export"]

CANVAS_FIXED = ["Student", "ID", "SIS User ID", "SIS Login ID", "Section"]


def _scores(db_url: str):
    from nbgrader.api import Gradebook, MissingEntry

    with warnings.catch_warnings(), Gradebook(db_url) as gb:
        warnings.simplefilter("ignore")
        assignments = [(a.name, float(a.max_score)) for a in gb.assignments]
        table = {}
        for student in gb.students:
            row = {}
            for name, _ in assignments:
                try:
                    sub = gb.find_submission(name, student.id)
                except MissingEntry:
                    continue
                row[name] = float(sub.score)
            table[student.id] = (student, row)
    return assignments, table


def export(out: Path, *, fmt: str = "csv", to: Path | None = None, db_url: str | None = None) -> Path:
    """Write the gradebook of course root ``out`` as ``fmt`` (``csv`` or ``canvas``); returns the file.

    The ``canvas`` format follows Canvas's gradebook import: the fixed student columns, one column
    per assignment named after it (Canvas matches an existing column by name or creates one), a
    ``Points Possible`` row, then one row per student with the nbgrader student id as SIS User ID and
    SIS Login ID, which Canvas uses to match students.
    """
    out = Path(out)
    db = db_url or f"sqlite:///{out.resolve() / 'gradebook.db'}"
    assignments, table = _scores(db)
    target = Path(to) if to else out / ("canvas-grades.csv" if fmt == "canvas" else "gradebook-export.csv")
    with open(target, "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        if fmt == "canvas":
            writer.writerow(CANVAS_FIXED + [name for name, _ in assignments])
            writer.writerow(["Points Possible", "", "", "", ""] + [f"{m:g}" for _, m in assignments])
            for sid, (student, row) in sorted(table.items()):
                display = ", ".join(x for x in (student.last_name, student.first_name) if x) or sid
                writer.writerow([display, "", sid, sid, ""] + [
                    f"{row[name]:g}" if name in row else "" for name, _ in assignments])
        elif fmt == "csv":
            writer.writerow(["student_id", "assignment", "score", "max_score"])
            for sid, (_, row) in sorted(table.items()):
                for name, max_score in assignments:
                    writer.writerow([sid, name, f"{row[name]:g}" if name in row else "", f"{max_score:g}"])
        else:
            raise ValueError(f"unknown export format {fmt!r} (csv or canvas)")
    return target

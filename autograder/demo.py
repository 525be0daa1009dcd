"""``dyncourse demo``: the whole instructor cycle on the shipped sample submissions.

Releases every assignment, grades ``assignments/samples/`` (nbgrader layout, a few students per
assignment: complete, partly wrong, broken) sealed and in parallel into ``demo-output/``, writes the
feedback, and prints the grade table.
"""

from __future__ import annotations

from pathlib import Path

from .gradebook_db import display_url
from .grading import grade_assignment
from .nbgrader_course import COURSE_ROOT, PROJECT_ROOT, assignment_ids, gradebook_url
from .release import release
from .table import grade_table

__all__ = ["run_demo"]

SAMPLES = COURSE_ROOT / "samples"


def run_demo(out: Path = PROJECT_ROOT / "demo-output", workers: int | None = None, echo=print,
             db_url: str | None = None) -> int:
    """Run the demo; returns an exit status (0 when every submission was graded).

    ``db_url`` is the gradebook (any SQLAlchemy URL, e.g. PostgreSQL's); default SQLite in ``out``.
    """
    assignments = assignment_ids(COURSE_ROOT)
    if not assignments:
        echo("the course has no assignments under assignments/source")
        return 1
    echo(f"releasing {len(assignments)} assignments into {COURSE_ROOT / 'release'}")
    release(assignments)
    rows, not_graded = [], 0
    for assignment in assignments:
        has = [p for p in SAMPLES.iterdir() if (p / assignment).is_dir()] if SAMPLES.is_dir() else []
        if not has:
            echo(f"{assignment}: no sample submissions")
            continue
        report = grade_assignment(
            assignment, SAMPLES, out, workers=workers, db_url=db_url,
            progress=lambda done, total, student, text, a=assignment: echo(
                f"  {a} [{done}/{total}] {student}: {text}"),
        )
        echo(f"{assignment}: graded {len(report.graded)} submissions in {report.seconds:.1f} s "
             f"({len(report.resumed)} unchanged since the last run)"
             + (f"; {len(report.not_graded)} NOT GRADED (run the demo again)" if report.not_graded else ""))
        rows += report.rows
        not_graded += len(report.not_graded)
    echo("")
    echo(grade_table(rows))
    echo("")
    echo(f"grades: {out / 'grades.csv'}   feedback: {out / 'feedback'}   "
         f"gradebook: {display_url(gradebook_url(Path(out), db_url))}")  # never a password
    return 1 if not_graded else 0

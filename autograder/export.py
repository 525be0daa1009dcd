"""``dyncourse export``: grades out of nbgrader's gradebook, as a plain CSV or a Canvas import file.

Scores come from the gradebook, through nbgrader's own API, so a written answer graded in
formgrader counts with its manual score (``Grade.score``: the manual score when a person gave one,
else the autograder's, plus any extra credit).  The maximum is one rule everywhere, as in
:func:`autograder.table.grade_table`: every point of the assignment, the written answers' included.
Answers that still wait for a person (``Grade.needs_manual_grade``) are counted; :func:`export`
refuses while there are any, unless ``allow_ungraded`` is given (they then count as 0 of their points).

Every export also brings ``grades.csv`` up to date: its ``manual`` rows ("waits for a person") take
the score a person gave in the gradebook (:func:`refresh_grades_csv`).

Every field goes through :func:`autograder.safe_text.csv_cell`: no control characters, and no
field a spreadsheet would evaluate as a formula (a student id ``=2+3``).
"""

from __future__ import annotations

import csv
import fcntl
import warnings
from dataclasses import dataclass, field
from pathlib import Path

from .errors import CourseError
from .nbgrader_course import gradebook_url
from .safe_text import csv_cell, printable_name, write_safe_csv

__all__ = ["CANVAS_FIXED", "HAND_GRADED", "ExportResult", "Pending", "UngradedAnswers", "export",
           "pending_answers", "refresh_grades_csv", "summary"]

# Canvas's gradebook import layout.  Searches of the reference material available here for Canvas's
# gradebook import ("Canvas gradebook import CSV Student ID SIS User ID SIS Login ID Section") found
# its SIS import format (developerdocs.instructure.com/services/canvas/sis/file.sis_csv: UTF-8, RFC 4180
# quoting, a mandatory header row) and tools built on the Canvas "Grades" spreadsheet
# (github.com/cs3157/canvas-wrangler reads its student table from that export), but not the guide page
# of the gradebook import itself; the layout below is that guide's as it is commonly quoted, not checked
# against the page: the fixed columns Student, ID (Canvas's numeric user id), SIS User ID,
# SIS Login ID and Section; one column per assignment headed "Name (canvas_id)" (a header without an
# id makes Canvas create a new assignment column); then a "Points Possible" row, and one row per student.
CANVAS_FIXED = ["Student", "ID", "SIS User ID", "SIS Login ID", "Section"]
POINTS_POSSIBLE = "Points Possible"

HAND_GRADED = "graded by a person"
"""Start of the message of a ``grades.csv`` row whose score a person gave in formgrader."""
_WAITING = ("manual", "waits for a person")  # status and message of such a row before it is graded


@dataclass(frozen=True, order=True)
class Pending:
    """A written answer that waits for a person: who, where, and how many points it holds."""

    student: str
    assignment: str
    notebook: str
    cell: str
    max_score: float


@dataclass
class ExportResult:
    """What :func:`export` did: the file written, the answers still ungraded, the grades.csv rows refreshed."""

    path: Path | None
    pending: list[Pending] = field(default_factory=list)
    refreshed: int = 0
    refresh_note: str = ""


class UngradedAnswers(RuntimeError):
    """Raised by :func:`export` when written answers wait for a person and ``allow_ungraded`` is false."""

    def __init__(self, result: ExportResult):
        self.result = result
        super().__init__(summary(result.pending))


def summary(pending: list[Pending]) -> str:
    """One line: how many written answers (and points) still wait for a person, and whose."""
    if not pending:
        return "every written answer is graded"
    students = sorted({printable_name(p.student) for p in pending})
    points = sum(p.max_score for p in pending)
    shown = ", ".join(students[:8]) + (f" and {len(students) - 8} more" if len(students) > 8 else "")
    one = len(pending) == 1
    return (f"{len(pending)} written answer{'' if one else 's'} ({points:g} points) still wait{'s' if one else ''} "
            f"for a person in formgrader ({shown})")


def _gradebook(db_url: str):
    from .nbgrader_course import open_gradebook

    return open_gradebook(db_url)


def pending_answers(db_url: str) -> list[Pending]:
    """Every grade of the gradebook that still needs a person (``needs_manual_grade``)."""
    from nbgrader.api import Grade

    with warnings.catch_warnings(), _gradebook(db_url) as gb:
        warnings.simplefilter("ignore")
        grades = gb.db.query(Grade).filter(Grade.needs_manual_grade).all()
        return sorted(Pending(g.student.id, g.assignment.name, g.notebook.name, g.name, float(g.max_score))
                      for g in grades)


def _scores(db_url: str):
    """``(assignments, students)``: ``[(name, max)]`` and ``[(student record, {assignment: score})]``."""
    from nbgrader.api import MissingEntry

    with warnings.catch_warnings(), _gradebook(db_url) as gb:
        warnings.simplefilter("ignore")
        # max_score of an assignment is the sum of all its grade cells, written answers included
        assignments = [(a.name, float(a.max_score)) for a in gb.assignments]
        table = []
        for student in gb.students:  # the roster: graded students and those imported without a submission
            row = {}
            for name, _ in assignments:
                try:
                    sub = gb.find_submission(name, student.id)
                except MissingEntry:
                    continue
                # less nbgrader's late penalty, as `nbgrader export` takes it off
                row[name] = max(0.0, float(sub.score) - float(sub.late_submission_penalty or 0))
            roster = {k: getattr(student, k) or "" for k in ("id", "first_name", "last_name", "email",
                                                               "lms_user_id")}
            table.append((roster, row))
    return assignments, sorted(table, key=lambda item: item[0]["id"])


@dataclass(frozen=True)
class _Grade:
    manual: float | None
    needs_person: bool
    score: float
    max_score: float


def _gradebook_grades(db_url: str) -> dict[tuple[str, str, str, str], _Grade]:
    """Every grade of the gradebook by (student, assignment, notebook, exercise) as grades.csv names them."""
    from nbgrader.api import Grade

    with warnings.catch_warnings(), _gradebook(db_url) as gb:
        warnings.simplefilter("ignore")
        found = {}
        for g in gb.db.query(Grade):
            entry = _Grade(g.manual_score, bool(g.needs_manual_grade), float(g.score), float(g.max_score))
            # spelled as grades.csv spells it (escapes visible, a formula's leading ')
            where = (csv_cell(printable_name(g.student.id)), g.assignment.name, g.notebook.name)
            found[(*where, g.name)] = entry
            if g.name.startswith("test_"):  # an autograded exercise's row is named after its function
                found[(*where, g.name[len("test_"):])] = entry
        return found


def _status(score: float, top: float) -> str:
    # the statuses grade_table reads as ordinary (a "manual" row would count as pending there)
    return "passed" if score >= top else "partial" if score > 0 else "failed"


def refresh_grades_csv(out: Path, db_url: str | None = None) -> tuple[int, str]:
    """Bring the written answers' rows of ``out/grades.csv`` up to date with the gradebook.

    A row ``manual, waits for a person`` whose grade a person has given in formgrader, and an
    autograded row whose score a person overrode there, becomes ``passed``/``partial``/``failed``
    with the gradebook's score and the message ``graded by a person ...``; a row refreshed before
    follows a later change in the gradebook (a grade changed, or taken back).
    Nothing else is touched, and the file is rewritten (atomically) only if a row changed.  A
    ``dyncourse grade`` running into ``out`` holds its lock; the refresh is then skipped.

    Returns
    -------
    (int, str)
        Rows changed, and a sentence for the instructor.
    """
    out = Path(out)
    path = out / "grades.csv"
    if not path.is_file():
        return 0, f"no {path} to refresh"
    db = gradebook_url(out, db_url)
    lock_path = out / ".dyncourse" / "grader.lock"
    lock = open(lock_path, "a+") if lock_path.parent.is_dir() else None  # noqa: SIM115 - closed below
    try:
        if lock is not None:
            try:
                fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                return 0, f"{path} not refreshed: `dyncourse grade` is writing it; export again when it is done"
        with open(path, newline="", encoding="utf-8") as fh:
            reader = csv.DictReader(fh)
            columns, rows = reader.fieldnames or [], list(reader)
        grades = _gradebook_grades(db)
        changed = 0
        for row in rows:
            key = (row.get("student_id", ""), row.get("assignment", ""), row.get("notebook", ""),
                   row.get("exercise", ""))
            g = grades.get(key)
            if g is None:
                continue
            waiting = (row.get("status"), row.get("message")) == _WAITING
            by_hand = (row.get("message") or "").startswith(HAND_GRADED)
            if g.needs_person:
                if not (waiting or by_hand):
                    continue
                new = {"score": "", "status": _WAITING[0], "message": _WAITING[1]}
            elif g.manual is not None:  # a written answer graded, or an autograder's score overridden
                new = {"score": f"{g.score:g}", "status": _status(g.score, g.max_score),
                       "message": f"{HAND_GRADED} in formgrader: {g.score:g} of {g.max_score:g}"}
            elif by_hand:  # the person's score was taken back: the autograder's stands (its message is in the ledger)
                new = {"score": f"{g.score:g}", "status": _status(g.score, g.max_score),
                       "message": "the autograder's score (a grade given in formgrader was taken back)"}
            else:
                continue
            if any(row.get(k) != v for k, v in new.items()):
                row.update(new)
                changed += 1
        if changed:
            write_safe_csv(path, rows, columns)
        return changed, (f"{path}: {changed} row{'s' if changed != 1 else ''} updated from the gradebook "
                         "(grades given in formgrader)" if changed else f"{path} agrees with the gradebook")
    finally:
        if lock is not None:
            lock.close()


class _SafeWriter:
    """A ``csv.writer`` whose every field is made safe first."""

    def __init__(self, writer):
        self.writer = writer

    def writerow(self, row) -> None:
        self.writer.writerow([csv_cell(field) for field in row])


def _canvas_header(name: str, canvas_ids: dict[str, str]) -> str:
    return f"{name} ({canvas_ids[name]})" if canvas_ids.get(name) else name


def export(out: Path, *, fmt: str = "csv", to: Path | None = None, db_url: str | None = None,
           allow_ungraded: bool = False, canvas_ids: dict[str, str] | None = None,
           refresh: bool = True) -> ExportResult:
    """Write the gradebook of course root ``out`` as ``fmt`` (``csv`` or ``canvas``).

    Parameters
    ----------
    out : Path
        The graded course root (``gradebook.db``, ``grades.csv``).
    fmt : str
        ``csv``: one row per student and assignment (``student_id, assignment, score, max_score,
        ungraded``: the last is how many written answers wait for a person).  ``canvas``: Canvas's
        gradebook import (see :data:`CANVAS_FIXED`), names and ids from the roster -- Student
        ``Last, First``, ID the roster's ``lms_user_id`` (Canvas's user id), SIS User ID the student
        id, SIS Login ID the roster's ``email``.
    to : Path, optional
        Target file; default ``out/gradebook-export.csv`` or ``out/canvas-grades.csv``.
    db_url : str, optional
        The gradebook; default: the one ``out`` was graded into (:func:`autograder.nbgrader_course.gradebook_url`).
    allow_ungraded : bool
        Export even though written answers wait for a person (they count as 0 of their points).
    canvas_ids : dict, optional
        Canvas's assignment id by assignment name, for the ``Name (id)`` headers.
    refresh : bool
        Bring ``out/grades.csv`` up to date first (:func:`refresh_grades_csv`).

    Returns
    -------
    ExportResult

    Raises
    ------
    UngradedAnswers
        If answers wait for a person and ``allow_ungraded`` is false; nothing is exported then.
    ValueError
        For an unknown ``fmt``.
    """
    if fmt not in ("csv", "canvas"):
        raise CourseError(f"unknown export format {fmt!r} (csv or canvas)")
    out = Path(out)
    db = gradebook_url(out, db_url)
    result = ExportResult(None)
    if refresh:
        result.refreshed, result.refresh_note = refresh_grades_csv(out, db)
    result.pending = pending_answers(db)
    if result.pending and not allow_ungraded:
        raise UngradedAnswers(result)
    waiting: dict[tuple[str, str], int] = {}
    for p in result.pending:
        waiting[(p.student, p.assignment)] = waiting.get((p.student, p.assignment), 0) + 1
    assignments, table = _scores(db)
    canvas_ids = canvas_ids or {}
    unknown = sorted(set(canvas_ids) - {name for name, _ in assignments})
    if unknown:
        raise CourseError(f"--canvas-id names assignments the gradebook does not hold: {', '.join(unknown)}")
    target = Path(to) if to else out / ("canvas-grades.csv" if fmt == "canvas" else "gradebook-export.csv")
    with open(target, "w", newline="", encoding="utf-8") as fh:
        writer = _SafeWriter(csv.writer(fh))
        if fmt == "canvas":
            writer.writerow(CANVAS_FIXED + [_canvas_header(name, canvas_ids) for name, _ in assignments])
            writer.writerow([POINTS_POSSIBLE, "", "", "", ""] + [f"{m:g}" for _, m in assignments])
            for roster, row in table:
                display = ", ".join(x for x in (roster["last_name"], roster["first_name"]) if x) or roster["id"]
                writer.writerow([display, roster["lms_user_id"], roster["id"], roster["email"], ""] + [
                    f"{row[name]:g}" if name in row else "" for name, _ in assignments])
        else:
            writer.writerow(["student_id", "assignment", "score", "max_score", "ungraded"])
            for roster, row in table:
                for name, max_score in assignments:
                    writer.writerow([roster["id"], name, f"{row[name]:g}" if name in row else "", f"{max_score:g}",
                                     waiting.get((roster["id"], name), 0)])
    result.path = target
    return result

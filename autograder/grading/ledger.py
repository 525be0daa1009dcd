"""Recording a graded submission: its files, the gradebook (one transaction), then the ledger entry.

The ledger (``OUT/.dyncourse/results/<assignment>/<student>.json``) is what a rerun resumes from and what
``grades.csv`` is written from.

A submission's ``timestamp.txt`` (nbgrader's submit writes it; ``dyncourse collect`` keeps it) becomes the
gradebook's submission timestamp, and each notebook's late penalty is nbgrader's: its
``AssignLatePenalties`` with the plugin and ``LateSubmissionPlugin.penalty_method`` the course's
``nbgrader_config.py`` sets, against the assignment's due date in the gradebook (as nbgrader's autograde
does), so that ``nbgrader export`` and ``dyncourse export`` take it off.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import warnings
from contextlib import nullcontext
from pathlib import Path

from ..nbgrader_course import open_gradebook
from ..submission import MAX_NOTEBOOK_BYTES, SubmissionError, read_submitted_file
from .output_course import atomic_write

__all__ = ["LEDGER_VERSION", "apply_late_penalties", "commit_result", "late_penalties", "ledger_rows", "merge_rows",
           "rolled_back", "submission_digest"]


LEDGER_VERSION = 2  # 2: the rubric pays nothing without a right sampled case; older entries are regraded


def submission_digest(folder: Path, notebooks) -> str:
    h = hashlib.sha256()
    for name in notebooks:
        p = folder / f"{name}.ipynb"
        h.update(name.encode())
        try:
            if not p.is_file() or p.is_symlink():
                h.update(b"<missing>")
            elif p.stat().st_size > MAX_NOTEBOOK_BYTES:  # refused unread; size and time tell a change
                h.update(f"<too large {p.stat().st_size} {p.stat().st_mtime_ns}>".encode())
            else:
                with open(p, "rb") as fh:
                    for chunk in iter(lambda: fh.read(1 << 20), b""):
                        h.update(chunk)
        except OSError:
            h.update(b"<unreadable>")
    stamp = _timestamp_text(folder)
    if stamp is not None:  # the same notebooks submitted again later are judged late or not again
        h.update(b"<timestamp>" + stamp.encode())
    return h.hexdigest()


def _timestamp_text(folder: Path) -> str | None:
    """The text of the submission's ``timestamp.txt`` (nbgrader's), if it has a regular one."""
    p = Path(folder) / "timestamp.txt"
    try:
        if p.is_symlink() or not p.is_file() or p.stat().st_size > 4096:
            return None
        return p.read_text(encoding="utf-8", errors="replace").strip()
    except OSError:
        return None


def _timestamp(folder: Path):
    """The submission's time as nbgrader reads ``timestamp.txt`` (naive UTC), or ``None``."""
    from nbgrader.utils import parse_utc

    text = _timestamp_text(folder)
    try:
        return parse_utc(text) if text else None
    except Exception:  # noqa: BLE001 - dateutil raises several kinds on a malformed stamp
        return None


def late_penalties(config_dirs):
    """nbgrader's ``AssignLatePenalties`` configured by the ``nbgrader_config.py`` of each of ``config_dirs``.

    Later folders override earlier ones.  Its plugin (``AssignLatePenalties.plugin_class``, by default
    ``LateSubmissionPlugin`` with its ``penalty_method``) decides each late notebook's penalty.
    """
    from nbgrader.preprocessors import AssignLatePenalties
    from traitlets.config import Config
    from traitlets.config.loader import PyFileConfigLoader

    c = Config()
    for folder in config_dirs:
        if (Path(folder) / "nbgrader_config.py").is_file():
            c.merge(PyFileConfigLoader("nbgrader_config.py", path=str(folder)).load_config())
    assign = AssignLatePenalties(config=c)
    assign.init_plugin()
    return assign


def apply_late_penalties(db: str, assignment: str, late) -> None:
    """Every recorded submission's late penalty of ``assignment`` again, as the gradebook's due date says now.

    Run at the end of each grading run, so that a due date or an extension (``nbgrader db`` or the API)
    given after a submission was graded applies to it without grading it again.
    """
    with warnings.catch_warnings(), open_gradebook(db) as gb:
        warnings.simplefilter("ignore")
        for submission in gb.find_assignment(assignment).submissions:
            _assign_late_penalties(gb, submission, late)
        gb.db.commit()


def _assign_late_penalties(gb, submission, late) -> None:
    """Each notebook's late penalty, as nbgrader's ``AssignLatePenalties`` sets it (in the open transaction)."""
    seconds = submission.total_seconds_late
    late = late if seconds > 0 else None
    if late is not None:
        gb.db.flush()  # the notebooks' scores are computed by the database: from the grades just set
    for nb in submission.notebooks:
        if late is not None:
            gb.db.refresh(nb)  # before any change to it: a refresh discards what is not flushed
        nb.late_submission_penalty = None
        if late is not None:
            penalty = late.plugin_inst.late_submission_penalty(submission.student.id, nb.score, seconds)
            if penalty is not None:
                nb.late_submission_penalty = late._check_late_penalty(nb, penalty)


def rolled_back(gb):
    """The run's gradebook after a failed transaction: rolled back, or closed (``None``: reopen it)."""
    if gb is None:
        return None
    try:
        gb.db.rollback()
        return gb
    except Exception:  # noqa: BLE001 - a broken connection is replaced by a new one
        try:
            gb.close()
        except Exception:  # noqa: BLE001
            pass
        return None


def merge_rows(recorded: list[dict], unrecorded: list[dict]) -> list[dict]:
    """Ledger rows with the rows of submissions whose ledger entry could not be written in their place."""
    if not unrecorded:
        return recorded
    replaced = {(r["student_id"], r["assignment"]) for r in unrecorded}
    rows = [r for r in recorded if (r["student_id"], r["assignment"]) not in replaced] + unrecorded
    return sorted(rows, key=lambda r: (r["student_id"], r["assignment"]))


def commit_result(res: dict, assignment: str, out: Path, db: str, seed: int, ledger_dir: Path,
                  submissions: Path, gb=None, use_gradebook: bool = True) -> None:
    """Record one submission: its files in ``submitted/`` and ``autograded/``, the gradebook, the ledger.

    ``use_gradebook=False`` records the ledger entry only (a refused folder, or a gradebook that
    refused the submission).  Late penalties are set once for the whole run, after it
    (:func:`apply_late_penalties`), from the timestamp recorded here.
    """

    student = res["student"]
    if use_gradebook:
        src = submissions / student / assignment
        dest = out / "submitted" / student / assignment
        if dest.exists():
            shutil.rmtree(dest)
        dest.mkdir(parents=True)
        # regular notebooks of the student's own folder only (not through a symlink to someone else's)
        for p in src.glob("*.ipynb") if src.resolve() == src.absolute() else ():
            try:  # the guarded read: no symlink swapped in after the check, no hard link to another's file
                (dest / p.name).write_bytes(read_submitted_file(p))
            except SubmissionError:
                continue
        for nb_name, text in res["autograded"].items():
            atomic_write(out / "autograded" / student / assignment / f"{nb_name}.ipynb", text)
        with warnings.catch_warnings(), (nullcontext(gb) if gb is not None else open_gradebook(db)) as gb:
            # nbgrader's own ORM use triggers SQLAlchemy autoflush warnings; they are not ours to fix.
            warnings.simplefilter("ignore")
            gb.update_or_create_student(student)
            submission = gb.update_or_create_submission(assignment, student)
            submission.timestamp = _timestamp(src)
            for nb in submission.notebooks:
                for grade in nb.grades:
                    score, manual = res["grades"].get(f"{nb.name}/{grade.name}", [0.0, False])
                    grade.auto_score = score
                    grade.needs_manual_grade = bool(manual) or grade.manual_score is not None
            gb.db.commit()
    atomic_write(ledger_dir / f"{student}.json", json.dumps(
        {"version": LEDGER_VERSION, "digest": res["digest"], "seed": seed, "rows": res["rows"],
         "notes": res["notes"], "retry": bool(res.get("retry"))}, indent=1))


def ledger_rows(out: Path) -> list[dict]:
    """Every graded row recorded in ``out``, all assignments, sorted by student then assignment."""
    rows = []
    for entry in sorted((Path(out) / ".dyncourse" / "results").glob("*/*.json")):
        try:
            rows.extend(json.loads(entry.read_text())["rows"])
        except (ValueError, KeyError):
            continue
    return sorted(rows, key=lambda r: (r["student_id"], r["assignment"]))

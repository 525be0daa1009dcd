"""A grading run of one assignment: the lock on the output folder, the tasks, and the records they leave."""

from __future__ import annotations

import fcntl
import json
import os
import time
import warnings
from pathlib import Path

from ..gradebook_db import gradebook_paths
from ..nbgrader_course import COURSE_ROOT, gradebook_url, open_gradebook
from ..safe_text import printable_name, scrub_surrogates, write_safe_csv
from .feedback import write_feedback
from .ledger import (
    LEDGER_VERSION,
    apply_late_penalties,
    commit_result,
    late_penalties,
    ledger_rows,
    merge_rows,
    rolled_back,
    submission_digest,
)
from .output_course import prepare_course, private_seed
from .pool import failed_result, run_pool
from .report import CSV_COLUMNS, NOT_GRADED, GraderBusy, GradeReport

__all__ = ["grade_assignment"]


class _Lock:
    def __init__(self, path: Path, wait: bool):
        path.parent.mkdir(parents=True, exist_ok=True)
        self.fh = open(path, "a+")
        try:
            fcntl.flock(self.fh, fcntl.LOCK_EX | (0 if wait else fcntl.LOCK_NB))
        except BlockingIOError:
            self.fh.seek(0)
            holder = self.fh.read().strip() or "another process"
            self.fh.close()
            raise GraderBusy(f"another `dyncourse grade` ({holder}) is grading into {path.parent.parent}; "
                             "wait for it to finish or pass --wait") from None
        self.fh.seek(0)
        self.fh.truncate()
        self.fh.write(f"pid {os.getpid()}")
        self.fh.flush()

    def release(self):
        fcntl.flock(self.fh, fcntl.LOCK_UN)
        self.fh.close()


def grade_assignment(assignment: str, submissions: Path, out: Path, *, workers: int | None = None,
                     source_root: Path = COURSE_ROOT, db_url: str | None = None, feedback: bool = True,
                     wait: bool = False, limits: dict | None = None, progress=None,
                     allow_unsealed: bool = False, scheduler: str | None = None) -> GradeReport:
    """Grade every submission of ``assignment`` under ``submissions`` into ``out``.

    Parameters
    ----------
    assignment : str
    submissions : path
        nbgrader layout: ``<student_id>/<assignment>/<notebook>.ipynb``.
    out : path
        Output course root (created); holds ``grades.csv``, ``gradebook.db``, ``autograded/``,
        ``feedback/``.
    workers : int, optional
        Parallel workers (default: one per core).
    db_url : str, optional
        Any SQLAlchemy URL for the gradebook, e.g. ``postgresql+psycopg://grader@db.example.edu/course``
        for a gradebook several graders share (default: ``$DYNCOURSE_DB_URL``, else the one ``out``'s
        ``nbgrader_config.py`` names, else SQLite in ``out``).  It is recorded in that file (mode 0600).
    feedback : bool
        Also write per-student feedback HTML with nbgrader.
    wait : bool
        Wait for another grader on ``out`` instead of refusing.
    limits : dict, optional
        Overrides of :class:`autograder.sandbox.Limits`.
    progress : callable, optional
        ``progress(done, total, student, text)`` after each submission.
    allow_unsealed : bool
        Where no sandbox isolation can be had, grade anyway with resource limits only (student code
        then reaches everything this user can: see :func:`autograder.sandbox.unsealed_warning`).
    scheduler : str, optional
        A Dask scheduler's address (or scheduler file): grade on its cluster's workers instead of
        ``workers`` local processes (:mod:`autograder.grading.dask_pool`); this process still records
        everything, and the workers must see the course's folders at the same paths.

    Returns
    -------
    GradeReport

    Raises
    ------
    autograder.sandbox.SandboxUnavailable
        When no isolation can be had and ``allow_unsealed`` is not set: nothing is graded.
    autograder.grading.dask_pool.ClusterUnavailable
        With ``scheduler``: the cluster cannot be reached, or a worker cannot see the course's files.
    """

    from ..sandbox import SandboxUnavailable, isolation_level

    if scheduler is None and isolation_level() == "none" and not allow_unsealed:  # on Dask, each worker is asked
        raise SandboxUnavailable("no sandbox isolation is available on this machine (not root, and unprivileged "
                                 "user namespaces do not work): refusing to run student code unsealed; pass "
                                 "--allow-unsealed to grade anyway, exposing the reference answers, the output "
                                 "folder with the ledger and the gradebook, and other students' files to it")
    limits = {**(limits or {}), "allow_unsealed": True} if allow_unsealed else limits
    t0 = time.monotonic()
    submissions, out = Path(submissions).resolve(), Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    lock = _Lock(out / ".dyncourse" / "grader.lock", wait)
    report = GradeReport(assignment, out)
    try:
        db = gradebook_url(out, db_url)
        with open_gradebook(db):
            pass  # its tables exist before nbgrader's own apps open it (created once, see open_gradebook)
        release = prepare_course(assignment, out, source_root=source_root, db_url=db)
        notebooks = {p.stem: str(p) for p in sorted(release.glob("*.ipynb"))}
        seed = private_seed(out)
        late = late_penalties([source_root, out])  # nbgrader's late-penalty settings, the course's then out's
        ledger_dir = out / ".dyncourse" / "results" / assignment
        students = sorted(p.name for p in submissions.iterdir()
                          if (p / assignment).is_dir() and not p.name.startswith("."))
        tasks, refused = [], []
        for student in students:
            folder = submissions / student / assignment
            if student != scrub_surrogates(student):
                # bytes that are not UTF-8: no gradebook, CSV or nbgrader path can hold this id
                refused.append({"student": student, "student_id": printable_name(student),
                                "assignment": assignment, "digest": ""})
                continue
            digest = submission_digest(folder, notebooks)
            entry = ledger_dir / f"{student}.json"
            if entry.exists():
                try:
                    saved = json.loads(entry.read_text())
                    if saved.get("digest") == digest and saved.get("seed") == seed \
                            and saved.get("version") == LEDGER_VERSION and not saved.get("retry"):
                        report.resumed.append(student)
                        continue
                except ValueError:
                    pass
            tasks.append({"student": student, "student_id": printable_name(student), "assignment": assignment,
                          "submission": str(folder), "notebooks": notebooks, "seed": seed, "digest": digest,
                          "limits": limits or {}, "hidden": [str(submissions), str(out), str(source_root),
                                                             *gradebook_paths(db)]})

        gradebook = None
        unrecorded: list[dict] = []  # rows whose ledger entry could not be written either (kept for grades.csv)

        def record(res: dict, use_gradebook: bool = True) -> None:
            nonlocal gradebook
            if use_gradebook and gradebook is None:  # one connection for the run; one transaction per submission
                gradebook = open_gradebook(db)
            commit_result(res, assignment, out, db, seed, ledger_dir, submissions,
                          gb=gradebook if use_gradebook else None, use_gradebook=use_gradebook)

        def commit(res: dict, task: dict) -> None:
            nonlocal gradebook
            try:
                try:
                    record(res)
                except Exception:  # noqa: BLE001 - once more, on a fresh transaction (see below)
                    # A gradebook shared with other graders: one may have added this student a moment ago
                    # (a unique key), or the database server restarted (a dead connection, replaced).
                    gradebook = rolled_back(gradebook)
                    record(res)
            except Exception as exc:  # noqa: BLE001 - one submission's data must not stop the class
                gradebook = rolled_back(gradebook)
                res = failed_result(task, notebooks, "error",
                              f"the grader could not record this submission ({type(exc).__name__}: "
                              f"{str(exc)[:200]}); it will be graded again on the next run", retry=True)
                try:
                    record(res)
                except Exception:  # noqa: BLE001 - the gradebook refuses it too: the ledger and CSV still say so
                    gradebook = rolled_back(gradebook)
                    try:
                        record(res, use_gradebook=False)
                    except Exception:  # noqa: BLE001 - not even the ledger: grades.csv gets the rows anyway
                        unrecorded.extend(res["rows"])
            if res.get("retry"):
                report.not_graded.append(res["student"])
            else:
                report.graded.append(res["student"])
            if progress:
                progress(report.done, len(students), printable_name(res["student"]), _progress_text(res["rows"]))

        for task in refused:  # recorded in the ledger and grades.csv only, never in the gradebook
            res = failed_result(task, notebooks, "error", f"the submission folder's name ({task['student_id']}) is not "
                                                    "valid UTF-8, so it cannot be a student id; rename the folder "
                                                    "to the student's id")
            try:
                record(res, use_gradebook=False)
            except Exception:  # noqa: BLE001 - grades.csv gets the rows anyway
                unrecorded.extend(res["rows"])
            report.refused.append(task["student_id"])
            if progress:
                progress(report.done, len(students), task["student_id"], "refused (folder name)")
        try:
            if scheduler:
                from .dask_pool import run_dask_pool

                run_dask_pool(tasks, scheduler, commit, assignment, notebooks)
            else:
                run_pool(tasks, workers or os.cpu_count() or 1, commit, assignment, notebooks,
                         keep_from_workers=(lock.fh.fileno(),))
        finally:
            if gradebook is not None:
                gradebook.close()

        try:  # once for the run, with the due date as it is now: resumed submissions too
            apply_late_penalties(db, assignment, late)
        except Exception as exc:  # noqa: BLE001 - grades.csv must still be written
            warnings.warn(f"the late penalties of {assignment} were not brought up to date ({type(exc).__name__}: "
                          f"{str(exc)[:200]}); run `dyncourse grade` again", stacklevel=1)
        everything = merge_rows(ledger_rows(out), unrecorded)
        report.rows = [r for r in everything if r["assignment"] == assignment]
        write_safe_csv(out / "grades.csv", everything, CSV_COLUMNS)
        if feedback and report.graded:
            write_feedback(out, assignment, report.graded, db, workers or os.cpu_count() or 1)
        with open_gradebook(db):
            pass  # the gradebook opens cleanly after the run
    finally:
        lock.release()
    report.seconds = time.monotonic() - t0
    return report


def _progress_text(rows: list[dict]) -> str:
    """``got/max`` over every graded cell (written answers included, as pending), as the table shows it."""
    got = sum(float(r["score"] or 0) for r in rows)
    top = sum(float(r["max_score"]) for r in rows)
    pending = sum(float(r["max_score"]) for r in rows if r["status"] == "manual")
    statuses = sorted({r["status"] for r in rows} & {NOT_GRADED, "error", "crashed"})
    return (f"{got:g}/{top:g}" + (f" ({pending:g} pending)" if pending else "")
            + (f" [{', '.join(statuses)}]" if statuses else ""))

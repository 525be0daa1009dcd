"""The grading pipeline: a folder of submissions in, gradebook, ``grades.csv`` and feedback out.

``grade_assignment`` takes nbgrader's layout (``SUBMISSIONS/<student_id>/<assignment>/<nb>.ipynb``) and
an output folder that it makes into an nbgrader course root (``source/``, ``release/``,
``submitted/``, ``autograded/``, ``feedback/``, ``gradebook.db``).  Submissions are graded in parallel,
each in a worker process of its own (forked for it, so a worker that dies is known to have died on
that submission); each worker runs the student's code sealed (:mod:`autograder.sandbox`) and judges
the outputs (:mod:`autograder.checks`).  A worker that dies is retried once, then its submission is
marked ``crashed``; a worker that fails with an error marks its submission ``error`` and leaves it
to be graded again on the next run.  Only the main process writes: the autograded notebooks, then
the gradebook (one transaction per submission), then a ledger entry.  A rerun after an interruption
skips submissions whose ledger entry matches their files, so it finishes the rest and gives the same
grades.  A second grader on the same output folder is refused while the first holds the lock.

No submission can stop the run: a commit that fails records that submission as ``error`` (to be
graded again), a folder whose name is not UTF-8 is refused with an error row, and a failure of the
grading machinery itself (the sandbox did not start, a worker could not be started) is retried and
then recorded as ``not graded``, never as the student's result.  Workers have a memory limit of
their own (:data:`WORKER_MEMORY_BYTES`).  Ids and messages are printed and written through
:mod:`autograder.safe_text`.
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import os
import resource
import secrets
import shutil
import sys
import time
import warnings
from collections import deque
from contextlib import nullcontext
from dataclasses import dataclass, field
from pathlib import Path

import nbformat

from . import registry
from .checks import CheckResult, calls_for, judge, reference_values
from .errors import NotFound, StepFailed
from .grader_notes import insert_grader_notes
from .nbgrader_course import COURSE_ROOT, api, open_gradebook, write_output_config
from .safe_text import clean_line, printable_name, scrub_surrogates, write_safe_csv
from .sandbox import Limits, run_sealed
from .student_text import StudentTextBudget, escape_student_html, student_markdown
from .submission import (
    MAX_NOTEBOOK_BYTES,
    SubmissionError,
    inspect,
    read_notebook,
    read_submitted_file,
    released_layout,
)

__all__ = ["GraderBusy", "GradeReport", "grade_assignment", "ledger_rows", "prepare_course"]

CSV_COLUMNS = ["student_id", "assignment", "notebook", "exercise", "score", "max_score", "status", "message"]
LEDGER_VERSION = 2  # 2: the rubric pays nothing without a right sampled case; older entries are regraded
NOT_GRADED = "not graded"
"""Status of the rows of a submission the grading machinery failed on (it is graded on the next run)."""
WORKER_MEMORY_BYTES = 2 * 1024**3
"""Address-space limit (soft RLIMIT_AS) of a grading worker.  A worker grading a chapter's samples peaks at
about 0.5 GiB of address space and 0.2 GiB resident; past the limit it fails like a worker that died."""
_OOM_EXIT = 86  # exit status of a worker that ran out of memory (and could not report it)


class InfrastructureError(RuntimeError):
    """The grading machinery failed on a submission (the sandbox did not start): not the student's result."""


class GraderBusy(RuntimeError):
    """Another grader holds the output folder."""


@dataclass
class GradeReport:
    """Summary of a grading run."""

    assignment: str
    out: Path
    graded: list[str] = field(default_factory=list)
    resumed: list[str] = field(default_factory=list)
    rows: list[dict] = field(default_factory=list)
    seconds: float = 0.0
    not_graded: list[str] = field(default_factory=list)
    """Submissions recorded as not graded (grading machinery failed, or the grader erred): rerun to grade."""
    refused: list[str] = field(default_factory=list)
    """Submission folders refused unread (their name cannot be a student id), as printable names."""

    @property
    def done(self) -> int:
        """Submissions accounted for in this run: graded, unchanged, refused or not graded."""
        return len(self.graded) + len(self.resumed) + len(self.not_graded) + len(self.refused)

    def summary(self) -> str:
        """One line for the end of ``dyncourse grade``: counts, time, rate, and what is left to do."""
        rate = len(self.graded) / self.seconds * 60 if self.seconds and self.graded else 0.0
        text = (f"{self.done} submissions ({len(self.resumed)} unchanged, skipped) in {self.seconds:.1f} s"
                + (f", {rate:.0f} per minute" if rate else "") + f"; grades in {self.out / 'grades.csv'}")
        if self.refused:
            text += (f"\n{len(self.refused)} folder(s) refused (the name is not a usable student id): "
                     + ", ".join(self.refused))
        if self.not_graded:
            text += (f"\n{len(self.not_graded)} submission(s) NOT GRADED (the grading machinery failed on "
                     f"them; see their rows): " + ", ".join(printable_name(s) for s in self.not_graded)
                     + "; run `dyncourse grade` again to grade them")
        return text

    def totals(self) -> dict[str, tuple[float, float]]:
        """Student -> (auto score, max auto score) over the auto-graded exercises."""
        out: dict[str, list[float]] = {}
        for row in self.rows:
            acc = out.setdefault(row["student_id"], [0.0, 0.0])
            if row["status"] != "manual":
                acc[0] += float(row["score"] or 0)
                acc[1] += float(row["max_score"])
        return {k: (v[0], v[1]) for k, v in out.items()}


# ---------------------------------------------------------------------------------------------
# The output course


def _digest_dir(path: Path) -> str:
    h = hashlib.sha256()
    for f in sorted(p for p in Path(path).rglob("*") if p.is_file()):
        h.update(str(f.relative_to(path)).encode())
        h.update(f.read_bytes())
    return h.hexdigest()


def prepare_course(assignment: str, out: Path, *, source_root: Path = COURSE_ROOT,
                   db_url: str | None = None) -> Path:
    """Make ``out`` an nbgrader course holding ``assignment``, released and in the gradebook.

    Returns the folder of released notebooks.
    """
    src = Path(source_root) / "source" / assignment
    if not src.is_dir():
        raise NotFound(f"no source for assignment {assignment!r} in {src.parent}")
    state = out / ".dyncourse"
    state.mkdir(parents=True, exist_ok=True)
    write_output_config(out, db_url)  # so that `nbgrader export` there keeps off our grades.csv
    digest = _digest_dir(src)
    stamp = state / f"{assignment}.source-sha256"
    release = out / "release" / assignment
    if stamp.exists() and stamp.read_text() == digest and release.is_dir():
        return release
    dest = out / "source" / assignment
    if dest.exists():
        shutil.rmtree(dest)
    shutil.copytree(src, dest, ignore=shutil.ignore_patterns(".ipynb_checkpoints", "__pycache__"))
    result = api(out, db_url).generate_assignment(assignment, force=True, create=True)
    if not result.get("success"):
        raise StepFailed(f"nbgrader generate_assignment failed for {assignment}:\n{result.get('log', '')}"
                           f"\n{result.get('error', '')}")
    from .release import finish_release  # the same release files as `dyncourse release` writes

    finish_release(release)
    stamp.write_text(digest)
    return release


def _seed(out: Path) -> int:
    path = out / ".dyncourse" / "seed"
    if not path.exists():
        from .public_checks import PUBLIC_SEED

        seed = PUBLIC_SEED
        while seed == PUBLIC_SEED:  # the private cases must never be the public ones students have
            seed = secrets.randbelow(2**31)
        _atomic_write(path, str(seed))
    return int(path.read_text())


def _atomic_write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "w", encoding="utf-8") as fh:
        # a lone surrogate (a notebook can hold "\udcff") has no UTF-8 form: U+FFFD takes its place
        fh.write(scrub_surrogates(text))
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


# ---------------------------------------------------------------------------------------------
# One submission (runs in a worker process)


def _result_output(result: CheckResult) -> dict:
    data = {"text/plain": result.text(), "text/html": result._repr_html_()}
    if result.figure_png:
        import base64

        data["image/png"] = base64.b64encode(result.figure_png).decode()
    return nbformat.v4.new_output("display_data", data=data)


def _fault_hook(student: str) -> dict:
    """Fault injection for the robustness tests; returns overrides of the sandbox's limits.

    ``DYNCOURSE_FAULT`` holds ``;``-separated ``<kind>:<student>:<argument>`` (``*`` for every student):
    ``kill`` kills the worker, ``kill-once`` kills it once (the argument is a marker file), ``hog``
    makes the worker ask for more memory than :data:`WORKER_MEMORY_BYTES`, ``noboot`` gives the sandbox
    no time to start (a real boot failure of the sandbox).
    """
    overrides = {}
    for spec in filter(None, os.environ.get("DYNCOURSE_FAULT", "").split(";")):
        kind, who, *rest = spec.split(":", 2)
        if who not in (student, "*"):
            continue
        if kind == "kill-once":
            marker = Path(rest[0])
            if marker.exists():
                continue
            marker.write_text("killed once")
            os._exit(137)
        elif kind == "kill":
            os._exit(137)
        elif kind == "hog":
            # calloc'd and never touched: without a limit this costs address space only, not memory
            hog = bytes(WORKER_MEMORY_BYTES + 256 * 1024**2)
            del hog
        elif kind == "noboot":
            overrides["boot_seconds"] = 1e-3
    return overrides


def grade_submission(task: dict) -> dict:
    """Grade one student's submission of one assignment; returns plain data for the main process."""
    student = task["student"]
    faults = _fault_hook(student)
    # Library warnings raised while the reference is evaluated (e.g. python-control's remark on direct
    # feedthrough) say nothing about the student; keep the grader's output to its own messages.
    warnings.simplefilter("ignore")
    exercises = {ex.grade_id: ex for ex in registry.by_assignment(task["assignment"])}
    limits = Limits(**{**task.get("limits", {}), **faults})
    rows, grades, autograded, notes = [], {}, {}, []
    for nb_name, released_path in task["notebooks"].items():
        released = nbformat.read(released_path, as_version=4)
        layout = released_layout(released)
        folder = Path(task["submission"])
        path = folder / f"{nb_name}.ipynb"
        results: dict[str, CheckResult] = {}
        try:
            if folder.resolve() != folder.absolute():
                raise SubmissionError("error", f"the submission folder {folder.name} is (or is inside) a "
                                               "symbolic link; submit the notebook itself")
            submitted = read_notebook(path)
            insp = inspect(submitted, released)
        except SubmissionError as exc:
            submitted, insp = None, None
            for gid, cell in layout.items():
                ex = exercises.get(gid)
                results[gid] = CheckResult(ex.id if ex else gid, 0.0, cell.points, exc.status, exc.message)
        if insp is not None:
            todo = []
            for gid, cell in layout.items():
                ex = exercises.get(gid)
                if cell.manual:
                    continue
                if ex is None:
                    results[gid] = CheckResult(gid, 0.0, cell.points, "error",
                                               f"no registered exercise for check cell {gid}")
                elif gid in insp.tampered:
                    results[gid] = CheckResult.zero(ex, "tampered", insp.tampered[gid], cell.points)
                else:
                    todo.append(ex)
            cases = {ex.id: ex.make_cases(task["seed"]) for ex in todo}
            outcome = run_sealed(insp.code_cells, [calls_for(ex, cases[ex.id]) for ex in todo],
                                 limits=limits, hidden=task.get("hidden", ()))
            if outcome.boot_error:  # nothing of the student's ran: their result is not known
                raise InfrastructureError(outcome.boot_error)
            if outcome.skipped_cells:
                notes.extend(clean_line(f"{nb_name}: {why}") for why in outcome.skipped_cells.values())
            for ex in todo:
                # the released cell's points (the instructor's, from the source notebook) are the maximum
                top = layout[ex.grade_id].points
                if ex.id in outcome.failures:
                    status, message = outcome.failures[ex.id]
                    results[ex.grade_id] = CheckResult.zero(ex, status, message, top)
                elif ex.id in outcome.missing or ex.id not in outcome.outputs:
                    hint = _missing_hint(ex, outcome)
                    results[ex.grade_id] = CheckResult.zero(ex, "missing", hint, top)
                else:
                    results[ex.grade_id] = _judge(ex, cases[ex.id], outcome.outputs[ex.id], task["seed"], top)
            # points put back from the release cost nothing; the instructor is told (ledger notes, grades.csv)
            notes.extend(clean_line(f"{nb_name}: {why}") for why in insp.restored.values())
            for gid, cell in layout.items():
                if cell.manual and gid in insp.tampered:
                    results[gid] = CheckResult(gid, 0.0, cell.points, "tampered", insp.tampered[gid])
        for gid, cell in layout.items():
            res = results.get(gid)
            # export matches a manual row by its exact message: its note goes to the ledger only
            restored = f" Note: {insp.restored[gid]}." if insp is not None and gid in insp.restored else ""
            if cell.manual and (res is None or res.status not in ("tampered", "error", "missing")):
                rows.append(_row(task, nb_name, gid, None, cell.points, "manual", "waits for a person"))
                grades[f"{nb_name}/{gid}"] = [None, True]
                continue
            rows.append(_row(task, nb_name, res.exercise, res.score, res.max_score, res.status,
                             res.message + restored))
            grades[f"{nb_name}/{gid}"] = [res.score, False]
        graded_nb = _autograded_notebook(submitted, released, layout, results)
        # formgrader shows graders the model answer and rubric beside each written answer (not feedback)
        insert_grader_notes(graded_nb, Path(released_path).parents[2] / "source" / task["assignment"]
                            / f"{nb_name}.ipynb")
        autograded[nb_name] = nbformat.writes(graded_nb)
    return {"student": task["student"], "rows": rows, "grades": grades, "autograded": autograded,
            "notes": notes, "digest": task["digest"]}


def _judge(ex, cases, outputs, seed, points) -> CheckResult:
    """:func:`judge` out of ``points``, with a grader-side failure on one answer costing that answer, not the run."""
    try:
        return judge(ex, cases, outputs, seed=seed, points=points)
    except Exception as exc:  # noqa: BLE001 - whatever the outputs were, the other exercises go on
        return CheckResult.zero(ex, "error", f"the grader could not read this answer "
                                             f"({type(exc).__name__}: {str(exc)[:160]})", points)


def _missing_hint(ex, outcome) -> str:
    msg = f"{ex.function} is not defined: run-able code defining `def {ex.signature}:` was not found"
    errors = [e for e in outcome.cell_errors.values()]
    if errors:
        msg += f" (a cell raised {errors[0][:120]})"
    elif outcome.skipped_cells:
        msg += f" ({next(iter(outcome.skipped_cells.values()))})"
    return msg


def _row(task, nb_name, exercise, score, max_score, status, message) -> dict:
    # The id is spelled out (escapes visible) and the message cleaned here, so that the ledger and
    # every table and CSV made from it hold only printable text, whatever a folder or exception held.
    return {
        "student_id": task.get("student_id") or printable_name(task["student"]),
        "assignment": task["assignment"],
        "notebook": nb_name,
        "exercise": clean_line(exercise),
        "score": "" if score is None else f"{score:g}",
        "max_score": f"{max_score:g}",
        "status": status,
        "message": " ".join(clean_line(message).split())[:500],
    }


def _cell_grade_id(cell) -> str | None:
    md = cell.get("metadata")
    meta = md.get("nbgrader") if isinstance(md, dict) else None
    gid = meta.get("grade_id") if isinstance(meta, dict) else None
    return gid if isinstance(gid, str) else None


def _autograded_notebook(submitted, released, layout, results):
    """The submission with outputs cleared, check cells restored and the grader's verdicts shown.

    nbgrader metadata is the release's: a cell's metadata the student edited is put back, and metadata
    the release does not have (a cell the student marked as graded, a graded cell renamed, the copy
    of a duplicated cell) is dropped, so nbgrader's feedback sees exactly the released cells.
    This notebook is what feedback and formgrader render, so the student's markdown is made safe and
    cheap to render here (:func:`autograder.student_text.student_markdown`), and each check cell is
    given its exercise's name for feedback's contents list.
    """
    base = submitted if submitted is not None else released
    nb = nbformat.from_dict(json.loads(nbformat.writes(base)))
    rel_cells = {_cell_grade_id(c): c for c in released.cells}
    kept, seen, named = [], set(), set()
    for cell in nb.cells:
        if cell.cell_type == "code":
            cell.outputs = []
            cell.execution_count = None
        gid = _cell_grade_id(cell)
        if not isinstance(cell.get("metadata"), dict):
            cell["metadata"] = nbformat.NotebookNode()
        if gid in rel_cells and gid not in named and gid is not None:
            cell.metadata["nbgrader"] = json.loads(json.dumps(rel_cells[gid].metadata["nbgrader"]))
            named.add(gid)
        else:
            cell.metadata.pop("nbgrader", None)
        if gid in layout:
            if gid in seen:
                continue  # a duplicate of a graded cell is dropped
            seen.add(gid)
            if not layout[gid].manual or cell.cell_type != layout[gid].cell_type:
                cell = nbformat.from_dict(json.loads(json.dumps(rel_cells[gid])))
        kept.append(cell)
    for gid in layout:
        if gid not in seen:
            kept.append(nbformat.from_dict(json.loads(json.dumps(rel_cells[gid]))))
    def text(cell) -> str:
        return cell.source if isinstance(cell.source, str) else "".join(cell.source)

    released_text = {text(c) for c in released.cells if c.cell_type in ("markdown", "raw")}
    budget = StudentTextBudget()  # what feedback and formgrader render of this notebook's student markdown
    for cell in kept:
        gid = _cell_grade_id(cell)
        if cell.cell_type == "code" and gid in results and not layout[gid].manual:
            cell.outputs = [_result_output(results[gid])]
            cell.metadata["dyncourse"] = {"title": _exercise_title(results[gid].exercise)}  # feedback's contents
        elif cell.cell_type == "markdown" and text(cell) not in released_text:
            # escaped, links checked, and bounded in rendering cost (see autograder.student_text)
            cell.source, attachments = student_markdown(text(cell), cell.get("attachments"), budget)
            cell.pop("attachments", None)
            if attachments:
                cell["attachments"] = attachments
        elif cell.cell_type == "raw" and text(cell) not in released_text:
            cell.source = escape_student_html(text(cell))  # raw cells are shown through clean_html, not markdown
    nb.cells = kept
    return nb


def _exercise_title(exercise_id: str) -> str:
    """How feedback's contents list names a check cell: the function and what it computes."""
    try:
        ex = registry.get(exercise_id)
    except KeyError:
        return exercise_id
    return f"{ex.function}: {ex.description}" if ex.description else ex.function


# ---------------------------------------------------------------------------------------------
# The run


def _submission_digest(folder: Path, notebooks) -> str:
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
    return h.hexdigest()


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
                     allow_unsealed: bool = False) -> GradeReport:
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
        Any SQLAlchemy URL for the gradebook (default: SQLite in ``out``).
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

    Returns
    -------
    GradeReport

    Raises
    ------
    autograder.sandbox.SandboxUnavailable
        When no isolation can be had and ``allow_unsealed`` is not set: nothing is graded.
    """

    from .sandbox import SandboxUnavailable, isolation_level

    if isolation_level() == "none" and not allow_unsealed:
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
        release = prepare_course(assignment, out, source_root=source_root, db_url=db_url)
        notebooks = {p.stem: str(p) for p in sorted(release.glob("*.ipynb"))}
        db = db_url or f"sqlite:///{out / 'gradebook.db'}"
        seed = _seed(out)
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
            digest = _submission_digest(folder, notebooks)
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
                                                             *_db_folder(db_url)]})

        gradebook = None
        unrecorded: list[dict] = []  # rows whose ledger entry could not be written either (kept for grades.csv)

        def record(res: dict, use_gradebook: bool = True) -> None:
            nonlocal gradebook
            if use_gradebook and gradebook is None:  # one connection for the run; one transaction per submission
                gradebook = open_gradebook(db)
            _commit(res, assignment, out, db, seed, ledger_dir, submissions,
                    gb=gradebook if use_gradebook else None, use_gradebook=use_gradebook)

        def commit(res: dict, task: dict) -> None:
            nonlocal gradebook
            try:
                record(res)
            except Exception as exc:  # noqa: BLE001 - one submission's data must not stop the class
                gradebook = _rolled_back(gradebook)
                res = _failed(task, notebooks, "error",
                              f"the grader could not record this submission ({type(exc).__name__}: "
                              f"{str(exc)[:200]}); it will be graded again on the next run", retry=True)
                try:
                    record(res)
                except Exception:  # noqa: BLE001 - the gradebook refuses it too: the ledger and CSV still say so
                    gradebook = _rolled_back(gradebook)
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
            res = _failed(task, notebooks, "error", f"the submission folder's name ({task['student_id']}) is not "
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
            _run_pool(tasks, workers or os.cpu_count() or 1, commit, assignment, notebooks,
                      keep_from_workers=(lock.fh.fileno(),))
        finally:
            if gradebook is not None:
                gradebook.close()

        everything = _merge_rows(ledger_rows(out), unrecorded)
        report.rows = [r for r in everything if r["assignment"] == assignment]
        write_safe_csv(out / "grades.csv", everything, CSV_COLUMNS)
        if feedback and report.graded:
            _feedback(out, assignment, report.graded, db, workers or os.cpu_count() or 1)
        with open_gradebook(db):
            pass  # the gradebook opens cleanly after the run
    finally:
        lock.release()
    report.seconds = time.monotonic() - t0
    return report


def _db_folder(db_url: str | None) -> list[str]:
    """The folder of an SQLite gradebook given by URL (hidden from graded code, like ``out``)."""
    if not db_url or not db_url.startswith("sqlite:///") or db_url == "sqlite:///:memory:":
        return []
    return [str(Path(db_url[len("sqlite:///"):].split("?")[0]).resolve().parent)]


def _task_deadline(task: dict) -> float:
    """Wall time after which a worker is deemed stuck: the sandbox's own worst case, plus judging."""
    lim = Limits(**task.get("limits", {}))
    per_notebook = (lim.max_reruns + 1) * (lim.boot_seconds + 10) + lim.total_seconds
    return len(task["notebooks"]) * per_notebook + 120


def _die_with_parent(parent: int) -> None:
    """Have the kernel kill this process when the grader dies (so no worker outlives it)."""
    import ctypes
    import signal

    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass
    if os.getppid() != parent:
        os._exit(1)


def _limit_memory(limit: int) -> None:
    """Cap this worker's address space at ``limit`` bytes (the soft limit only).

    The hard limit stays where it was, so that the sandbox this worker starts can still set its own
    (larger) limit, whether or not the grader runs as root.
    """
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    if hard != resource.RLIM_INFINITY:
        limit = min(limit, hard)
    try:
        resource.setrlimit(resource.RLIMIT_AS, (limit, hard))
    except (ValueError, OSError):
        pass


def _worker(task: dict, conn, parent: int, close_fds) -> None:
    """Body of a worker process: grade one submission and send the result (or the error) back."""
    _die_with_parent(parent)
    for fd in close_fds:  # the grader's lock belongs to the grader alone
        try:
            os.close(fd)
        except OSError:
            pass
    _limit_memory(WORKER_MEMORY_BYTES)
    try:
        message = ("ok", grade_submission(task))
    except MemoryError:
        message = ("oom", f"the grading worker ran out of its {WORKER_MEMORY_BYTES / 1024**3:g} GiB of memory "
                          "twice on this submission")
    except InfrastructureError as exc:
        message = ("infra", str(exc)[:300])
    except Exception as exc:  # noqa: BLE001 - reported to the main process, which records it
        message = ("error", f"{type(exc).__name__}: {str(exc)[:300]}")
    try:
        conn.send(message)
        conn.close()
    except MemoryError:
        os._exit(_OOM_EXIT)


def _run_pool(tasks, workers, commit, assignment, notebooks, *, keep_from_workers=()) -> None:
    """Grade ``tasks`` in forked worker processes, ``workers`` at a time, one process per submission.

    A worker that dies (killed, out of its memory, or stuck past :func:`_task_deadline`) gets its
    submission retried once in a fresh process; a second death marks it ``crashed``.  A worker that
    raises marks its submission ``error`` (and the ledger lets the next run grade it again).  A
    failure of the machinery (the sandbox did not start, no worker could be started) is retried
    once too, then recorded as :data:`NOT_GRADED`, and the next run grades it.
    ``commit(result, task)`` records each submission.
    """
    import multiprocessing
    from multiprocessing.connection import wait

    if not tasks:
        return
    for ex in registry.by_assignment(assignment):
        try:  # reference values computed once here are inherited by every forked worker
            reference_values(ex, ex.make_cases(tasks[0]["seed"]), tasks[0]["seed"])
        except Exception:  # noqa: BLE001 - the workers meet (and report) the same failure
            pass
    try:  # the feedback figure's modules, imported once here rather than in every forked worker
        import matplotlib.backends.backend_agg  # noqa: F401
        import matplotlib.figure  # noqa: F401
    except ImportError:
        pass
    ctx = multiprocessing.get_context("fork")
    queue, deaths, infra, running = deque(tasks), {}, {}, {}
    me = os.getpid()

    def finish(task, message) -> None:
        kind, payload = message
        student = task["student"]
        if kind == "ok":
            commit(payload, task)
        elif kind == "error":
            commit(_failed(task, notebooks, "error", f"the grader failed on this submission ({payload}); "
                                                     "it will be graded again on the next run", retry=True), task)
        elif kind == "infra":
            infra[student] = infra.get(student, 0) + 1
            if infra[student] < 2:
                queue.append(task)
            else:
                commit(_not_graded(task, notebooks, payload), task)
        else:
            deaths[student] = deaths.get(student, 0) + 1
            if deaths[student] < 2:
                queue.append(task)
            else:
                commit(_crashed(task, notebooks, payload), task)

    def start(task) -> None:
        recv = send = None
        try:
            recv, send = ctx.Pipe(duplex=False)
            proc = ctx.Process(target=_worker, args=(task, send, me, keep_from_workers),
                               name=f"grade-{task['student_id']}")
            proc.start()
        except Exception as exc:  # noqa: BLE001 - out of processes or descriptors: the machine's failure
            for end in (recv, send):
                if end is not None:
                    end.close()
            finish(task, ("infra", f"no grading worker could be started ({type(exc).__name__}: "
                                   f"{str(exc)[:200]})"))
            return
        send.close()
        running[recv] = (proc, task, time.monotonic() + _task_deadline(task))

    try:
        while queue or running:
            while queue and len(running) < max(1, workers):
                start(queue.popleft())
            for conn in wait(list(running), timeout=1.0):
                proc, task, _ = running.pop(conn)
                try:
                    message = conn.recv()
                except (EOFError, OSError):
                    message = ("died", "the grading worker died twice on this submission")
                except Exception as exc:  # noqa: BLE001 - an unreadable result is a grader error
                    message = ("error", f"unreadable result: {type(exc).__name__}")
                conn.close()
                proc.join(timeout=30)
                if proc.is_alive():
                    proc.kill()
                    proc.join()
                if message[0] == "died" and proc.exitcode == _OOM_EXIT:
                    message = ("oom", f"the grading worker ran out of its {WORKER_MEMORY_BYTES / 1024**3:g} GiB "
                                      "of memory twice on this submission")
                finish(task, message)
            now = time.monotonic()
            for conn, (proc, task, deadline) in list(running.items()):
                if now > deadline:
                    running.pop(conn)
                    proc.kill()
                    proc.join()
                    conn.close()
                    finish(task, ("died", "the grading worker got stuck twice on this submission"))
    finally:
        for conn, (proc, _, _) in running.items():
            proc.kill()
            proc.join()
            conn.close()


def _failed(task: dict, notebooks, status: str, message: str, *, retry: bool = False) -> dict:
    """Zero rows with ``status`` and ``message`` for every graded cell of the task's notebooks."""
    rows, grades = [], {}
    exercises = {ex.grade_id: ex for ex in registry.by_assignment(task["assignment"])}
    for nb_name, path in notebooks.items():
        for gid, cell in released_layout(nbformat.read(path, as_version=4)).items():
            ex = exercises.get(gid)
            rows.append(_row(task, nb_name, ex.id if ex else gid, 0.0, cell.points, status, message))
            grades[f"{nb_name}/{gid}"] = [0.0, False]
    return {"student": task["student"], "rows": rows, "grades": grades, "autograded": {}, "notes": [],
            "digest": task["digest"], "retry": retry}


def _crashed(task: dict, notebooks, message: str = "the grading worker died twice on this submission") -> dict:
    return _failed(task, notebooks, "crashed", message)


def _not_graded(task: dict, notebooks, why: str) -> dict:
    """Rows of a submission the grading machinery failed on: no score, and graded again on the next run.

    In the gradebook its cells get no automatic score and are flagged for a person (formgrader lists
    them as needing grading) until a run grades them.
    """
    res = _failed(task, notebooks, NOT_GRADED, f"not graded: {why}; the next `dyncourse grade` grades it",
                  retry=True)
    for row in res["rows"]:
        row["score"] = ""
    res["grades"] = {key: [None, True] for key in res["grades"]}
    return res


def _progress_text(rows: list[dict]) -> str:
    """``got/max`` over every graded cell (written answers included, as pending), as the table shows it."""
    got = sum(float(r["score"] or 0) for r in rows)
    top = sum(float(r["max_score"]) for r in rows)
    pending = sum(float(r["max_score"]) for r in rows if r["status"] == "manual")
    statuses = sorted({r["status"] for r in rows} & {NOT_GRADED, "error", "crashed"})
    return (f"{got:g}/{top:g}" + (f" ({pending:g} pending)" if pending else "")
            + (f" [{', '.join(statuses)}]" if statuses else ""))


def _rolled_back(gb):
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


def _merge_rows(recorded: list[dict], unrecorded: list[dict]) -> list[dict]:
    """Ledger rows with the rows of submissions whose ledger entry could not be written in their place."""
    if not unrecorded:
        return recorded
    replaced = {(r["student_id"], r["assignment"]) for r in unrecorded}
    rows = [r for r in recorded if (r["student_id"], r["assignment"]) not in replaced] + unrecorded
    return sorted(rows, key=lambda r: (r["student_id"], r["assignment"]))


def _commit(res: dict, assignment: str, out: Path, db: str, seed: int, ledger_dir: Path,
            submissions: Path, gb=None, use_gradebook: bool = True) -> None:
    """Record one submission: its files in ``submitted/`` and ``autograded/``, the gradebook, the ledger.

    ``use_gradebook=False`` records the ledger entry only (a refused folder, or a gradebook that
    refused the submission).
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
            _atomic_write(out / "autograded" / student / assignment / f"{nb_name}.ipynb", text)
        with warnings.catch_warnings(), (nullcontext(gb) if gb is not None else open_gradebook(db)) as gb:
            # nbgrader's own ORM use triggers SQLAlchemy autoflush warnings; they are not ours to fix.
            warnings.simplefilter("ignore")
            gb.update_or_create_student(student)
            submission = gb.update_or_create_submission(assignment, student)
            for nb in submission.notebooks:
                for grade in nb.grades:
                    score, manual = res["grades"].get(f"{nb.name}/{grade.name}", [0.0, False])
                    grade.auto_score = score
                    grade.needs_manual_grade = bool(manual) or grade.manual_score is not None
            gb.db.commit()
    _atomic_write(ledger_dir / f"{student}.json", json.dumps(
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


def _feedback_one(args) -> tuple[str, bool, str]:
    """Run nbgrader's generate_feedback for one student (in a process of its own, see :func:`_feedback`)."""
    from .nbgrader_course import generate_feedback

    out, assignment, student, db = args
    result = generate_feedback(Path(out), assignment, student, db)
    return student, bool(result.get("success")), result.get("error", "") or ""


def _feedback_child(job: tuple, conn, parent: int) -> None:
    """Body of a feedback process: close the grader's lock, render, send ``(student, ok, error)`` back."""
    _die_with_parent(parent)
    lock = str(Path(job[0]) / ".dyncourse" / "grader.lock")
    for fd in os.listdir("/proc/self/fd"):  # the lock (inherited through fork) belongs to the grader alone
        try:
            if os.readlink(f"/proc/self/fd/{fd}") == lock:
                os.close(int(fd))
        except OSError:
            pass
    try:
        message = _feedback_one(job)
    except Exception as exc:  # noqa: BLE001 - reported to the grader, which goes on with the others
        message = (job[2], False, f"{type(exc).__name__}: {str(exc)[:300]}")
    conn.send(message)
    conn.close()


FEEDBACK_SECONDS = 120.0
"""Wall time one notebook's feedback may take before its process is stopped (normal: a few seconds)."""


def _feedback(out: Path, assignment: str, students: list[str], db: str, workers: int, *,
              seconds_per_notebook: float = FEEDBACK_SECONDS) -> list[tuple[str, bool, str]]:
    """Write feedback HTML with nbgrader for ``students``, each in a forked process with a deadline.

    Rendering is the one step of a run whose time the student's text decides (nbconvert's markdown
    renderer is super-linear on some inputs; :mod:`autograder.student_text` bounds what the autograded
    notebook holds, and this deadline bounds whatever is left).  A student whose feedback fails or
    takes longer than ``seconds_per_notebook`` per notebook gets a warning, and their feedback folder for
    the assignment is removed (never a stale page with old scores); the others go on.  The grader's lock
    is therefore held for at most ``len(students) / workers`` deadlines.

    Returns
    -------
    list of (student, ok, message)
        In the order of ``students``.
    """
    import multiprocessing
    from multiprocessing.connection import wait

    import nbgrader.apps  # noqa: F401 - imported once here, inherited by every forked process

    out = Path(out)
    n_notebooks = max(1, len(list((out / "release" / assignment).glob("*.ipynb"))))
    limit = seconds_per_notebook * n_notebooks
    ctx = multiprocessing.get_context("fork")
    queue, running, results = deque(students), {}, {}
    try:
        while queue or running:
            while queue and len(running) < max(1, workers):
                student = queue.popleft()
                recv, send = ctx.Pipe(duplex=False)
                proc = ctx.Process(target=_feedback_child, args=((str(out), assignment, student, db), send,
                                                                 os.getpid()), name="feedback")
                proc.start()
                send.close()
                running[recv] = (proc, student, time.monotonic() + limit)
            for conn in wait(list(running), timeout=1.0):
                proc, student, _ = running.pop(conn)
                try:
                    _, ok, error = conn.recv()
                except (EOFError, OSError):
                    ok, error = False, f"the feedback process died (exit status {proc.exitcode})"
                conn.close()
                proc.join(timeout=30)
                if proc.is_alive():
                    proc.kill()
                    proc.join()
                results[student] = (bool(ok), str(error))
            now = time.monotonic()
            for conn, (proc, student, deadline) in list(running.items()):
                if now > deadline:
                    running.pop(conn)
                    proc.kill()
                    proc.join()
                    conn.close()
                    results[student] = (False, f"rendering took longer than {limit:g} s "
                                               f"({seconds_per_notebook:g} s per notebook) and was stopped")
    finally:
        for conn, (proc, _, _) in running.items():
            proc.kill()
            proc.join()
            conn.close()
    report = []
    for student in students:
        ok, error = results.get(student, (False, "not run"))
        if not ok:
            shutil.rmtree(out / "feedback" / student / assignment, ignore_errors=True)
            print(f"warning: no feedback for {printable_name(student)}: {clean_line(error.strip()[-300:])}",
                  file=sys.stderr)
        report.append((student, ok, error))
    return report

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
"""

from __future__ import annotations

import csv
import fcntl
import hashlib
import json
import os
import secrets
import shutil
import sys
import time
import warnings
from collections import deque
from concurrent.futures import ProcessPoolExecutor
from contextlib import nullcontext
from dataclasses import dataclass, field
from pathlib import Path

import nbformat

from . import registry
from .checks import CheckResult, calls_for, judge, reference_values
from .nbgrader_course import COURSE_ROOT, api
from .sandbox import Limits, run_sealed
from .submission import MAX_NOTEBOOK_BYTES, SubmissionError, inspect, read_notebook, released_layout

__all__ = ["GraderBusy", "GradeReport", "grade_assignment", "ledger_rows", "prepare_course"]

CSV_COLUMNS = ["student_id", "assignment", "notebook", "exercise", "score", "max_score", "status", "message"]
LEDGER_VERSION = 1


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
        raise FileNotFoundError(f"no source for assignment {assignment!r} in {src.parent}")
    state = out / ".dyncourse"
    state.mkdir(parents=True, exist_ok=True)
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
        raise RuntimeError(f"nbgrader generate_assignment failed for {assignment}:\n{result.get('log', '')}"
                           f"\n{result.get('error', '')}")
    stamp.write_text(digest)
    return release


def _seed(out: Path) -> int:
    path = out / ".dyncourse" / "seed"
    if not path.exists():
        _atomic_write(path, str(secrets.randbelow(2**31)))
    return int(path.read_text())


def _atomic_write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "w", encoding="utf-8") as fh:
        fh.write(text)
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


def _fault_hook(student: str) -> None:
    """Fault injection for the robustness tests: ``DYNCOURSE_FAULT=kill-once:<student>:<marker>``."""
    spec = os.environ.get("DYNCOURSE_FAULT", "")
    if not spec.startswith("kill"):
        return
    kind, who, *rest = spec.split(":", 2)
    if who != student:
        return
    if kind == "kill-once":
        marker = Path(rest[0])
        if marker.exists():
            return
        marker.write_text("killed once")
    os._exit(137)


def grade_submission(task: dict) -> dict:
    """Grade one student's submission of one assignment; returns plain data for the main process."""
    student = task["student"]
    _fault_hook(student)
    # Library warnings raised while the reference is evaluated (e.g. python-control's remark on direct
    # feedthrough) say nothing about the student; keep the grader's output to its own messages.
    warnings.simplefilter("ignore")
    exercises = {ex.grade_id: ex for ex in registry.by_assignment(task["assignment"])}
    limits = Limits(**task.get("limits", {}))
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
                    results[gid] = CheckResult.zero(ex, "tampered", insp.tampered[gid])
                else:
                    todo.append(ex)
            cases = {ex.id: ex.make_cases(task["seed"]) for ex in todo}
            outcome = run_sealed(insp.code_cells, [calls_for(ex, cases[ex.id]) for ex in todo],
                                 limits=limits, hidden=task.get("hidden", ()))
            if outcome.skipped_cells:
                notes.extend(f"{nb_name}: {why}" for why in outcome.skipped_cells.values())
            for ex in todo:
                if ex.id in outcome.failures:
                    status, message = outcome.failures[ex.id]
                    results[ex.grade_id] = CheckResult.zero(ex, status, message)
                elif ex.id in outcome.missing or ex.id not in outcome.outputs:
                    hint = _missing_hint(ex, outcome)
                    results[ex.grade_id] = CheckResult.zero(ex, "missing", hint)
                else:
                    results[ex.grade_id] = _judge(ex, cases[ex.id], outcome.outputs[ex.id], task["seed"])
            for gid, cell in layout.items():
                if cell.manual and gid in insp.tampered:
                    results[gid] = CheckResult(gid, 0.0, cell.points, "tampered", insp.tampered[gid])
        for gid, cell in layout.items():
            res = results.get(gid)
            if cell.manual and (res is None or res.status not in ("tampered", "error", "missing")):
                rows.append(_row(task, nb_name, gid, None, cell.points, "manual", "waits for a person"))
                grades[f"{nb_name}/{gid}"] = [None, True]
                continue
            rows.append(_row(task, nb_name, res.exercise, res.score, res.max_score, res.status, res.message))
            grades[f"{nb_name}/{gid}"] = [res.score, False]
        autograded[nb_name] = nbformat.writes(_autograded_notebook(submitted, released, layout, results))
    return {"student": task["student"], "rows": rows, "grades": grades, "autograded": autograded,
            "notes": notes, "digest": task["digest"]}


def _judge(ex, cases, outputs, seed) -> CheckResult:
    """:func:`judge`, with a grader-side failure on one answer costing that answer, not the run."""
    try:
        return judge(ex, cases, outputs, seed=seed)
    except Exception as exc:  # noqa: BLE001 - whatever the outputs were, the other exercises go on
        return CheckResult.zero(ex, "error", f"the grader could not read this answer "
                                             f"({type(exc).__name__}: {str(exc)[:160]})")


def _missing_hint(ex, outcome) -> str:
    msg = f"{ex.function} is not defined: run-able code defining `def {ex.signature}:` was not found"
    errors = [e for e in outcome.cell_errors.values()]
    if errors:
        msg += f" (a cell raised {errors[0][:120]})"
    elif outcome.skipped_cells:
        msg += f" ({next(iter(outcome.skipped_cells.values()))})"
    return msg


def _row(task, nb_name, exercise, score, max_score, status, message) -> dict:
    return {
        "student_id": task["student"],
        "assignment": task["assignment"],
        "notebook": nb_name,
        "exercise": exercise,
        "score": "" if score is None else f"{score:g}",
        "max_score": f"{max_score:g}",
        "status": status,
        "message": " ".join(str(message).split())[:500],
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
    for cell in kept:
        gid = _cell_grade_id(cell)
        if cell.cell_type == "code" and gid in results and not layout[gid].manual:
            cell.outputs = [_result_output(results[gid])]
        elif cell.cell_type in ("markdown", "raw") and text(cell) not in released_text:
            cell.source = escape_student_html(text(cell))
    nb.cells = kept
    return nb


def escape_student_html(text: str) -> str:
    """Neutralise raw HTML in text a student wrote, before it reaches feedback or formgrader pages.

    Markdown passes raw HTML through to the page, so a ``<script>`` or an ``onerror=`` attribute in a
    written answer would run in the instructor's browser when they grade it.  Escaping ``<`` keeps the
    text readable (it shows as typed) and leaves the markdown itself (emphasis, lists, maths) working.
    """
    return text.replace("&", "&amp;").replace("<", "&lt;")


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
                     wait: bool = False, limits: dict | None = None, progress=None) -> GradeReport:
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

    Returns
    -------
    GradeReport
    """
    from nbgrader.api import Gradebook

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
        tasks = []
        for student in students:
            folder = submissions / student / assignment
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
            tasks.append({"student": student, "assignment": assignment, "submission": str(folder),
                          "notebooks": notebooks, "seed": seed, "digest": digest, "limits": limits or {},
                          "hidden": [str(submissions), str(out), str(source_root)]})

        gradebook = None

        def commit(res: dict) -> None:
            nonlocal gradebook
            if gradebook is None:  # one connection for the run; still one transaction per submission
                gradebook = Gradebook(db)
            _commit(res, assignment, out, db, seed, ledger_dir, submissions, gb=gradebook)
            report.graded.append(res["student"])
            if progress:
                got = sum(float(r["score"] or 0) for r in res["rows"] if r["status"] != "manual")
                top = sum(float(r["max_score"]) for r in res["rows"] if r["status"] != "manual")
                progress(len(report.graded) + len(report.resumed), len(students), res["student"],
                         f"{got:g}/{top:g}")

        try:
            _run_pool(tasks, workers or os.cpu_count() or 1, commit, assignment, notebooks,
                      keep_from_workers=(lock.fh.fileno(),))
        finally:
            if gradebook is not None:
                gradebook.close()

        report.rows = [r for r in ledger_rows(out) if r["assignment"] == assignment]
        _write_csv(out / "grades.csv", ledger_rows(out))
        if feedback and report.graded:
            _feedback(out, assignment, report.graded, db, workers or os.cpu_count() or 1)
        with Gradebook(db):
            pass  # the gradebook opens cleanly after the run
    finally:
        lock.release()
    report.seconds = time.monotonic() - t0
    return report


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


def _worker(task: dict, conn, parent: int, close_fds) -> None:
    """Body of a worker process: grade one submission and send the result (or the error) back."""
    _die_with_parent(parent)
    for fd in close_fds:  # the grader's lock belongs to the grader alone
        try:
            os.close(fd)
        except OSError:
            pass
    try:
        message = ("ok", grade_submission(task))
    except Exception as exc:  # noqa: BLE001 - reported to the main process, which records it
        message = ("error", f"{type(exc).__name__}: {str(exc)[:300]}")
    conn.send(message)
    conn.close()


def _run_pool(tasks, workers, commit, assignment, notebooks, *, keep_from_workers=()) -> None:
    """Grade ``tasks`` in forked worker processes, ``workers`` at a time, one process per submission.

    A worker that dies (killed, out of memory, or stuck past :func:`_task_deadline`) gets its
    submission retried once in a fresh process; a second death marks it ``crashed``.  A worker that
    raises marks its submission ``error`` (and the ledger lets the next run grade it again).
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
    queue, deaths, running = deque(tasks), {}, {}
    me = os.getpid()

    def finish(conn, task, message) -> None:
        kind, payload = message
        if kind == "ok":
            commit(payload)
        elif kind == "error":
            commit(_failed(task, notebooks, "error", f"the grader failed on this submission ({payload}); "
                                                     "it will be graded again on the next run", retry=True))
        else:
            student = task["student"]
            deaths[student] = deaths.get(student, 0) + 1
            if deaths[student] < 2:
                queue.append(task)
            else:
                commit(_crashed(task, notebooks, payload))

    try:
        while queue or running:
            while queue and len(running) < max(1, workers):
                task = queue.popleft()
                recv, send = ctx.Pipe(duplex=False)
                proc = ctx.Process(target=_worker, args=(task, send, me, keep_from_workers),
                                   name=f"grade-{task['student']}")
                proc.start()
                send.close()
                running[recv] = (proc, task, time.monotonic() + _task_deadline(task))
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
                finish(conn, task, message)
            now = time.monotonic()
            for conn, (proc, task, deadline) in list(running.items()):
                if now > deadline:
                    running.pop(conn)
                    proc.kill()
                    proc.join()
                    conn.close()
                    finish(conn, task, ("died", "the grading worker got stuck twice on this submission"))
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


def _commit(res: dict, assignment: str, out: Path, db: str, seed: int, ledger_dir: Path,
            submissions: Path, gb=None) -> None:
    from nbgrader.api import Gradebook

    student = res["student"]
    src = submissions / student / assignment
    dest = out / "submitted" / student / assignment
    if dest.exists():
        shutil.rmtree(dest)
    dest.mkdir(parents=True)
    # regular notebooks of the student's own folder only (not through a symlink to someone else's)
    for p in src.glob("*.ipynb") if src.resolve() == src.absolute() else ():
        if p.is_file() and not p.is_symlink() and p.stat().st_size <= MAX_NOTEBOOK_BYTES:
            shutil.copy(p, dest / p.name)
    for nb_name, text in res["autograded"].items():
        _atomic_write(out / "autograded" / student / assignment / f"{nb_name}.ipynb", text)
    with warnings.catch_warnings(), (nullcontext(gb) if gb is not None else Gradebook(db)) as gb:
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


def _write_csv(path: Path, rows: list[dict]) -> None:
    tmp = path.with_name(".grades.csv.tmp")
    with open(tmp, "w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, fieldnames=CSV_COLUMNS)
        writer.writeheader()
        writer.writerows(rows)
    os.replace(tmp, path)


def _feedback_one(args) -> tuple[str, bool, str]:
    out, assignment, student, db = args
    result = api(Path(out), db).generate_feedback(assignment, student, force=True)
    return student, bool(result.get("success")), result.get("error", "") or ""


def _feedback(out: Path, assignment: str, students: list[str], db: str, workers: int) -> None:
    jobs = [(str(out), assignment, s, db) for s in students]
    with ProcessPoolExecutor(max_workers=max(1, min(workers, len(jobs)))) as pool:
        for student, ok, error in pool.map(_feedback_one, jobs):
            if not ok:
                print(f"warning: feedback for {student} failed: {error.strip()[-300:]}", file=sys.stderr)

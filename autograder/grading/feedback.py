"""Feedback pages for the graded students: nbgrader's generate_feedback, each in a process with a deadline."""

from __future__ import annotations

import os
import shutil
import sys
import time
from collections import deque
from pathlib import Path

from ..safe_text import clean_line, printable_name
from .pool import die_with_parent

__all__ = ["FEEDBACK_SECONDS", "feedback_one", "write_feedback"]


def feedback_one(args) -> tuple[str, bool, str]:
    """Run nbgrader's generate_feedback for one student (in a process of its own, see :func:`write_feedback`)."""
    from ..nbgrader_course import generate_feedback

    out, assignment, student, db = args
    result = generate_feedback(Path(out), assignment, student, db)
    return student, bool(result.get("success")), result.get("error", "") or ""


def _feedback_child(job: tuple, conn, parent: int) -> None:
    """Body of a feedback process: close the grader's lock, render, send ``(student, ok, error)`` back."""
    die_with_parent(parent)
    lock = str(Path(job[0]) / ".dyncourse" / "grader.lock")
    for fd in os.listdir("/proc/self/fd"):  # the lock (inherited through fork) belongs to the grader alone
        try:
            if os.readlink(f"/proc/self/fd/{fd}") == lock:
                os.close(int(fd))
        except OSError:
            pass
    try:
        message = feedback_one(job)
    except Exception as exc:  # noqa: BLE001 - reported to the grader, which goes on with the others
        message = (job[2], False, f"{type(exc).__name__}: {str(exc)[:300]}")
    conn.send(message)
    conn.close()


FEEDBACK_SECONDS = 120.0
"""Wall time one notebook's feedback may take before its process is stopped (normal: a few seconds)."""


def write_feedback(out: Path, assignment: str, students: list[str], db: str, workers: int, *,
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

    from ..nbgrader_course import warm_feedback

    out = Path(out)
    released = sorted((out / "release" / assignment).glob("*.ipynb"))
    n_notebooks = max(1, len(released))
    if students:
        warm_feedback(released)  # templates compiled and shared cells rendered once, for every forked page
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

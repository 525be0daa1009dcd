"""The worker pool: one forked, memory-limited process per submission, retried once when it dies."""

from __future__ import annotations

import os
import resource
import time
from collections import deque

import nbformat

from .. import registry
from ..checks import reference_values
from ..sandbox import Limits, zygote
from ..submission import released_layout
from .faults import fault_hook
from .one_submission import grade_submission, result_row
from .report import NOT_GRADED, InfrastructureError

__all__ = ["WORKER_MEMORY_BYTES", "crashed_result", "die_with_parent", "failed_result", "not_graded_result",
           "record_message", "run_pool", "warm_for_forks"]


WORKER_MEMORY_BYTES = 2 * 1024**3
"""Address-space limit (soft RLIMIT_AS) of a grading worker.  A worker grading a chapter's samples peaks at
about 0.5 GiB of address space and 0.2 GiB resident; past the limit it fails like a worker that died."""


_OOM_EXIT = 86  # exit status of a worker that ran out of memory (and could not report it)


def _task_deadline(task: dict) -> float:
    """Wall time after which a worker is deemed stuck: the sandbox's own worst case, plus judging."""
    lim = Limits(**task.get("limits", {}))
    per_notebook = (lim.max_reruns + 1) * (lim.boot_seconds + 10) + lim.total_seconds
    return len(task["notebooks"]) * per_notebook + 120


def die_with_parent(parent: int) -> None:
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
    die_with_parent(parent)
    for fd in close_fds:  # the grader's lock belongs to the grader alone
        try:
            os.close(fd)
        except OSError:
            pass
    _limit_memory(WORKER_MEMORY_BYTES)
    try:
        overrides = fault_hook(task["student"], WORKER_MEMORY_BYTES)  # the robustness tests' faults, if any
        if overrides:
            task = {**task, "limits": {**task.get("limits", {}), **overrides}}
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


def warm_for_forks(assignment: str, seed: int) -> None:
    """Compute what every forked grading process would otherwise compute again: the reference values of
    ``assignment``'s exercises for ``seed``, and the feedback figure's modules (run before forking)."""
    for ex in registry.by_assignment(assignment):
        try:
            reference_values(ex, ex.make_cases(seed), seed)
        except Exception:  # noqa: BLE001 - the graded submissions meet (and report) the same failure
            pass
    try:
        import matplotlib.backends.backend_agg  # noqa: F401
        import matplotlib.figure  # noqa: F401
    except ImportError:
        pass


def run_pool(tasks, workers, commit, assignment, notebooks, *, keep_from_workers=()) -> None:
    """Grade ``tasks`` in forked worker processes, ``workers`` at a time, one process per submission.

    A worker that dies (killed, out of its memory, or stuck past :func:`_task_deadline`) gets its
    submission retried once in a fresh process; a second death marks it ``crashed``.  A worker that
    raises marks its submission ``error`` (and the ledger lets the next run grade it again).  A
    failure of the machinery (the sandbox did not start, no worker could be started) is retried
    once too, then recorded as :data:`NOT_GRADED`, and the next run grades it.
    ``commit(result, task)`` records each submission.
    """
    if not tasks:
        return
    warm_for_forks(assignment, tasks[0]["seed"])
    # One pre-loaded sandbox zygote for the run, started before the workers fork, so that they all use it.
    with zygote.for_run(Limits(**tasks[0].get("limits", {}))):
        _run_workers(tasks, workers, commit, notebooks, keep_from_workers)


def _run_workers(tasks, workers, commit, notebooks, keep_from_workers) -> None:
    import multiprocessing
    from multiprocessing.connection import wait

    ctx = multiprocessing.get_context("fork")
    queue, deaths, infra, running = deque(tasks), {}, {}, {}
    me = os.getpid()

    def finish(task, message) -> None:
        if record_message(task, message, commit, notebooks, {"died": deaths, "infra": infra}):
            queue.append(task)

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


def record_message(task: dict, message, commit, notebooks, tries: dict) -> bool:
    """Record a worker's ``(kind, payload)`` for ``task`` by the pool's rules; True when it is to be tried again.

    ``ok`` is committed; ``error`` is committed as an error to grade again next run; ``infra`` (the
    machinery failed) and a worker's death (``died``, ``oom``) are tried once more, then committed as
    ``not graded`` and ``crashed``.  ``tries`` counts the attempts per kind (``"died"``, ``"infra"``).
    """
    kind, payload = message
    student = task["student"]
    if kind == "ok":
        commit(payload, task)
    elif kind == "error":
        commit(failed_result(task, notebooks, "error", f"the grader failed on this submission ({payload}); "
                                                 "it will be graded again on the next run", retry=True), task)
    else:
        counts = tries["infra" if kind == "infra" else "died"]
        counts[student] = counts.get(student, 0) + 1
        if counts[student] < 2:
            return True
        result = not_graded_result if kind == "infra" else crashed_result
        commit(result(task, notebooks, payload), task)
    return False


def failed_result(task: dict, notebooks, status: str, message: str, *, retry: bool = False) -> dict:
    """Zero rows with ``status`` and ``message`` for every graded cell of the task's notebooks."""
    rows, grades = [], {}
    exercises = {ex.grade_id: ex for ex in registry.by_assignment(task["assignment"])}
    for nb_name, path in notebooks.items():
        for gid, cell in released_layout(nbformat.read(path, as_version=4)).items():
            ex = exercises.get(gid)
            rows.append(result_row(task, nb_name, ex.id if ex else gid, 0.0, cell.points, status, message))
            grades[f"{nb_name}/{gid}"] = [0.0, False]
    return {"student": task["student"], "rows": rows, "grades": grades, "autograded": {}, "notes": [],
            "digest": task["digest"], "retry": retry}


def crashed_result(task: dict, notebooks, message: str = "the grading worker died twice on this submission") -> dict:
    return failed_result(task, notebooks, "crashed", message)


def not_graded_result(task: dict, notebooks, why: str) -> dict:
    """Rows of a submission the grading machinery failed on: no score, and graded again on the next run.

    In the gradebook its cells get no automatic score and are flagged for a person (formgrader lists
    them as needing grading) until a run grades them.
    """
    res = failed_result(task, notebooks, NOT_GRADED, f"not graded: {why}; the next `dyncourse grade` grades it",
                  retry=True)
    for row in res["rows"]:
        row["score"] = ""
    res["grades"] = {key: [None, True] for key in res["grades"]}
    return res

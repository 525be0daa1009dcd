"""Grading on a Dask cluster: the same sealed grading of each submission, on the workers of a Dask scheduler.

:func:`run_dask_pool` keeps the contract of :func:`autograder.grading.pool.run_pool`: each submission is
graded in a fresh process forked for it (on a Dask worker, by :func:`grade_on_worker`), with the same
memory limit and deadline, and comes back as the same ``(kind, payload)`` message; the instructor's
process alone calls ``commit(result, task)``, so only it writes the ledger, the gradebook and
``grades.csv``.  A grading process that dies is retried once, then ``crashed``; a failure of the
machinery is retried once, then ``not graded`` (graded on the next run).

A Dask worker lost while grading (its node preempted, the process killed) is the scheduler's to deal
with: it reruns the worker's tasks elsewhere, up to ``distributed.scheduler.allowed-failures`` times.
A task it gives up on (``KilledWorker``) is a failure of the machinery, never the student's result.

Tasks name their files by path: the workers must see the submissions, the output course (its
``release/`` and ``source/``) and the course root at the same paths as the instructor's machine, as on
a cluster with a shared filesystem.  The paths are kept rather than the contents shipped because the
submission checks (symbolic links, sizes, missing notebooks) and the sandbox's covers act on those very
paths, exactly as in a local run; a copy would have to recreate each of them.  Workers also need the
instructor's software (the same environment) and sandbox isolation (root, or unprivileged user
namespaces); :func:`run_dask_pool` checks every connected worker before it submits anything.
"""

from __future__ import annotations

import os
import re
import signal
import socket
import time
import uuid
import warnings
from pathlib import Path

from .pool import (
    _OOM_EXIT,
    WORKER_MEMORY_BYTES,
    _task_deadline,
    _worker,
    record_message,
)

__all__ = ["ClusterUnavailable", "grade_on_worker", "run_dask_pool"]


FORWARDED_ENV = ("DYNCOURSE_STUDENT_PYTHON", "DYNCOURSE_SANDBOX_ZYGOTE", "DYNCOURSE_FAULT")
"""Variables of the instructor's environment that the grading processes on the workers are given
(the student interpreter of ``--student-python``, the zygote switch, the robustness tests' faults)."""

CONNECT_SECONDS = 60


class ClusterUnavailable(RuntimeError):
    """The Dask cluster cannot grade: its scheduler is unreachable, or a worker lacks the course's files."""


def run_dask_pool(tasks, scheduler: str, commit, assignment, notebooks) -> None:
    """Grade ``tasks`` on the Dask cluster of ``scheduler``, one forked process per submission on a worker.

    Parameters
    ----------
    tasks : list of dict
        The tasks of :func:`autograder.grading.run.grade_assignment` (plain data, files by path).
    scheduler : str
        The scheduler's address (``tcp://host:8786``), or the path of a scheduler file
        (``dask scheduler --scheduler-file``).
    commit : callable
        ``commit(result, task)``, called in this process for each submission as it completes.
    assignment : str
    notebooks : dict
        Released notebook name -> path (for the rows of a submission that could not be graded).

    Raises
    ------
    ClusterUnavailable
        The scheduler cannot be reached, or a worker does not see the course's files or cannot run
        the grader; nothing is graded.
    autograder.sandbox.SandboxUnavailable
        A worker has no sandbox isolation and the run does not allow grading unsealed.
    """
    if not tasks:
        return
    from distributed import as_completed

    client = _connect(scheduler)
    try:
        _check_workers(client, tasks[0])
        env = {name: os.environ[name] for name in FORWARDED_ENV if name in os.environ}
        running: dict[str, tuple[object, dict]] = {}  # future key -> (future, task)
        deaths: dict[str, int] = {}
        infra: dict[str, int] = {}

        def submit(task: dict):
            key = f"dyncourse-grade-{re.sub(r'[^A-Za-z0-9_.-]', '_', task['student_id'])[:60]}-{uuid.uuid4().hex}"
            future = client.submit(grade_on_worker, task, env, key=key, pure=False, retries=0)
            running[future.key] = (future, task)
            return future

        def finish(task: dict, message) -> bool:
            """Record ``message`` (pool.py's rules); ``True`` when the submission is to be tried again."""
            return record_message(task, message, commit, notebooks, {"died": deaths, "infra": infra})

        pending = as_completed([submit(task) for task in tasks], loop=client.loop)
        try:
            for future in pending:
                entry = running.pop(future.key, None)
                if entry is None:  # already recorded: a result is committed once, whatever Dask reports
                    continue
                task = entry[1]
                message = _message(future)
                future.release()
                if finish(task, message):
                    pending.add(submit(task))
        finally:
            if running:  # interrupted: what is still out is dropped (the next run grades it, by the ledger)
                try:
                    client.cancel([future for future, _ in running.values()])
                except Exception:  # noqa: BLE001 - the scheduler may be gone already
                    pass
    finally:
        client.close()


def _connect(scheduler: str):
    from distributed import Client

    try:
        if Path(scheduler).is_file():
            return Client(scheduler_file=scheduler, timeout=CONNECT_SECONDS, set_as_default=False)
        return Client(scheduler, timeout=CONNECT_SECONDS, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise ClusterUnavailable(f"the Dask scheduler at {scheduler} cannot be reached "
                                 f"({type(exc).__name__}: {str(exc)[:200]})") from exc


def _message(future) -> tuple[str, object]:
    """The ``(kind, payload)`` of a finished Dask task; the cluster's own failures are the machinery's."""
    from distributed import KilledWorker

    if future.status == "cancelled":
        return "infra", "the Dask scheduler dropped this submission's task"
    try:
        kind, payload = future.result()
    except KilledWorker:
        return "infra", "the Dask workers grading this submission were lost, as many times as the scheduler allows"
    except Exception as exc:  # noqa: BLE001 - the task did not run (the grader could not be loaded there, ...)
        return "infra", f"a Dask worker could not run the grader ({type(exc).__name__}: {str(exc)[:200]})"
    return kind, payload


def _check_workers(client, task: dict) -> None:
    """Refuse a cluster on which a connected worker cannot grade ``task`` (workers that join later are
    checked by each task, see :func:`grade_on_worker`)."""
    from ..sandbox import SandboxUnavailable

    allow_unsealed = bool(task.get("limits", {}).get("allow_unsealed"))
    answers = client.run(_worker_fitness, task, on_error="return")
    problems, unsealed = [], []
    for address, answer in sorted(answers.items()):
        if isinstance(answer, BaseException):
            problems.append(f"{address}: the grader cannot run there ({type(answer).__name__}: {str(answer)[:160]}); "
                            "workers need the instructor's environment")
        elif answer["missing"]:
            problems.append(f"{address} ({answer['host']}) does not see {answer['missing']}")
        elif answer["isolation"] == "none" and not allow_unsealed:
            unsealed.append(f"{address} ({answer['host']})")
    if problems:
        raise ClusterUnavailable("some Dask workers cannot grade: " + "; ".join(problems)
                                 + ". Workers need the course, output and submission folders at the same paths "
                                   "(a shared filesystem) and the instructor's environment")
    if unsealed:
        raise SandboxUnavailable(f"no sandbox isolation on the Dask worker(s) {', '.join(unsealed)} (not root, and "
                                 "unprivileged user namespaces do not work): refusing to run student code unsealed; "
                                 "pass --allow-unsealed to grade anyway")


def _worker_fitness(task: dict) -> dict:
    """What a worker lacks to grade ``task`` (runs on each worker, by ``client.run``)."""
    from ..sandbox import isolation_level

    return {"host": socket.gethostname(), "missing": _missing_path(task), "isolation": isolation_level()}


def _missing_path(task: dict) -> str | None:
    """The first of the task's folders or files this machine does not see, if any."""
    wanted = [*task["notebooks"].values(), str(Path(task["submission"]).parents[1])]  # the release, the submissions
    for path in wanted:
        if not os.path.exists(path):
            return str(path)
    return None


_WARM: set[tuple[str, int]] = set()


def _warm(assignment: str, seed: int) -> None:
    """:func:`~autograder.grading.pool.warm_for_forks` once per assignment and seed in this worker."""
    if (assignment, seed) in _WARM:
        return
    from .pool import warm_for_forks

    warm_for_forks(assignment, seed)
    _WARM.add((assignment, seed))


def _warm_zygote(task: dict, env: dict) -> None:
    """Start (or find) this worker's sandbox zygote before forking, so every grading process forked here uses it."""
    from ..sandbox import Limits, SandboxUnavailable, interpreter, zygote
    from ..sandbox.isolation import require_isolation

    if env.get(zygote.ZYGOTE_VAR, os.environ.get(zygote.ZYGOTE_VAR, "1")).strip() == "0":
        return
    try:
        python = env.get("DYNCOURSE_STUDENT_PYTHON") or os.environ.get("DYNCOURSE_STUDENT_PYTHON")
        zygote.shared(interpreter(python), require_isolation(Limits(**task.get("limits", {}))))
    except (SandboxUnavailable, OSError):
        pass  # the forked process meets (and reports) the same failure, or runs a fresh interpreter


def grade_on_worker(task: dict, env: dict | None = None) -> tuple[str, object]:
    """Grade one submission on this Dask worker, in a process forked for it; the message of pool.py's workers.

    Parameters
    ----------
    task : dict
        One task of :func:`autograder.grading.run.grade_assignment`.
    env : dict, optional
        Environment variables set in the forked process (:data:`FORWARDED_ENV` of the instructor's).

    Returns
    -------
    tuple
        ``("ok", result)`` with :func:`~autograder.grading.one_submission.grade_submission`'s plain data,
        or ``("error" | "infra" | "died" | "oom", message)``.
    """
    missing = _missing_path(task)
    if missing:
        return "infra", (f"the Dask worker on {socket.gethostname()} does not see {missing}; workers need the "
                         "course and submission folders at the same paths (a shared filesystem)")
    _warm(task["assignment"], task["seed"])
    _warm_zygote(task, env or {})
    from multiprocessing import Pipe
    from multiprocessing.connection import wait

    recv, send = Pipe(duplex=False)
    parent = os.getpid()
    try:
        with warnings.catch_warnings():  # Python 3.12+ warns of forking a threaded process: the child only grades
            warnings.simplefilter("ignore", DeprecationWarning)
            pid = os.fork()  # not multiprocessing.Process: Dask's worker processes are daemons, barred from children
    except OSError as exc:
        recv.close()
        send.close()
        return "infra", f"no grading process could be started ({type(exc).__name__}: {str(exc)[:200]})"
    if pid == 0:  # the child: grade, report through the pipe, and leave without running the worker's exit code
        code = 1
        try:
            recv.close()
            for sig in (signal.SIGTERM, signal.SIGINT):  # the Dask worker's handlers are not the child's
                signal.signal(sig, signal.SIG_DFL)
            os.environ.update(env or {})
            _worker(task, send, parent, ())
            code = 0
        finally:
            os._exit(code)
    send.close()
    deadline = time.monotonic() + _task_deadline(task)
    message, kill = None, True
    try:
        while message is None:
            if wait([recv], timeout=1.0):
                kill = False
                try:
                    message = recv.recv()
                except (EOFError, OSError):
                    message = ("died", "the grading worker died twice on this submission")
                except Exception as exc:  # noqa: BLE001 - an unreadable result is a grader error
                    message = ("error", f"unreadable result: {type(exc).__name__}")
            elif time.monotonic() > deadline:
                message = ("died", "the grading worker got stuck twice on this submission")
            elif not _still_wanted():  # the run was interrupted: the instructor no longer waits for it
                message = ("infra", "the grading run was interrupted")
    finally:
        recv.close()
        code = _reap(pid, kill=kill)
    if message[0] == "died" and code == _OOM_EXIT:
        message = ("oom", f"the grading worker ran out of its {WORKER_MEMORY_BYTES / 1024**3:g} GiB of memory "
                          "twice on this submission")
    return message


def _reap(pid: int, *, kill: bool) -> int | None:
    """Wait for the forked process (killing it if asked, or if it lingers 30 s after its report); its exit code."""
    if not kill:
        stop = time.monotonic() + 30
        while time.monotonic() < stop:
            done, status = os.waitpid(pid, os.WNOHANG)
            if done:
                return os.waitstatus_to_exitcode(status)
            time.sleep(0.02)
    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    _, status = os.waitpid(pid, 0)
    return os.waitstatus_to_exitcode(status)


def _still_wanted() -> bool:
    """Whether the scheduler still wants this task (``False`` once the client cancelled it)."""
    try:
        from distributed import get_worker

        worker = get_worker()
        state = worker.state.tasks.get(worker.get_current_task())
        return state is None or state.state not in ("cancelled", "released", "forgotten")
    except Exception:  # noqa: BLE001 - not on a worker, or another version's internals: grade on
        return True

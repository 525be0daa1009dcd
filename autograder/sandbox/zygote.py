"""The zygote: an interpreter with the course's libraries loaded once, forking one sealed child per run.

Starting Python and importing numpy, scipy, matplotlib, python-control and the student runtime costs
more than a second, and a fresh interpreter per run paid it for every submission.  The zygote pays it
once per grader (``child.py --zygote``, see :func:`autograder.sandbox.child.serve`).  For each run the
grader connects to it over a Unix socket in a folder only the grader can reach (graded code never sees
it: it is under the covered ``/tmp`` and not exposed), and hands over the report pipe and the stderr
file with the job.  The zygote forks; the fork reads the job, makes the run's own mount, network, PID,
IPC and UTS namespaces, and forks the sealed child, which seals itself exactly as a fresh interpreter
does (covers, private scratch, limits, its own user id, no capabilities, the seccomp filter).  The
zygote never runs student code, so no module attribute, file, environment variable or cache a student
sets can reach the next one: each child starts from the zygote's untouched state, and its writable
scratch is its own.  ``DYNCOURSE_SANDBOX_ZYGOTE=0`` turns the zygote off (every run then starts a
fresh interpreter); so does any failure to start or reach it, for that run.
"""

from __future__ import annotations

import atexit
import json
import os
import selectors
import shutil
import socket
import subprocess
import tempfile
import threading
import time
from contextlib import contextmanager
from pathlib import Path

from .interpreter import Interpreter
from .isolation import _USERNS_UNSHARE
from .process import process_start, sandbox_env, stage_runtime

__all__ = ["PRELOAD", "ZYGOTE_VAR", "Zygote", "ZygoteRun", "ZygoteUnavailable", "discard", "for_run", "shared", "warm"]


ZYGOTE_VAR = "DYNCOURSE_SANDBOX_ZYGOTE"
"""Environment variable: ``0`` starts every sealed run in a fresh interpreter instead of the zygote."""

PRELOAD = ("numpy", "numpy.random", "scipy.integrate", "scipy.optimize", "scipy.signal", "scipy.special",
           "scipy.spatial.transform", "matplotlib", "matplotlib.pyplot", "control", "sympy", "dyncourse",
           "dyncourse.diagrams", "dyncourse.widgets")
"""What the zygote imports before any run: what the course's notebooks import (those the environment has)."""


class ZygoteUnavailable(RuntimeError):
    """The zygote could not be started or reached; the run starts a fresh interpreter instead."""


class Zygote:
    """A running zygote for one interpreter and one isolation mode, owned by the process that started it."""

    def __init__(self, interp: Interpreter, mode: str | None, boot_seconds: float = 60.0):
        self.interp, self.mode = interp, mode
        self.owner = os.getpid()
        self.folder = Path(tempfile.mkdtemp(prefix="dyncourse-zyg-"))
        (self.folder / "owner").write_text(f"{self.owner} {process_start(self.owner)}")
        self.proc = None
        try:
            self.lib = stage_runtime(self.folder / "run")  # exposed, read-only, to every sandbox
            self.control = _control_folder(self.folder)  # never exposed: out of graded code's reach
            self.address = str(self.control / "zygote.sock")
            listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            try:
                listener.bind(self.address)
                listener.listen(64)
                self._spawn(listener, boot_seconds)
            finally:
                listener.close()  # the zygote holds it now; forked graders must not
        except BaseException:
            self.stop()
            raise
        self.pid = self.proc.pid
        self.started = process_start(self.pid)
        atexit.register(self.stop)

    def _spawn(self, listener: socket.socket, boot_seconds: float) -> None:
        home = self.folder / "home"
        home.mkdir()
        cmd = [self.interp.executable, "-I", "-S", str(self.folder / "run" / "child.py"), "--zygote"]
        if self.mode == "user-namespaces":
            cmd = [*_USERNS_UNSHARE[:3], *cmd]  # root of its own user namespace, to make each run's namespaces
        self._stderr = tempfile.TemporaryFile()
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self._stderr,
                                     cwd=home, env=sandbox_env(home), pass_fds=(listener.fileno(),),
                                     start_new_session=True)
        config = {"path": [str(self.lib), *self.interp.site], "preload": list(PRELOAD),
                  "listen_fd": listener.fileno()}
        self.proc.stdin.write((json.dumps(config) + "\n").encode())
        self.proc.stdin.flush()
        sel = selectors.DefaultSelector()
        sel.register(self.proc.stdout, selectors.EVENT_READ)
        try:
            ready = sel.select(timeout=boot_seconds)
        finally:
            sel.close()
        line = self.proc.stdout.readline() if ready else b""
        try:
            self.loaded = json.loads(line)["ready"]
        except (ValueError, KeyError, TypeError):
            self._stderr.seek(0)
            tail = self._stderr.read()[-300:].decode(errors="replace").strip()
            raise ZygoteUnavailable(f"the sandbox zygote did not start: {tail or 'no answer'}") from None

    def alive(self) -> bool:
        """Whether the zygote still runs (asked of the kernel, so forked graders can ask too)."""
        if self.proc is None:
            return False
        if os.getpid() == self.owner:
            return self.proc.poll() is None
        return process_start(self.pid) == self.started

    def run(self, job: dict, report_fd: int, stderr_fd: int, timeout: float = 60.0) -> ZygoteRun:
        """Start one sealed run of ``job``; reports go to ``report_fd``, the child's stderr to ``stderr_fd``."""
        data = json.dumps(job).encode()
        conn = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        try:
            conn.settimeout(timeout)
            conn.connect(self.address)
            socket.send_fds(conn, [f"{len(data)}\n".encode()], [report_fd, stderr_fd])
            conn.sendall(data)
            answer = b""
            while not answer.endswith(b"\n") and len(answer) < 1024:
                chunk = conn.recv(1024)
                if not chunk:
                    break
                answer += chunk
        except OSError as exc:
            conn.close()
            raise ZygoteUnavailable(f"the sandbox zygote could not be reached ({exc})") from None
        word, _, rest = answer.decode(errors="replace").strip().partition(" ")
        if word != "started" or not rest.isdigit():
            conn.close()
            raise ZygoteUnavailable(f"the sandbox zygote did not start the run ({answer[:200]!r})")
        conn.settimeout(None)
        return ZygoteRun(conn, int(rest))

    def stop(self) -> None:
        """End the zygote (running sandboxes end with their connections) and remove its folder."""
        if os.getpid() != getattr(self, "owner", None):
            return
        proc, self.proc = self.proc, None
        if proc is not None:
            try:
                proc.stdin.close()
            except OSError:
                pass
            proc.kill()
            proc.wait()
            proc.stdout.close()
        if getattr(self, "_stderr", None) is not None:
            self._stderr.close()
        control = getattr(self, "control", None)
        if control is not None and self.folder not in control.parents:
            shutil.rmtree(control, ignore_errors=True)
        shutil.rmtree(self.folder, ignore_errors=True)


_MAX_SOCKET_PATH = 100  # bytes: the kernel takes at most 107 for a Unix socket's path


def _control_folder(folder: Path) -> Path:
    """The folder (mode 0700) for the zygote's socket: inside ``folder``, or in ``/tmp`` when that path is too long.

    A long ``$TMPDIR`` (pytest's, a grader's private one) would make the socket's path longer than a
    Unix socket may have.  Outside ``folder`` it is named in ``folder/control``, so that a sweep of a
    dead grader's folder finds it.
    """
    control = folder / "control"
    if len(str(control / "zygote.sock").encode()) <= _MAX_SOCKET_PATH:
        control.mkdir(mode=0o700)
        return control
    short = Path(tempfile.mkdtemp(prefix="dyncourse-zyc-", dir="/tmp"))
    (folder / "control-elsewhere").write_text(str(short))
    return short


class ZygoteRun:
    """One run started by the zygote: its connection (the run's lifeline) and the watcher's process id."""

    def __init__(self, conn: socket.socket, pid: int):
        self.conn, self.pid = conn, pid

    def end(self, timeout: float = 10.0) -> None:
        """Kill the run and wait until every process of its sandbox is gone (the watcher hangs up last)."""
        try:
            self.conn.shutdown(socket.SHUT_WR)
        except OSError:
            pass
        deadline = time.monotonic() + timeout
        try:
            while (left := deadline - time.monotonic()) > 0:
                self.conn.settimeout(left)
                if not self.conn.recv(1024):
                    break
        except OSError:
            pass
        self.conn.close()


_SHARED: dict[tuple[str, str | None], Zygote] = {}
_FAILED: set[tuple[str, str | None, int]] = set()
_LOCK = threading.Lock()


def _new_lock() -> None:
    global _LOCK
    _LOCK = threading.Lock()  # a fork taken while another thread held it gets one of its own


os.register_at_fork(after_in_child=_new_lock)  # (interpreter, mode, process) that could not start one


def shared(interp: Interpreter, mode: str | None) -> Zygote | None:
    """The zygote of this process (or the grader it was forked from) for ``interp`` and ``mode``, started if need be.

    Returns None when the zygote is turned off (:data:`ZYGOTE_VAR`) or cannot start: runs then start
    a fresh interpreter each.
    """
    if os.environ.get(ZYGOTE_VAR, "1").strip() == "0":
        return None
    with _LOCK:  # the threads of a Dask worker share one
        return _shared(interp, mode)


def _shared(interp: Interpreter, mode: str | None) -> Zygote | None:
    key = (interp.executable, mode)
    zygote = _SHARED.get(key)
    if zygote is not None and zygote.alive():
        return zygote
    if zygote is not None:
        _SHARED.pop(key)
        zygote.stop()
    if (*key, os.getpid()) in _FAILED:
        return None
    try:
        zygote = Zygote(interp, mode)
    except (ZygoteUnavailable, OSError):
        _FAILED.add((*key, os.getpid()))
        return None
    _SHARED[key] = zygote
    return zygote


def discard(zygote: Zygote) -> None:
    """Forget a zygote that failed a run (the next run starts a new one), and stop it if it is ours."""
    for key, known in list(_SHARED.items()):
        if known is zygote:
            _SHARED.pop(key)
    zygote.stop()


@contextmanager
def for_run(limits=None):
    """The shared zygote for a grading run's default interpreter, started before its workers fork (yields it or None).

    Forked grading workers then all use it, instead of each starting one (or an interpreter) of their
    own.  A zygote started here is stopped when the run ends, so a long-lived process that grades (a
    test, a notebook server) keeps no idle zygote; one that was already running is left running.
    """
    from .interpreter import interpreter
    from .isolation import SandboxUnavailable, require_isolation
    from .limits import Limits

    try:
        interp, mode = interpreter(None), require_isolation(limits or Limits())
    except SandboxUnavailable:
        yield None
        return
    had = _SHARED.get((interp.executable, mode))
    zygote = shared(interp, mode)
    try:
        yield zygote
    finally:
        if zygote is not None and zygote is not had and zygote.owner == os.getpid():
            discard(zygote)


def warm(limits=None) -> Zygote | None:
    """Start (or find) the shared zygote of the default interpreter and isolation; None where there is none."""
    from .interpreter import interpreter
    from .isolation import SandboxUnavailable, require_isolation
    from .limits import Limits

    try:
        return shared(interpreter(None), require_isolation(limits or Limits()))
    except SandboxUnavailable:
        return None

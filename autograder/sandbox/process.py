"""One sandbox process: started under its namespaces, fed its job, read under deadlines, then killed whole."""

from __future__ import annotations

import json
import os
import selectors
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import dyncourse

from .isolation import _USERNS_UNSHARE
from .limits import Limits
from .reports import MAX_CHANNEL, MAX_LINE, parse_report, report_cost

__all__ = ["SandboxProcess", "process_start", "sandbox_env", "stage_runtime", "sweep_stale_sandboxes"]


_CHILD = Path(__file__).with_name("child.py")
_RUNTIME_DIR = Path(dyncourse.__file__).resolve().parent


def stage_runtime(folder: Path) -> Path:
    """Copy the child program and the student runtime (the ``dyncourse`` package) into ``folder``; returns its ``lib``.

    Graded code sees what a student's own machine has: the runtime's tools and widgets, and the
    third-party packages of the environment.  The instructor side (``course``, ``autograder``) is not
    staged, and is hidden wherever it is installed.
    """
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copy(_CHILD, folder / "child.py")
    shutil.copytree(_RUNTIME_DIR, folder / "lib" / "dyncourse", ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    return folder / "lib"


def sandbox_env(home: Path) -> dict[str, str]:
    """The whole environment of a sandbox whose home (and temporary folder) is ``home``."""
    env = {
        "PATH": "/usr/bin:/bin",
        "HOME": str(home),
        "TMPDIR": str(home),
        "USER": "sandbox",
        "LOGNAME": "sandbox",
        "MPLBACKEND": "Agg",
        "OPENBLAS_NUM_THREADS": "1",
        "OMP_NUM_THREADS": "1",
        "MKL_NUM_THREADS": "1",
        "LANG": "C.UTF-8",
    }
    for key in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE"):
        if key in os.environ:
            env[key] = os.environ[key]
    return env


def _children(pid: int) -> list[int]:
    """Process ids whose parent is ``pid``."""
    found = []
    try:
        for task in os.listdir(f"/proc/{pid}/task"):
            with open(f"/proc/{pid}/task/{task}/children") as fh:
                found += [int(x) for x in fh.read().split()]
        return found
    except (OSError, ValueError):
        pass
    for entry in os.listdir("/proc"):  # kernels without /proc/<pid>/task/<tid>/children
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as fh:
                    fields = fh.read().rsplit(")", 1)[1].split()
                if int(fields[1]) == pid:
                    found.append(int(entry))
            except (OSError, IndexError, ValueError):
                continue
    return found


class SandboxProcess:
    """One subprocess attempt: start it, feed the job, collect report lines under deadlines."""

    def __init__(self, job: dict, workdir: Path, limits: Limits, mode: str | None, python: str = sys.executable,
                 zygote=None):
        self.limits = limits
        self.ready_at: float | None = None
        self.ended_at: float | None = None
        self.phase: tuple = ("boot", None)
        self.line_bytes = 0  # size of the last report line yielded
        self.run = None  # a run started by the zygote, when there is one
        self.started_at = time.monotonic()  # the boot deadline runs from here, whichever way the run starts
        read_fd, write_fd = os.pipe()
        home = workdir / "home"
        self.stderr = tempfile.TemporaryFile()
        if zygote is not None:
            try:
                job = dict(job, namespaces=mode is not None, env={"HOME": str(home), "TMPDIR": str(home)})
                self.run = zygote.run(job, write_fd, self.stderr.fileno())
            except BaseException:
                os.close(read_fd)
                self.stderr.close()
                raise
            finally:
                os.close(write_fd)
            self.fd = read_fd
            return
        job = dict(job, fd=write_fd)
        cmd = [python, "-I", "-S", str(workdir / "child.py")]
        if mode == "user-namespaces":
            cmd = [*_USERNS_UNSHARE, *cmd]
        elif mode == "namespaces":
            cmd = ["unshare", "--mount", "--net", "--pid", "--ipc", "--uts", "--fork", "--kill-child",
                   "--mount-proc", *cmd]
        if mode is not None:
            if shutil.which("setpriv", path="/usr/bin:/bin"):
                # If this process dies, unshare dies, which kills the sandbox (see child._seal).
                cmd = ["setpriv", "--pdeathsig", "KILL", *cmd]
        try:
            self.proc = subprocess.Popen(
                cmd,
                stdin=subprocess.PIPE,
                stdout=subprocess.DEVNULL,
                stderr=self.stderr,
                cwd=workdir,
                env=sandbox_env(home),
                pass_fds=(write_fd,),
                start_new_session=True,
            )
        except BaseException:
            os.close(read_fd)
            os.close(write_fd)
            self.stderr.close()
            raise
        os.close(write_fd)
        self.fd = read_fd
        data = json.dumps(job).encode()
        try:
            self.proc.stdin.write(data)
            self.proc.stdin.close()
        except BrokenPipeError:
            pass

    def kill(self) -> None:
        """End the attempt: kill the PID namespace as a whole, then whatever is left of the group."""
        if self.ended_at is None:
            self.ended_at = time.monotonic()
        if self.run is not None:
            self.run.end()  # the zygote's watcher kills the sandbox, and hangs up once all of it is gone
            return
        if self.proc.poll() is None:
            # unshare's child is the namespace's init: when it dies, the kernel kills every process
            # in the namespace (forks, setsid()'d daemons ...) and unshare reaps it, so no orphan or
            # zombie is left behind.
            for pid in _children(self.proc.pid):
                try:
                    os.kill(pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                pass
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        self.proc.wait()

    def close(self) -> None:
        for closer in (lambda: os.close(self.fd), self.stderr.close):
            try:
                closer()
            except OSError:
                pass

    def student_seconds(self) -> float:
        """Wall time the student's code had in this attempt (from the ready report to the end)."""
        if self.ready_at is None:
            return 0.0
        return max(0.0, (self.ended_at or time.monotonic()) - self.ready_at)

    def stderr_tail(self) -> str:
        self.stderr.seek(0, os.SEEK_END)
        size = self.stderr.tell()
        self.stderr.seek(max(0, size - 2000))
        return self.stderr.read().decode(errors="replace").strip()

    def events(self, budget: float):
        """Yield ``(kind, payload)``: report lines, or ``("timeout" | "budget" | "eof" | "flood", phase)``.

        ``budget`` is the wall time left for the student's code, counted from the ``ready`` report.
        A line that would cost too much to parse is not parsed: ``("refused", (phase, why))`` says so
        and the run goes on (a line longer than the limit is skipped to its end as it arrives).
        """
        sel = selectors.DefaultSelector()
        sel.register(self.fd, selectors.EVENT_READ)
        phase, phase_start = ("boot", None), self.started_at
        self.phase = phase
        buffer, scanned, received, skipping = bytearray(), 0, 0, False
        lim = self.limits
        try:
            while True:
                now = time.monotonic()
                per_phase = {"boot": lim.boot_seconds, "cell": lim.cell_seconds, "call": lim.call_seconds,
                             "idle": lim.cell_seconds}[phase[0]]
                deadline, kind = phase_start + per_phase, "timeout"
                if self.ready_at is not None and self.ready_at + budget < deadline:
                    deadline, kind = self.ready_at + budget, "budget"
                if now >= deadline:
                    self.ended_at = now
                    yield kind, phase
                    return
                if not sel.select(timeout=min(0.5, deadline - now)):
                    continue
                try:
                    chunk = os.read(self.fd, 1 << 16)
                except OSError:
                    chunk = b""
                if not chunk:
                    self.ended_at = time.monotonic()
                    yield "eof", phase
                    return
                received += len(chunk)
                if received > MAX_CHANNEL:
                    self.ended_at = time.monotonic()
                    yield "flood", phase
                    return
                if skipping:  # the rest of an overlong line: dropped as it arrives, never stored
                    nl = chunk.find(b"\n")
                    if nl < 0:
                        continue
                    chunk, skipping = chunk[nl + 1:], False
                buffer += chunk
                while True:  # split off complete lines; each byte is scanned once
                    nl = buffer.find(b"\n", scanned)
                    if nl < 0:
                        scanned = len(buffer)
                        break
                    line = bytes(buffer[:nl])
                    del buffer[: nl + 1]
                    scanned = 0
                    why = report_cost(line)
                    if why is not None:
                        if self.ready_at is not None:
                            yield "refused", (phase, why)
                        continue
                    msg = parse_report(line, cost_checked=True)
                    if msg is None:
                        continue  # garbage on the report channel is ignored, never trusted
                    self.line_bytes = len(line)
                    ev = msg["ev"]
                    if ev == "ready" and self.ready_at is None:
                        self.ready_at = time.monotonic()
                    if self.ready_at is None:
                        continue  # nothing counts before the child says it is ready
                    # the phase a report belongs to is the one before it (a result ends its call)
                    self.phase = phase
                    if ev == "cell_start":
                        # one report per statement; the cell's deadline runs from its first one
                        if not (phase[0] == "cell" and phase[1] == msg["i"]):
                            phase_start = time.monotonic()
                        j, line = msg.get("j"), msg.get("line")
                        phase = ("cell", msg["i"], j if type(j) is int else None,
                                 line if type(line) is int else None)
                    elif ev == "call_start":
                        phase, phase_start = ("call", msg["ex"]), time.monotonic()
                    elif ev in ("cell_end", "result", "ready"):
                        phase, phase_start = ("idle", None), time.monotonic()
                    yield "msg", msg
                if len(buffer) > MAX_LINE:
                    buffer.clear()
                    scanned, skipping = 0, True
                    if self.ready_at is not None:
                        yield "refused", (phase, f"a report line longer than {MAX_LINE // 1024**2} MiB")
        finally:
            sel.close()


def process_start(pid: int) -> str | None:
    """Start time of process ``pid`` (clock ticks since boot), or None when there is no such process."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[19]
    except (OSError, IndexError):
        return None


ORPHAN_SECONDS = 3600
"""A sandbox or zygote folder without a readable owner file is swept once it is this old."""


def _age(folder: Path) -> float:
    try:
        return time.time() - folder.lstat().st_mtime
    except OSError:
        return 0.0


def sweep_stale_sandboxes() -> None:
    """Remove sandbox and zygote folders of grader processes that were killed before they could clean up."""
    tmp = Path(tempfile.gettempdir())
    for folder in [*tmp.glob("dyncourse-sbx-*"), *tmp.glob("dyncourse-zyg-*")]:
        try:
            pid, start = (folder / "owner").read_text().split()
            alive = process_start(int(pid)) == start
        except (OSError, ValueError):
            # just being created (its owner file comes right after), or a removal that was cut short
            alive = _age(folder) < ORPHAN_SECONDS
        if not alive:
            _remove_elsewhere(folder / "control-elsewhere")
            shutil.rmtree(folder, ignore_errors=True)


def _remove_elsewhere(note: Path) -> None:
    """Remove the zygote's socket folder that ``note`` names (one it had to make in /tmp), if it is one."""
    try:
        where = Path(note.read_text().strip())
    except OSError:
        return
    if where.parent == Path("/tmp") and where.name.startswith("dyncourse-zyc-") and not where.is_symlink():
        shutil.rmtree(where, ignore_errors=True)

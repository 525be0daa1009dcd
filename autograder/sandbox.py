"""Sealed execution of student code: a fresh, limited subprocess that only returns data.

The grader never imports, calls or trusts student code.  :func:`run_sealed` starts
``autograder/sandbox_child.py`` in a throw-away working directory with

* a private mount, network and PID namespace (``unshare``, when run as root): the project's source
  tree (reference answers, source notebooks, the gradebook), ``/tmp`` (other students' sandboxes,
  the submissions, the output folder) and root's home are covered by empty read-only filesystems;
  only the virtual environment, the Python installation and the sandbox's own folder stay visible;
  there is no network interface and no other process to see;
* privileges dropped to ``nobody`` after sealing, so the covers cannot be lifted;
* limits on CPU time, address space, file size, processes and open files, plus wall-clock deadlines
  per cell, per exercise and in total, watched from here;
* only the *tools* of the ``course`` package (``simulate``, ``model``, ``validation``, ``plotting``)
  importable, from a staged copy: the chapter modules, ``autograder`` and ``widgets`` do not exist
  for graded code.

A cell or exercise that hangs or kills the interpreter is skipped and the rest is run again, so a
crash costs only the exercise it hit.
"""

from __future__ import annotations

import json
import os
import selectors
import shutil
import signal
import subprocess
import sys
import sysconfig
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import course

__all__ = ["Limits", "SandboxOutcome", "isolation_level", "run_sealed"]

PROJECT_ROOT = Path(__file__).resolve().parent.parent
_CHILD = Path(__file__).with_name("sandbox_child.py")
_COURSE_DIR = Path(course.__file__).resolve().parent
_NOBODY = 65534


@dataclass(frozen=True)
class Limits:
    """Resource limits of one sandbox run (seconds, bytes)."""

    boot_seconds: float = 60.0
    cell_seconds: float = 20.0
    call_seconds: float = 30.0
    total_seconds: float = 120.0
    cpu_seconds: int = 150
    memory_bytes: int = 3 * 1024**3
    file_bytes: int = 32 * 1024**2
    processes: int = 256
    open_files: int = 256
    max_reruns: int = 4


@dataclass
class SandboxOutcome:
    """What a sealed run produced: outputs per exercise and what went wrong where.

    Attributes
    ----------
    outputs : dict
        Exercise id -> list of per-case outputs (``{"ok": value tree}`` or ``{"error": text}``).
    missing : set
        Exercises whose function was not defined by the student's code.
    failures : dict
        Exercise id -> (status, message) for exercises that hung or crashed the interpreter.
    cell_errors : dict
        Cell index -> error text, for cells that raised.
    skipped_cells : dict
        Cell index -> why it was skipped (it hung or killed the interpreter).
    isolation : str
        ``"namespaces"`` or ``"rlimits-only"``.
    """

    outputs: dict[str, list] = field(default_factory=dict)
    missing: set[str] = field(default_factory=set)
    failures: dict[str, tuple[str, str]] = field(default_factory=dict)
    cell_errors: dict[int, str] = field(default_factory=dict)
    skipped_cells: dict[int, str] = field(default_factory=dict)
    isolation: str = "rlimits-only"
    boot_error: str | None = None


def isolation_level() -> str:
    """``"namespaces"`` when this process can seal sandboxes fully (root and ``unshare``)."""
    if sys.platform != "linux" or os.geteuid() != 0 or shutil.which("unshare") is None:
        return "rlimits-only"
    return "namespaces"


def _stage(workdir: Path) -> Path:
    """Copy the child program and the allowed ``course`` tool modules into the sandbox."""
    shutil.copy(_CHILD, workdir / "child.py")
    lib = workdir / "lib" / "course"
    lib.mkdir(parents=True)
    shutil.copy(_COURSE_DIR / "__init__.py", lib / "__init__.py")
    for name in course.TOOL_MODULES:
        src = _COURSE_DIR / f"{name}.py"
        if src.exists():
            shutil.copy(src, lib / f"{name}.py")
    return workdir / "lib"


def _hide_plan(workdir: Path, extra_hidden) -> list:
    venv = Path(sys.prefix).resolve()
    base = Path(sys.base_prefix).resolve()
    hidden = {PROJECT_ROOT, Path("/tmp"), Path("/var/tmp"), Path("/dev/shm"), Path("/root"), Path("/home")}
    hidden |= {Path(p).resolve() for p in extra_hidden}
    exposed = [venv, base, workdir]
    plan = []
    # Outer folders first so that an inner hidden folder is covered inside the outer cover.
    for h in sorted(hidden, key=lambda p: len(p.parts)):
        keep = [str(e) for e in exposed if e != h and h in e.parents]
        if any(e == h or e in h.parents for e in exposed):
            continue  # never cover the interpreter or the sandbox itself
        plan.append([str(h), keep])
    return plan


class _Run:
    """One subprocess attempt: start it, feed the job, collect report lines under deadlines."""

    def __init__(self, job: dict, workdir: Path, limits: Limits, sealed: bool):
        self.limits = limits
        read_fd, write_fd = os.pipe()
        job = dict(job, fd=write_fd)
        cmd = [sys.executable, "-I", "-S", str(workdir / "child.py")]
        if sealed:
            cmd = ["unshare", "--mount", "--net", "--pid", "--fork", "--kill-child", "--mount-proc", *cmd]
        env = {
            "PATH": "/usr/bin:/bin",
            "HOME": str(workdir),
            "MPLBACKEND": "Agg",
            "OPENBLAS_NUM_THREADS": "1",
            "OMP_NUM_THREADS": "1",
            "MKL_NUM_THREADS": "1",
            "LANG": "C.UTF-8",
        }
        for key in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE"):
            if key in os.environ:
                env[key] = os.environ[key]
        self.stderr = tempfile.TemporaryFile()
        self.proc = subprocess.Popen(
            cmd,
            stdin=subprocess.PIPE,
            stdout=subprocess.DEVNULL,
            stderr=self.stderr,
            cwd=workdir,
            env=env,
            pass_fds=(write_fd,),
            start_new_session=True,
        )
        os.close(write_fd)
        data = json.dumps(job).encode()
        try:
            self.proc.stdin.write(data)
            self.proc.stdin.close()
        except BrokenPipeError:
            pass
        self.reader = os.fdopen(read_fd, "rb", buffering=0)

    def kill(self) -> None:
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        self.proc.wait()

    def stderr_tail(self) -> str:
        self.stderr.seek(0, os.SEEK_END)
        size = self.stderr.tell()
        self.stderr.seek(max(0, size - 2000))
        return self.stderr.read().decode(errors="replace").strip()

    def events(self):
        """Yield ``(kind, payload)``: report lines, or ``("timeout", phase)`` / ``("eof", None)``."""
        sel = selectors.DefaultSelector()
        sel.register(self.reader, selectors.EVENT_READ)
        start = time.monotonic()
        phase, phase_start = ("boot", None), start
        buffer = b""
        lim = self.limits
        try:
            while True:
                now = time.monotonic()
                per_phase = {"boot": lim.boot_seconds, "cell": lim.cell_seconds, "call": lim.call_seconds,
                             "idle": lim.cell_seconds}[phase[0]]
                deadline = min(phase_start + per_phase, start + lim.total_seconds)
                if now >= deadline:
                    yield "timeout", phase
                    return
                if not sel.select(timeout=min(0.5, deadline - now)):
                    continue
                chunk = self.reader.read(65536)
                if not chunk:
                    yield "eof", phase
                    return
                buffer += chunk
                if len(buffer) > 256 * 1024**2:
                    yield "flood", phase
                    return
                *lines, buffer = buffer.split(b"\n")
                for line in lines:
                    try:
                        msg = json.loads(line)
                    except ValueError:
                        continue  # garbage on the report channel is ignored, never trusted
                    if not isinstance(msg, dict):
                        continue
                    ev = msg.get("ev")
                    if ev == "cell_start":
                        phase, phase_start = ("cell", msg.get("i")), time.monotonic()
                    elif ev == "call_start":
                        phase, phase_start = ("call", msg.get("ex")), time.monotonic()
                    elif ev in ("cell_end", "result", "ready"):
                        phase, phase_start = ("idle", None), time.monotonic()
                    yield "msg", msg
        finally:
            sel.close()


def run_sealed(cells: list[str], calls: list[dict], *, limits: Limits | None = None,
               hidden=(), sealed: bool | None = None) -> SandboxOutcome:
    """Run student ``cells`` in a sealed subprocess and collect the outputs of ``calls``.

    Parameters
    ----------
    cells : list of str
        The student's code cells, in notebook order.
    calls : list of dict
        ``{"exercise": id, "function": name, "cases": [{"kind": ..., "args": [...]}, ...]}``.
    limits : Limits, optional
    hidden : iterable of path-like
        Further folders to hide (the submissions and output folders, the gradebook's folder).
    sealed : bool, optional
        Force namespaces on or off (default: on where available).

    Returns
    -------
    SandboxOutcome
    """
    limits = limits or Limits()
    if sealed is None:
        sealed = isolation_level() == "namespaces"
    outcome = SandboxOutcome(isolation="namespaces" if sealed else "rlimits-only")
    pending = {c["exercise"]: c for c in calls}
    parent = Path(tempfile.mkdtemp(prefix="dyncourse-sbx-"))
    try:
        for _attempt in range(limits.max_reruns + 1):
            if not pending and _attempt > 0:
                break
            workdir = parent / f"run{_attempt}"
            workdir.mkdir()
            lib = _stage(workdir)
            if sealed:
                os.chown(workdir, _NOBODY, _NOBODY)
            job = {
                "path": [str(lib), *_site_paths()],
                "preload": ["numpy"],
                "cells": cells,
                "skip_cells": sorted(outcome.skipped_cells),
                "calls": list(pending.values()),
                "seal": _seal_spec(workdir, hidden, limits, sealed),
            }
            run = _Run(job, workdir, limits, sealed)
            finished, stop = False, None
            for kind, payload in run.events():
                if kind != "msg":
                    stop = (kind, payload)
                    break
                ev = payload.get("ev")
                if ev == "cell_end" and payload.get("error"):
                    if isinstance(payload.get("i"), int):
                        outcome.cell_errors[payload["i"]] = str(payload["error"])[:500]
                elif ev == "result" and payload.get("ex") in pending:
                    ex = payload["ex"]
                    pending.pop(ex)
                    if payload.get("missing"):
                        outcome.missing.add(ex)
                    else:
                        outs = payload.get("outputs")
                        outcome.outputs[ex] = outs if isinstance(outs, list) else []
                elif ev == "done":
                    finished = True
                    break
            run.kill()
            if finished or not pending:
                break
            kind, phase = stop
            what = {"timeout": "ran out of time", "eof": "ended the interpreter",
                    "flood": "flooded the report channel"}[kind]
            status = "timeout" if kind == "timeout" else "crashed"
            if phase[0] == "boot":
                outcome.boot_error = f"the sandbox did not start: {run.stderr_tail()[-300:] or what}"
                break
            if phase[0] == "cell" and isinstance(phase[1], int):
                outcome.skipped_cells[phase[1]] = f"cell {phase[1]} {what} and was skipped"
            elif phase[0] == "call" and phase[1] in pending:
                pending.pop(phase[1])
                outcome.failures[phase[1]] = (status, f"calling the function {what}")
            else:
                # Died between reports (e.g. a background thread or a signal): try once more as is.
                if _attempt >= 1:
                    break
        for ex in pending:
            if ex not in outcome.failures:
                msg = outcome.boot_error or "the student's code kept crashing the sandbox"
                outcome.failures[ex] = ("error" if outcome.boot_error else "crashed", msg)
    finally:
        shutil.rmtree(parent, ignore_errors=True)
    return outcome


def _site_paths() -> list[str]:
    paths = sysconfig.get_paths()
    return [p for p in dict.fromkeys([paths["purelib"], paths["platlib"]]) if p]


def _seal_spec(workdir: Path, hidden, limits: Limits, sealed: bool) -> dict:
    rlimits = {
        "RLIMIT_CPU": int(limits.cpu_seconds),
        "RLIMIT_AS": int(limits.memory_bytes),
        "RLIMIT_FSIZE": int(limits.file_bytes),
        "RLIMIT_NOFILE": int(limits.open_files),
    }
    if not sealed:
        return {"rlimits": rlimits}
    rlimits["RLIMIT_NPROC"] = int(limits.processes)
    return {
        "hide": _hide_plan(workdir, hidden),
        "stash": "/run",
        "rlimits": rlimits,
        "uid": _NOBODY,
        "gid": _NOBODY,
    }

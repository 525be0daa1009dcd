"""Sealed execution of student code: a fresh, limited subprocess that only returns data.

The grader never imports, calls or trusts student code.  :func:`run_sealed` starts
``autograder/sandbox_child.py`` in a throw-away working directory with

* private mount, network, PID, IPC and UTS namespaces (``unshare``, when run as root): the project's
  source tree (reference answers, source notebooks, the gradebook), ``/tmp`` (other students'
  sandboxes, the submissions, the output folder), root's home and wherever the ``course``,
  ``autograder`` and ``widgets`` packages are installed are covered by empty read-only filesystems;
  only the virtual environment, the Python installation and the sandbox's own folder stay visible;
  there is no network interface, no other process to see or signal, and no System V IPC object
  that outlives the sandbox or reaches another one;
* the only writable place is a small private ``tmpfs`` (the working and home folder), so graded code
  cannot fill the grader's disk or leave files for another sandbox to find;
* privileges dropped, after sealing, to a user id of its own (from :data:`SANDBOX_UIDS`, group
  ``nogroup``), so the covers cannot be lifted and the process limit, signals and kernel keyrings
  are this sandbox's alone;
* limits on CPU time, address space, file size, processes and open files, plus wall-clock deadlines
  per cell and per exercise and a time budget for the whole notebook (reruns included), watched
  from here;
* a death signal at every link (grader worker -> ``unshare`` -> the sandbox), so nothing of the
  sandbox survives a grader killed mid-run; and when a run ends, the sandbox's PID namespace is
  killed as a whole, so no background process or forked child is left behind;
* only the *tools* of the ``course`` package (``simulate``, ``model``, ``validation``, ``plotting``)
  importable, from a staged copy: the chapter modules, ``autograder`` and ``widgets`` do not exist
  for graded code.

Cells run statement by statement: a top-level statement or an exercise that hangs or kills the
interpreter is skipped and the rest is run again, so a crash costs only the exercise it hit (a
``def`` followed by a runaway loop in the same cell still counts).  A report of ``done`` while
exercises are pending, or a result outside its exercise's calls, is ignored.  Everything that
comes back over the report channel is checked here before the grader reads it: lines that are not
well-formed reports are dropped, and each output is rebuilt from plain numbers and strings
(anything else arrives as "a malformed value"), so a forged report can claim outputs -- which are
then compared with the reference like any other -- but cannot crash or mislead the grader.
"""

from __future__ import annotations

import json
import math
import os
import secrets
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

__all__ = ["SANDBOX_UIDS", "Limits", "SandboxOutcome", "isolation_level", "run_sealed"]

PROJECT_ROOT = Path(__file__).resolve().parent.parent
_CHILD = Path(__file__).with_name("sandbox_child.py")
_COURSE_DIR = Path(course.__file__).resolve().parent
_NOGROUP = 65534
SANDBOX_UIDS = range(1_900_000_000, 2_000_000_000)
"""User ids the sealed sandboxes run as, one drawn at random per run (no account has them)."""

# Packages whose code holds reference answers or the grader itself, hidden wherever they are installed.
_HIDDEN_PACKAGES = ("course", "autograder", "widgets")
_MAX_LINE = 64 * 1024**2  # one report line (a result) may not exceed this
_MAX_CHANNEL = 256 * 1024**2  # nor the whole report channel of one run


@dataclass(frozen=True)
class Limits:
    """Resource limits of one sandbox run (seconds, bytes).

    ``cell_seconds`` and ``call_seconds`` bound one cell and one exercise's calls; ``total_seconds``
    is the notebook's budget over all attempts (a rerun after a skipped cell gets what is left);
    ``disk_bytes`` is the size of the sandbox's private writable folder; ``processes`` counts
    threads too.
    """

    boot_seconds: float = 60.0
    cell_seconds: float = 20.0
    call_seconds: float = 30.0
    total_seconds: float = 120.0
    cpu_seconds: int = 150
    memory_bytes: int = 3 * 1024**3
    file_bytes: int = 32 * 1024**2
    disk_bytes: int = 64 * 1024**2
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
        Cell index -> why (a statement of) it was skipped: it hung or killed the interpreter.  Cells
        run statement by statement, so only the offending top-level statement is left out.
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
    (workdir / "home").mkdir()  # mount point of the private writable tmpfs
    return workdir / "lib"


def _package_dirs() -> set[Path]:
    """Where the packages of :data:`_HIDDEN_PACKAGES` live (site-packages too, for a non-editable install)."""
    import importlib.util

    dirs = set()
    for name in _HIDDEN_PACKAGES:
        module = sys.modules.get(name)
        try:
            locations = module.__path__ if module is not None else importlib.util.find_spec(name)
            if locations is not None and not isinstance(locations, list | tuple):
                locations = locations.submodule_search_locations or []
        except (ImportError, ValueError, AttributeError):
            continue
        dirs |= {Path(p).resolve() for p in (locations or [])}
    return dirs


# Top-level folders the interpreter and its libraries need; every other one is covered (other checkouts of
# the project, other users' files, /opt, /srv, /var ...), with only the environment and the sandbox exposed.
_SYSTEM_DIRS = frozenset({"bin", "boot", "dev", "etc", "lib", "lib32", "lib64", "libx32", "proc", "run", "sbin",
                          "sys", "usr"})


def _top_level_dirs() -> set[Path]:
    try:
        return {Path(e.path) for e in os.scandir("/") if e.name not in _SYSTEM_DIRS and e.is_dir(follow_symlinks=False)}
    except OSError:
        return set()


def _hide_plan(workdir: Path, extra_hidden) -> list:
    venv = Path(sys.prefix).resolve()
    base = Path(sys.base_prefix).resolve()
    hidden = {PROJECT_ROOT, Path("/tmp"), Path("/var/tmp"), Path("/dev/shm"), Path("/root"), Path("/home")}
    hidden |= _top_level_dirs()
    hidden |= {Path(p).resolve() for p in extra_hidden}
    hidden |= _package_dirs()
    exposed = [venv, base, workdir]
    plan = []
    # Outer folders first so that an inner hidden folder is covered inside the outer cover (and a
    # package installed inside the exposed environment is covered after the environment is exposed).
    for h in sorted(hidden, key=lambda p: (len(p.parts), str(p))):
        if h in exposed or workdir in (h, *h.parents):
            continue  # never cover the interpreter or the sandbox itself
        keep = [str(e) for e in exposed if h in e.parents]
        plan.append([str(h), keep])
    return plan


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


def _parse_report(line: bytes) -> dict | None:
    """A report line as a dict, or None when it is not a well-formed report (never trusted further)."""
    try:
        msg = json.loads(line)
    except Exception:  # noqa: BLE001 - bad JSON, bad UTF-8, nesting deep enough for a RecursionError
        return None
    if not isinstance(msg, dict) or not isinstance(msg.get("ev"), str):
        return None
    ev = msg["ev"]
    if ev in ("cell_start", "cell_end") and type(msg.get("i")) is not int:
        return None
    if ev in ("call_start", "result") and not isinstance(msg.get("ex"), str):
        return None
    return msg


class _Run:
    """One subprocess attempt: start it, feed the job, collect report lines under deadlines."""

    def __init__(self, job: dict, workdir: Path, limits: Limits, sealed: bool):
        self.limits = limits
        self.ready_at: float | None = None
        self.ended_at: float | None = None
        self.phase: tuple = ("boot", None)
        read_fd, write_fd = os.pipe()
        job = dict(job, fd=write_fd)
        cmd = [sys.executable, "-I", "-S", str(workdir / "child.py")]
        if sealed:
            cmd = ["unshare", "--mount", "--net", "--pid", "--ipc", "--uts", "--fork", "--kill-child",
                   "--mount-proc", *cmd]
            if shutil.which("setpriv"):
                # If this process dies, unshare dies, which kills the sandbox (see sandbox_child._seal).
                cmd = ["setpriv", "--pdeathsig", "KILL", *cmd]
        home = str(workdir / "home")
        env = {
            "PATH": "/usr/bin:/bin",
            "HOME": home,
            "TMPDIR": home,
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
        self.stderr = tempfile.TemporaryFile()
        try:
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
        """
        sel = selectors.DefaultSelector()
        sel.register(self.fd, selectors.EVENT_READ)
        start = time.monotonic()
        phase, phase_start = ("boot", None), start
        self.phase = phase
        buffer, scanned, received = bytearray(), 0, 0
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
                buffer += chunk
                if received > _MAX_CHANNEL:
                    self.ended_at = time.monotonic()
                    yield "flood", phase
                    return
                while True:  # split off complete lines; each byte is scanned once
                    nl = buffer.find(b"\n", scanned)
                    if nl < 0:
                        scanned = len(buffer)
                        break
                    line = bytes(buffer[:nl])
                    del buffer[: nl + 1]
                    scanned = 0
                    msg = _parse_report(line)
                    if msg is None:
                        continue  # garbage on the report channel is ignored, never trusted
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
                if len(buffer) > _MAX_LINE:
                    self.ended_at = time.monotonic()
                    yield "flood", phase
                    return
        finally:
            sel.close()


# ---------------------------------------------------------------------------------------------
# Outputs are rebuilt from plain data before the grader reads them.

_MALFORMED = {"x": "malformed value"}


def _number(v) -> float | None:
    if isinstance(v, bool) or not isinstance(v, int | float):
        return None
    try:
        return float(v)
    except OverflowError:
        return None


def _clean_array(tree: dict) -> dict:
    import numpy as np

    shape, dtype = tree.get("shape"), tree.get("dtype")
    if (dtype not in ("f", "c") or not isinstance(shape, list) or len(shape) > 8
            or not all(type(n) is int and 0 <= n <= 2_000_000 for n in shape)):
        return _MALFORMED
    size = math.prod(shape)
    if size > 2_000_000:
        return _MALFORMED
    data = tree["a"]
    if not (isinstance(data, list) or (shape == [] and dtype == "f" and _number(data) is not None)):
        return _MALFORMED  # the encoder sends nested lists (a bare number for a 0-d array), never text
    try:
        arr = np.array(data)
    except Exception:  # noqa: BLE001 - ragged, too deep, too large
        return _MALFORMED
    if arr.dtype.kind not in "iuf" and arr.size:  # text, objects, integers too large for a float ...
        return _MALFORMED
    arr = arr.astype(np.float64)
    if dtype == "f":
        if arr.shape != tuple(shape):
            return _MALFORMED
        return {"a": arr.tolist(), "dtype": "f", "shape": list(shape)}
    if arr.size != 2 * size or (arr.size and arr.shape != (size, 2)):
        return _MALFORMED
    return {"a": arr.reshape(size, 2).tolist(), "dtype": "c", "shape": list(shape)}


def _clean_tree(tree, depth: int = 0):
    """Rebuild a value tree (see ``sandbox_child.encode``) from plain data; anything else is malformed."""
    if depth > 8:
        return {"x": "nested too deeply"}
    if isinstance(tree, list):
        if len(tree) > 200_000:
            return {"x": "sequence too long"}
        return [_clean_tree(t, depth + 1) for t in tree]
    if not isinstance(tree, dict):
        return _MALFORMED
    keys = set(tree)
    if keys == {"b"} and isinstance(tree["b"], bool):
        return {"b": tree["b"]}
    if keys == {"f"} and _number(tree["f"]) is not None:
        return {"f": _number(tree["f"])}
    if keys == {"c"} and isinstance(tree["c"], list) and len(tree["c"]) == 2:
        re, im = (_number(v) for v in tree["c"])
        return _MALFORMED if re is None or im is None else {"c": [re, im]}
    if keys == {"s"} and isinstance(tree["s"], str):
        return {"s": tree["s"][:10000]}
    if keys == {"none"}:
        return {"none": 1}
    if keys == {"x"} and isinstance(tree["x"], str):
        return {"x": tree["x"][:200]}
    if keys == {"a", "dtype", "shape"}:
        return _clean_array(tree)
    if keys == {"tf"} and isinstance(tree["tf"], dict) and set(tree["tf"]) == {"num", "den"}:
        parts = {}
        for key in ("num", "den"):
            coeffs = tree["tf"][key]
            if not isinstance(coeffs, list) or len(coeffs) > 100:
                return _MALFORMED
            values = [_number(c) for c in coeffs]
            if any(v is None for v in values):
                return _MALFORMED
            parts[key] = values
        return {"tf": parts}
    return _MALFORMED


def _clean_output(out) -> dict:
    if isinstance(out, dict) and "ok" in out:
        return {"ok": _clean_tree(out["ok"])}
    if isinstance(out, dict) and "error" in out:
        return {"error": str(out["error"])[:500]}
    return {"error": "a malformed report (not an output)"}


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
    n_cases = {c["exercise"]: len(c["cases"]) for c in calls}
    uid = SANDBOX_UIDS.start + secrets.randbelow(len(SANDBOX_UIDS)) if sealed else None
    spent = 0.0
    skip: set[tuple[int, int | None]] = set()  # statements (cell, index) that hung or crashed
    _sweep_stale_sandboxes()
    parent = Path(tempfile.mkdtemp(prefix="dyncourse-sbx-"))
    (parent / "owner").write_text(f"{os.getpid()} {_process_start(os.getpid())}")
    try:
        for _attempt in range(limits.max_reruns + 1):
            if not pending and _attempt > 0:
                break
            budget = limits.total_seconds - spent
            if budget <= 0:
                break
            workdir = parent / f"run{_attempt}"
            workdir.mkdir()
            lib = _stage(workdir)
            job = {
                "path": [str(lib), *_site_paths()],
                "preload": ["numpy"],
                "cells": cells,
                "skip": sorted(skip, key=lambda ij: (ij[0], -1 if ij[1] is None else ij[1])),
                "calls": list(pending.values()),
                "seal": _seal_spec(workdir, hidden, limits, sealed, uid),
            }
            run = _Run(job, workdir, limits, sealed)
            finished, stop = False, None
            try:
                for kind, payload in run.events(budget):
                    if kind != "msg":
                        stop = (kind, payload)
                        break
                    ev = payload["ev"]
                    if ev == "cell_end" and payload.get("error"):
                        outcome.cell_errors[payload["i"]] = str(payload["error"])[:500]
                    elif ev == "result" and payload["ex"] in pending and run.phase == ("call", payload["ex"]):
                        ex = payload["ex"]
                        pending.pop(ex)
                        outs = payload.get("outputs")
                        if payload.get("missing"):
                            outcome.missing.add(ex)
                        elif isinstance(outs, list):
                            outcome.outputs[ex] = [_clean_output(o) for o in outs[: n_cases[ex] + 1]]
                        else:
                            outcome.outputs[ex] = []
                    elif ev == "done" and not pending:  # a "done" while exercises are pending is forged
                        finished = True
                        break
            finally:
                run.kill()
                spent += run.student_seconds()
                tail = run.stderr_tail() if stop is not None and stop[1][0] == "boot" else ""
                run.close()
                shutil.rmtree(workdir, ignore_errors=True)
            if finished or not pending:
                break
            kind, phase = stop
            if kind == "budget":
                break
            what = {"timeout": "ran out of time", "eof": "ended the interpreter",
                    "flood": "flooded the report channel"}[kind]
            status = "timeout" if kind == "timeout" else "crashed"
            if phase[0] == "boot":
                outcome.boot_error = f"the sandbox did not start: {tail[-300:] or what}"
                break
            if phase[0] == "cell" and isinstance(phase[1], int):
                i, j, line = phase[1], phase[2], phase[3]
                skip.add((i, j))
                where = f"cell {i}" if j is None else f"the statement at line {line or '?'} of cell {i}"
                outcome.skipped_cells[i] = f"{where} {what} and was skipped"
            elif phase[0] == "call" and phase[1] in pending:
                pending.pop(phase[1])
                outcome.failures[phase[1]] = (status, f"calling the function {what}")
            else:
                # Died between reports (e.g. a background thread or a signal): try once more as is.
                if _attempt >= 1:
                    break
        over_budget = spent >= limits.total_seconds
        for ex in pending:
            if ex in outcome.failures:
                continue
            if outcome.boot_error:
                outcome.failures[ex] = ("error", outcome.boot_error)
            elif over_budget:
                outcome.failures[ex] = ("timeout", f"the notebook's code used up its time budget of "
                                                   f"{limits.total_seconds:g} s before this function was checked")
            else:
                outcome.failures[ex] = ("crashed", "the student's code kept crashing the sandbox")
    finally:
        shutil.rmtree(parent, ignore_errors=True)
    return outcome


def _process_start(pid: int) -> str | None:
    """Start time of process ``pid`` (clock ticks since boot), or None when there is no such process."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[19]
    except (OSError, IndexError):
        return None


def _sweep_stale_sandboxes() -> None:
    """Remove sandbox folders of grader processes that were killed before they could clean up."""
    for folder in Path(tempfile.gettempdir()).glob("dyncourse-sbx-*"):
        try:
            pid, start = (folder / "owner").read_text().split()
            alive = _process_start(int(pid)) == start
        except (OSError, ValueError):
            continue  # just being created, or not a sandbox folder
        if not alive:
            shutil.rmtree(folder, ignore_errors=True)


def _site_paths() -> list[str]:
    paths = sysconfig.get_paths()
    return [p for p in dict.fromkeys([paths["purelib"], paths["platlib"]]) if p]


def _seal_spec(workdir: Path, hidden, limits: Limits, sealed: bool, uid: int | None) -> dict:
    rlimits = {
        "RLIMIT_CPU": int(limits.cpu_seconds),
        "RLIMIT_AS": int(limits.memory_bytes),
        "RLIMIT_FSIZE": int(limits.file_bytes),
        "RLIMIT_NOFILE": int(limits.open_files),
        "RLIMIT_CORE": 0,  # a crash leaves no core file (nor feeds a host core handler)
    }
    scratch = {"path": str(workdir / "home"), "size": int(limits.disk_bytes), "mount": sealed}
    if not sealed:
        return {"rlimits": rlimits, "scratch": scratch}
    rlimits["RLIMIT_NPROC"] = int(limits.processes)
    return {
        "hide": _hide_plan(workdir, hidden),
        "stash": "/run",
        "scratch": scratch,
        "rlimits": rlimits,
        "uid": uid,
        "gid": _NOGROUP,
    }

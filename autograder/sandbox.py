"""Sealed execution of student code: a fresh, limited subprocess that only returns data.

The grader never imports, calls or trusts student code.  :func:`run_sealed` starts
``autograder/sandbox_child.py`` in a throw-away working directory with

* private mount, network, PID, IPC and UTS namespaces (``unshare``): as root directly, and for a
  grader without root (the instructor's own user on a hub) inside an unprivileged user namespace
  (``unshare --user --map-root-user``).  The project's source tree (reference answers, source
  notebooks), ``/tmp``, ``/home``, ``/root``, every top-level folder that is not part of the
  system (other checkouts, ``/opt``, ``/srv``, ``/var`` ...), the submissions, the output folder
  (the ledger, grades.csv, the gradebook) and wherever the ``course``, ``autograder`` and
  ``widgets`` packages are installed are covered by empty read-only filesystems; only the virtual
  environment, the Python installation and the sandbox's own folder stay visible, read-only, as is
  the rest of the root filesystem; the host's top-level files and every setuid or setgid program
  are covered by an empty unreadable file; there is no network interface, no other process to see
  or signal, and no System V IPC object that outlives the sandbox or reaches another one;
* the only writable place is a small private ``tmpfs`` (the working and home folder), so graded code
  cannot fill the grader's disk or leave files for another sandbox to find;
* privileges dropped, after sealing: every capability (the bounding set too), to a user id of its
  own as root (from :data:`SANDBOX_UIDS`, group ``nogroup``, so the process limit, signals and
  kernel keyrings are this sandbox's alone), no-new-privileges, and a seccomp filter that denies
  the system calls grading never needs (``ptrace``, ``mount``, ``unshare``, ``setns``, ``keyctl``,
  ``bpf``, ``perf_event_open``, module loading ...: see ``sandbox_child.DENIED_SYSCALLS``), so
  the covers cannot be lifted;
* where no isolation can be had (no user namespaces, no ``unshare``), no grading unless the
  instructor asks for it explicitly (:class:`SandboxUnavailable`, ``dyncourse grade
  --allow-unsealed``, with a warning that says what is exposed: :func:`unsealed_warning`);
* limits on CPU time, address space, file size, processes and open files, plus wall-clock deadlines
  per cell and per exercise and a time budget for the whole notebook (reruns included), watched
  from here;
* a death signal at every link (grader worker -> ``unshare`` -> the sandbox), so nothing of the
  sandbox survives a grader killed mid-run; and when a run ends, the sandbox's PID namespace is
  killed as a whole, so no background process or forked child is left behind;
* only the student runtime (the ``dyncourse`` package: ``simulate``, ``Event``, the widgets, the
  formative check) importable, from a staged copy: the reference answers (``course``) and the grader
  (``autograder``) do not exist for graded code.

Cells run statement by statement: a top-level statement or an exercise that hangs or kills the
interpreter is skipped and the rest is run again, so a crash costs only the exercise it hit (a
``def`` followed by a runaway loop in the same cell still counts).  A report of ``done`` while
exercises are pending, or a result outside its exercise's calls, is ignored.  Everything that
comes back over the report channel is checked here before the grader reads it: the cost of
parsing a line is bounded before it is parsed (its size, the number of values and objects in it and
its nesting depth, counted without building anything; a line over a bound is refused and, sent
while a function was being called, fails that exercise), lines that are not well-formed reports are
dropped, and each output is rebuilt from plain numbers and strings
(anything else arrives as "a malformed value"), so a forged report can claim outputs -- which are
then compared with the reference like any other -- but cannot crash or mislead the grader.
"""

from __future__ import annotations

import functools
import json
import math
import os
import re
import secrets
import selectors
import shutil
import signal
import stat
import subprocess
import sys
import sysconfig
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import course
import dyncourse

__all__ = ["SANDBOX_UIDS", "Limits", "SandboxOutcome", "SandboxUnavailable", "isolation_level", "run_sealed",
           "unsealed_warning"]

PROJECT_ROOT = Path(__file__).resolve().parent.parent
_CHILD = Path(__file__).with_name("sandbox_child.py")
_COURSE_DIR = Path(course.__file__).resolve().parent
_RUNTIME_DIR = Path(dyncourse.__file__).resolve().parent
_NOGROUP = 65534
SANDBOX_UIDS = range(1_900_000_000, 2_000_000_000)
"""User ids the sealed sandboxes run as, one drawn at random per run (no account has them)."""

# Packages hidden wherever they are installed: the reference answers and the grader (the instructor side),
# and the student runtime's own installed copy (graded code gets a staged copy of it instead).
_HIDDEN_PACKAGES = ("course", "autograder", "dyncourse")
# What one report line may cost the grader to parse.  The largest report of the course's reference answers
# is 86 KB with 4,114 values, 65 objects and 187 lists, nested 6 deep; these bounds are ~100 times that,
# and keep the parser's peak under about 100 MB (an object costs it ~200 bytes, a value ~32).
_MAX_LINE = 8 * 1024**2
_MAX_VALUES = 1_000_000
_MAX_CONTAINERS = 200_000  # lists and objects
_MAX_OBJECTS = 100_000
_MAX_STRINGS = 100_000
_MAX_DEPTH = 32
_MAX_RESULTS = 32 * 1024**2  # the results of one run, all exercises together
_MAX_CHANNEL = 256 * 1024**2  # the whole report channel of one run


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
    allow_unsealed: bool = False
    """Run with resource limits only where no isolation can be had (the instructor's explicit choice)."""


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
        What sealed the run: see :func:`isolation_level`.
    boot_error : str or None
        Why the sandbox never got as far as the student's first cell (the interpreter or the seal failed
        to start), with the tail of what it printed; every exercise then fails with it as the message.
    """

    outputs: dict[str, list] = field(default_factory=dict)
    missing: set[str] = field(default_factory=set)
    failures: dict[str, tuple[str, str]] = field(default_factory=dict)
    cell_errors: dict[int, str] = field(default_factory=dict)
    skipped_cells: dict[int, str] = field(default_factory=dict)
    isolation: str = "none"
    boot_error: str | None = None


class SandboxUnavailable(RuntimeError):
    """No isolation can be had on this machine, and running unsealed was not asked for."""


_USERNS_UNSHARE = ["unshare", "--user", "--map-root-user", "--mount", "--net", "--pid", "--ipc", "--uts", "--fork",
                   "--kill-child", "--mount-proc"]


def _uids_mapped(uids: range) -> bool:
    """Whether this process's user namespace maps every uid of ``uids`` (real root does; a container's may not)."""
    try:
        with open("/proc/self/uid_map") as fh:
            spans = [tuple(int(x) for x in line.split()) for line in fh if line.strip()]
    except (OSError, ValueError):
        return False
    return any(inside <= uids.start and uids.stop <= inside + count for inside, _, count in spans)


@functools.cache
def isolation_level() -> str:
    """How this process seals sandboxes.

    ``"namespaces"``: as root (with the sandbox user ids mapped), private namespaces and a user id
    of the sandbox's own.  ``"user-namespaces"``: without root, the same namespaces inside an
    unprivileged user namespace (tried once, and remembered).  ``"none"``: neither works (no
    ``unshare``, user namespaces disabled); grading then refuses unless running unsealed is allowed.
    """
    unshare = shutil.which("unshare", path="/usr/bin:/bin")
    if sys.platform != "linux" or unshare is None:
        return "none"
    if os.geteuid() == 0 and _uids_mapped(SANDBOX_UIDS):
        return "namespaces"
    try:
        probe = subprocess.run([unshare, *_USERNS_UNSHARE[1:], "/bin/true"], stdin=subprocess.DEVNULL,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=30,
                               env={"PATH": "/usr/bin:/bin"})
    except (OSError, subprocess.SubprocessError):
        return "none"
    return "user-namespaces" if probe.returncode == 0 else "none"


def unsealed_warning() -> str:
    """What graded code can reach when it runs unsealed on this machine, in the instructor's terms."""
    import getpass

    try:
        user = getpass.getuser()
    except Exception:  # noqa: BLE001 - no name for this uid
        user = f"uid {os.getuid()}"
    return (f"WARNING: grading UNSEALED (--allow-unsealed): this machine offers no sandbox isolation "
            f"(no root, and unprivileged user namespaces do not work here). Every submission's code runs "
            f"as {user}, with only time, memory and file-size limits and a seccomp filter. It can read "
            f"everything {user} can read: the reference answers (the course package at {_COURSE_DIR}, "
            f"importable through course.__path__), the source notebooks and every other student's "
            f"submission; it can write everything {user} can write: the output folder with the ledger, "
            f"grades.csv and the gradebook (it can change any student's grade), the submissions and "
            f"{Path.home()}; and it can use the network and signal {user}'s other processes. Grade "
            f"unsealed only code you trust.")


def _require_isolation(limits: Limits) -> str | None:
    """The isolation a run gets (None: unsealed, as allowed), or :class:`SandboxUnavailable`."""
    level = isolation_level()
    if level != "none":
        return level
    if limits.allow_unsealed:
        return None
    raise SandboxUnavailable("no sandbox isolation is available on this machine: not root, and unprivileged "
                             "user namespaces (unshare --user) do not work; refusing to run student code "
                             "unsealed (pass --allow-unsealed to grade anyway, exposing the reference "
                             "answers, the output folder and other students' files to it)")


def _stage(workdir: Path) -> Path:
    """Copy the child program and the student runtime (the ``dyncourse`` package) into the sandbox.

    Graded code sees what a student's own machine has: the runtime's tools and widgets, and the
    third-party packages of the environment.  The instructor side (``course``, ``autograder``) is not
    staged, and is hidden wherever it is installed.
    """
    shutil.copy(_CHILD, workdir / "child.py")
    shutil.copytree(_RUNTIME_DIR, workdir / "lib" / "dyncourse",
                    ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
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


def _top_level_files() -> list[str]:
    """The host's files at the top of the filesystem (container descriptions, installers ...): none is needed."""
    try:
        return sorted(e.path for e in os.scandir("/") if e.is_file(follow_symlinks=False))
    except OSError:
        return []


# Where setuid and setgid programs live (and how deep to look); each found is covered in the sandbox.
_PROGRAM_DIRS = (("/usr/bin", 0), ("/usr/sbin", 0), ("/usr/local/bin", 0), ("/usr/local/sbin", 0),
                 ("/usr/lib", 2), ("/usr/libexec", 2), ("/usr/local/lib", 1), ("/usr/local/libexec", 1))


@functools.cache
def _setid_programs() -> tuple[str, ...]:
    """Setuid and setgid files of the system (``su``, ``mount``, ``passwd`` ...), found once per process."""
    found = set()

    def walk(folder: str, depth: int) -> None:
        try:
            entries = list(os.scandir(folder))
        except OSError:
            return
        for entry in entries:
            try:
                st = entry.stat(follow_symlinks=False)
            except OSError:
                continue
            if stat.S_ISDIR(st.st_mode) and depth > 0:
                walk(entry.path, depth - 1)
            elif stat.S_ISREG(st.st_mode) and st.st_mode & (stat.S_ISUID | stat.S_ISGID):
                found.add(os.path.realpath(entry.path))

    for folder, depth in _PROGRAM_DIRS:
        walk(folder, depth)
    return tuple(sorted(found))


STUDENT_PYTHON_VAR = "DYNCOURSE_STUDENT_PYTHON"
"""Environment variable naming the interpreter of a student environment to run graded code with."""


@dataclass(frozen=True)
class Interpreter:
    """The Python that runs graded code: its executable, environment prefixes and site-packages."""

    executable: str
    prefix: Path
    base_prefix: Path
    site: tuple[str, ...]

    @property
    def is_grader(self) -> bool:
        """Whether this is the grader's own interpreter (its environment also holds the instructor side)."""
        return self.prefix == Path(sys.prefix).resolve()


def interpreter(python: str | os.PathLike | None = None) -> Interpreter:
    """The interpreter graded code runs with: ``python``, else ``$DYNCOURSE_STUDENT_PYTHON``, else this one.

    A student environment (the student runtime installed alone, as on a student's machine or in a
    hub's student image) makes the sandbox hold exactly what the student had: its packages, and
    nothing of the grader's environment, which is covered.
    """
    chosen = python or os.environ.get(STUDENT_PYTHON_VAR)
    if not chosen:
        return Interpreter(sys.executable, Path(sys.prefix).resolve(), Path(sys.base_prefix).resolve(),
                           tuple(_site_paths()))
    return _describe_interpreter(str(chosen))


@functools.cache
def _describe_interpreter(python: str) -> Interpreter:
    probe = ("import json, sys, sysconfig; p = sysconfig.get_paths(); "
             "print(json.dumps([sys.executable, sys.prefix, sys.base_prefix, p['purelib'], p['platlib']]))")
    try:
        done = subprocess.run([python, "-I", "-c", probe], capture_output=True, text=True, timeout=60, check=True)
        executable, prefix, base, purelib, platlib = json.loads(done.stdout)
    except (OSError, subprocess.SubprocessError, ValueError) as exc:
        raise SandboxUnavailable(f"the student interpreter {python} cannot be run: {exc}") from None
    return Interpreter(executable, Path(prefix).resolve(), Path(base).resolve(),
                       tuple(dict.fromkeys(p for p in (purelib, platlib) if p)))


def _hide_plan(workdir: Path, extra_hidden, interp: Interpreter | None = None) -> list:
    interp = interp or interpreter(None)
    venv, base = interp.prefix, interp.base_prefix
    hidden = {PROJECT_ROOT, Path("/tmp"), Path("/var/tmp"), Path("/dev/shm"), Path("/root"), Path("/home")}
    hidden |= _top_level_dirs()
    hidden |= {Path(p).resolve() for p in extra_hidden}
    hidden |= _package_dirs()
    if not interp.is_grader:
        hidden.add(Path(sys.prefix).resolve())  # the grader's environment: the instructor side is installed there
    exposed = [venv, base, workdir]
    plan = []
    # Outer folders first so that an inner hidden folder is covered inside the outer cover (and a
    # package installed inside the exposed environment is covered after the environment is exposed).
    for h in sorted(hidden, key=lambda p: (len(p.parts), str(p))):
        if h in exposed or workdir in (h, *h.parents) or h == Path(h.anchor):
            continue  # never cover the interpreter, the sandbox itself or the whole filesystem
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


_JSON_TOKENS = re.compile(rb'\\.|["\[\]{}]', re.DOTALL)


def _report_cost(line: bytes) -> str | None:
    """Why parsing ``line`` would cost the grader too much, or None when it may be parsed.

    Counted with ``bytes.count`` (an upper bound: a comma or bracket inside a string counts too, which
    only errs on the safe side) and one pass over the brackets and quotes for the depth, so that the
    check costs a fraction of the parse it guards and nothing is built from a line that is refused.
    """
    mib = 1024**2
    if len(line) > _MAX_LINE:
        return f"a report of {len(line) / mib:.1f} MiB (at most {_MAX_LINE // mib} MiB)"
    objects, lists = line.count(b"{"), line.count(b"[")
    if objects > _MAX_OBJECTS:
        return f"a report of over {objects:,} JSON objects (at most {_MAX_OBJECTS:,})"
    if objects + lists > _MAX_CONTAINERS:
        return f"a report of over {objects + lists:,} lists and objects (at most {_MAX_CONTAINERS:,})"
    values = line.count(b",") + objects + lists
    if values > _MAX_VALUES:
        return f"a report of over {values:,} values (at most {_MAX_VALUES:,})"
    if line.count(b'"') > 2 * _MAX_STRINGS:
        return f"a report of over {_MAX_STRINGS:,} strings"
    depth, in_string = 0, False
    for match in _JSON_TOKENS.finditer(line):
        token = match.group()
        if in_string:
            in_string = token != b'"'
        elif token == b'"':
            in_string = True
        elif token in (b"[", b"{"):
            depth += 1
            if depth > _MAX_DEPTH:
                return f"a report nested over {_MAX_DEPTH} levels deep"
        elif token in (b"]", b"}"):
            depth -= 1
    return None


def _parse_report(line: bytes, *, cost_checked: bool = False) -> dict | None:
    """A report line as a dict, or None when it is not a well-formed report (never trusted further).

    A line whose parsing would cost too much (:func:`_report_cost`) is not parsed at all
    (``cost_checked``: the caller has just checked).
    """
    if not cost_checked and _report_cost(line) is not None:
        return None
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

    def __init__(self, job: dict, workdir: Path, limits: Limits, mode: str | None, python: str = sys.executable):
        self.limits = limits
        self.ready_at: float | None = None
        self.ended_at: float | None = None
        self.phase: tuple = ("boot", None)
        self.line_bytes = 0  # size of the last report line yielded
        read_fd, write_fd = os.pipe()
        job = dict(job, fd=write_fd)
        cmd = [python, "-I", "-S", str(workdir / "child.py")]
        if mode == "user-namespaces":
            cmd = [*_USERNS_UNSHARE, *cmd]
        elif mode == "namespaces":
            cmd = ["unshare", "--mount", "--net", "--pid", "--ipc", "--uts", "--fork", "--kill-child",
                   "--mount-proc", *cmd]
        if mode is not None:
            if shutil.which("setpriv", path="/usr/bin:/bin"):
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
        A line that would cost too much to parse is not parsed: ``("refused", (phase, why))`` says so
        and the run goes on (a line longer than the limit is skipped to its end as it arrives).
        """
        sel = selectors.DefaultSelector()
        sel.register(self.fd, selectors.EVENT_READ)
        start = time.monotonic()
        phase, phase_start = ("boot", None), start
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
                if received > _MAX_CHANNEL:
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
                    why = _report_cost(line)
                    if why is not None:
                        if self.ready_at is not None:
                            yield "refused", (phase, why)
                        continue
                    msg = _parse_report(line, cost_checked=True)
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
                if len(buffer) > _MAX_LINE:
                    buffer.clear()
                    scanned, skipping = 0, True
                    if self.ready_at is not None:
                        yield "refused", (phase, f"a report line longer than {_MAX_LINE // 1024**2} MiB")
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
               hidden=(), sealed: bool | None = None, python: str | os.PathLike | None = None) -> SandboxOutcome:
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
        Force namespaces on or off (default: on where available; where none are, the run is refused
        unless ``limits.allow_unsealed``).
    python : path, optional
        The interpreter of a student environment to run the cells with (default
        ``$DYNCOURSE_STUDENT_PYTHON``, else the grader's own); see :func:`interpreter`.

    Returns
    -------
    SandboxOutcome

    Raises
    ------
    SandboxUnavailable
        When no isolation can be had and running unsealed was not allowed (or sealing was forced).
    """
    limits = limits or Limits()
    interp = interpreter(python)
    if sealed is None:
        mode = _require_isolation(limits)
    elif sealed:
        mode = _require_isolation(Limits())
    else:
        mode = None
    sealed = mode is not None
    outcome = SandboxOutcome(isolation=mode or "none")
    pending = {c["exercise"]: c for c in calls}
    n_cases = {c["exercise"]: len(c["cases"]) for c in calls}
    uid = SANDBOX_UIDS.start + secrets.randbelow(len(SANDBOX_UIDS)) if mode == "namespaces" else None
    spent, results_bytes = 0.0, 0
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
                "path": [str(lib), *interp.site],
                "preload": ["numpy"],
                "cells": cells,
                "skip": sorted(skip, key=lambda ij: (ij[0], -1 if ij[1] is None else ij[1])),
                "calls": list(pending.values()),
                "seal": _seal_spec(workdir, hidden, limits, sealed, uid, interp),
            }
            run = _Run(job, workdir, limits, mode, interp.executable)
            finished, stop = False, None
            try:
                for kind, payload in run.events(budget):
                    if kind == "refused":
                        (phase, why) = payload
                        if phase[0] == "call" and phase[1] in pending:
                            pending.pop(phase[1])
                            outcome.failures[phase[1]] = ("error", f"calling the function sent the grader {why}, "
                                                                   "which was refused unread")
                        continue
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
                        results_bytes += run.line_bytes
                        if results_bytes > _MAX_RESULTS:
                            outcome.failures[ex] = ("error", f"the function's outputs were refused unread: the "
                                                             f"notebook's outputs passed {_MAX_RESULTS // 1024**2} "
                                                             f"MiB in all")
                        elif payload.get("missing"):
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


def _seal_spec(workdir: Path, hidden, limits: Limits, sealed: bool, uid: int | None,
               interp: Interpreter | None = None) -> dict:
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
        "hide": _hide_plan(workdir, hidden, interp),
        "cover_files": [*_top_level_files(), *_setid_programs()],
        "stash": "/run",
        "scratch": scratch,
        "rlimits": rlimits,
        "uid": uid,
        "gid": _NOGROUP,
    }

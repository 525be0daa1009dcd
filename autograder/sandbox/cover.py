"""What a sealed run cannot see: the folders, packages, files and programs covered in its mount namespace.

Every top-level folder that is not part of the system, the project's tree, the instructor side's packages
wherever they are installed and the grader's output folders are covered by empty read-only filesystems;
the host's top-level files and every setuid or setgid program by an empty unreadable file.  The child
(:mod:`autograder.sandbox.child`) applies the plan this module writes.
"""

from __future__ import annotations

import functools
import os
import stat
import sys
from pathlib import Path

from .interpreter import Interpreter, interpreter
from .isolation import _NOGROUP
from .limits import Limits

__all__ = ["hide_plan", "seal_spec"]


PROJECT_ROOT = Path(__file__).resolve().parents[2]
# Packages hidden wherever they are installed: the reference answers and the grader (the instructor side),
# and the student runtime's own installed copy (graded code gets a staged copy of it instead).
_HIDDEN_PACKAGES = ("course", "autograder", "dyncourse")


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


def hide_plan(workdir: Path, extra_hidden, interp: Interpreter | None = None, extra_exposed=()) -> list:
    interp = interp or interpreter(None)
    venv, base = interp.prefix, interp.base_prefix
    hidden = {PROJECT_ROOT, Path("/tmp"), Path("/var/tmp"), Path("/dev/shm"), Path("/root"), Path("/home")}
    hidden |= _top_level_dirs()
    hidden |= {Path(p).resolve() for p in extra_hidden}
    hidden |= _package_dirs()
    if not interp.is_grader:
        hidden.add(Path(sys.prefix).resolve())  # the grader's environment: the instructor side is installed there
    exposed = [venv, base, workdir, *(Path(p) for p in extra_exposed)]
    plan = []
    # Outer folders first so that an inner hidden folder is covered inside the outer cover (and a
    # package installed inside the exposed environment is covered after the environment is exposed).
    for h in sorted(hidden, key=lambda p: (len(p.parts), str(p))):
        if h in exposed or any(e in (h, *h.parents) for e in exposed[2:]) or h == Path(h.anchor):
            continue  # never cover the interpreter, the sandbox itself or the whole filesystem
        keep = [str(e) for e in exposed if h in e.parents]
        plan.append([str(h), keep])
    return plan


def seal_spec(workdir: Path, hidden, limits: Limits, sealed: bool, uid: int | None,
              interp: Interpreter | None = None, exposed=()) -> dict:
    """The sandbox's seal: what it cannot see, its scratch, its limits and user id.

    ``exposed`` are further folders it reads (the zygote's copy of the runtime), read-only.
    """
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
        "hide": hide_plan(workdir, hidden, interp, exposed),
        "cover_files": [*_top_level_files(), *_setid_programs()],
        "stash": "/run",
        "scratch": scratch,
        "rlimits": rlimits,
        "uid": uid,
        "gid": _NOGROUP,
    }

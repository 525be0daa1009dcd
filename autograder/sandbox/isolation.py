"""Whether and how this machine can seal a sandbox, and what running unsealed would expose."""

from __future__ import annotations

import functools
import os
import shutil
import subprocess
import sys
from pathlib import Path

import course

from .limits import Limits

__all__ = ["SANDBOX_UIDS", "SandboxUnavailable", "isolation_level", "require_isolation", "unsealed_warning"]


SANDBOX_UIDS = range(1_900_000_000, 2_000_000_000)
"""User ids the sealed sandboxes run as, one drawn at random per run (no account has them)."""
_NOGROUP = 65534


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


_COURSE_DIR = Path(course.__file__).resolve().parent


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


def require_isolation(limits: Limits) -> str | None:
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

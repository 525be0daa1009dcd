"""Throwaway Unix accounts for the hub tests: made with a mark, let into the interpreter's folders, removed.

Every account carries :data:`MARK` in its GECOS field, so that whatever a run leaves behind (killed
before its finalizer) the next run finds and removes, with its home, its processes and its ACL entries.
"""

from __future__ import annotations

import os
import pwd
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
STUDENT_PYTHON = ROOT / ".venv-student" / "bin" / "python"
MARK = "dyncourse hub test account"  # the GECOS of every account this test creates
PREFIX = "dch"


def why_skip() -> str | None:
    if os.geteuid() != 0:
        return "creates Unix accounts and runs servers as them: needs root"
    if not shutil.which("configurable-http-proxy"):
        return "configurable-http-proxy is not installed (scripts/ensure-hub.sh)"
    if not (Path(sys.executable).parent / "jupyterhub").exists():
        return "JupyterHub is not in the instructor environment (pip install -e '.[hub]')"
    if not (STUDENT_PYTHON.parent / "jupyterhub-singleuser").exists():
        return "JupyterHub is not in .venv-student (scripts/ensure-hub.sh)"
    if closed_folders() and not shutil.which("setfacl"):
        return "the environments' Python is in a folder other users cannot enter, and setfacl is missing (acl)"
    return None


def closed_folders() -> list[Path]:
    """The folders above the environments and their interpreters that other users may not enter.

    Both the environments' own paths (a checkout cloned into a ``mktemp -d`` folder, mode 0700) and the
    interpreter they link to (a pyenv build under ``/root``).
    """
    out = []
    for python in (sys.executable, STUDENT_PYTHON):
        for path in (Path(os.path.abspath(python)), Path(os.path.realpath(python))):
            for folder in path.parents:
                if not os.stat(folder).st_mode & 0o001 and folder not in out:
                    out.append(folder)
    return out


def let_in(names) -> None:
    """An ACL entry per throwaway account on each closed folder: search only, nobody else let in."""
    for folder in closed_folders():
        for name in names:
            subprocess.run(["setfacl", "-m", f"u:{name}:x", str(folder)], check=True)


def answer_folders() -> list[Path]:
    """What of this checkout a student's account must not read: all of it but the student environment.

    The checkout holds the reference answers (``course/``), the source notebooks with their solutions
    and the samples (``assignments/``), and the instructor environment; a deployment keeps them where
    only the instructors and the grader may read (``make hub``).  Here each throwaway student gets an
    ACL entry of its own with no permission on each, which overrides whatever the checkout allows others.
    """
    return sorted(p for p in ROOT.iterdir() if p.name != ".venv-student" and not p.is_symlink())


def shut_out(names) -> None:
    """Deny each of ``names`` every permission on :func:`answer_folders` (removed with the accounts)."""
    for path in answer_folders():
        for name in names:
            subprocess.run(["setfacl", "-m", f"u:{name}:---", str(path)], check=True)


def needs_hub():
    """The marks of a test that runs hub accounts and servers: slow, and skipped with the reason when it cannot."""
    reason = why_skip()
    return [pytest.mark.slow, pytest.mark.timeout(900), pytest.mark.skipif(reason is not None, reason=reason or "")]


def exists(name: str) -> bool:
    try:
        pwd.getpwnam(name)
    except KeyError:
        return False
    return True


def remove_test_accounts() -> list[str]:
    """Remove every account this test made (its GECOS mark), with its home and ACL entries; their processes first."""
    import psutil

    ours = [p for p in pwd.getpwall() if p.pw_name.startswith(PREFIX) and MARK in p.pw_gecos]
    uids = {p.pw_uid for p in ours}
    if shutil.which("setfacl"):
        for folder in [*closed_folders(), *answer_folders()]:
            for uid in uids:
                subprocess.run(["setfacl", "-x", f"u:{uid}", str(folder)], capture_output=True)
            _drop_empty_acl(folder)
    procs = [proc for proc in psutil.process_iter(["uids"]) if proc.info["uids"] and proc.info["uids"].real in uids]
    for proc in procs:
        proc.terminate()
    psutil.wait_procs(procs, timeout=10)
    for proc in procs:
        if proc.is_running():
            proc.kill()
    for p in ours:
        subprocess.run(["userdel", "--remove", "--force", p.pw_name], capture_output=True)
    import grp

    for group in grp.getgrall():  # the class's staff group, made for the test (see hub_client)
        if group.gr_name.startswith(PREFIX) and group.gr_name.endswith("staff"):
            subprocess.run(["groupdel", group.gr_name], capture_output=True)
    return [p.pw_name for p in ours]


def _drop_empty_acl(folder: Path) -> None:
    """Take off the mask entry that adding and removing named entries leaves, when no named entry is left.

    Then the folder's ACL is its mode bits again, as before the test; a folder with entries of its own
    (someone else's) is left as it is.
    """
    listing = subprocess.run(["getfacl", "-c", "-p", str(folder)], capture_output=True, text=True)
    if listing.returncode != 0:
        return
    entries = [line for line in listing.stdout.splitlines() if line and not line.startswith("#")]
    named = [e for e in entries if e.split(":")[0] in ("user", "group") and e.split(":")[1]]
    if not named and any(e.startswith("mask:") for e in entries) and not any(e.startswith("default:") for e in entries):
        subprocess.run(["setfacl", "-b", str(folder)], capture_output=True)


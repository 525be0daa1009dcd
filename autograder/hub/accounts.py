"""Unix accounts of a class, and who owns the course's folders.

Every person is a real Unix account, so the kernel's file permissions keep students apart: homes are
mode 0700, and what the grader keeps (collected submissions, the gradebook) belongs to the grader
account and is mode 0700 too.  Creating accounts needs root.
"""

from __future__ import annotations

import os
import pwd
import subprocess
from pathlib import Path

from ..errors import StepFailed
from .settings import check_username

__all__ = ["check_runnable", "ensure_user", "hand_to", "user_exists"]


def user_exists(name: str) -> bool:
    """Whether the Unix account ``name`` exists."""
    try:
        pwd.getpwnam(name)
    except KeyError:
        return False
    return True


def ensure_user(name: str, *, comment: str = "") -> bool:
    """Create the Unix account ``name`` (its own group, a home of mode 0700) unless it exists.

    An account that exists is left as it is, home and password included.  Returns whether it was created.
    """
    check_username(name)
    if user_exists(name):
        return False
    cmd = ["useradd", "--create-home", "--user-group", "--shell", "/bin/bash"]
    if comment:
        cmd += ["--comment", comment.replace(":", " ").replace("\n", " ")[:200]]
    done = subprocess.run([*cmd, name], capture_output=True, text=True)
    if done.returncode != 0:
        raise StepFailed(f"useradd {name} failed: {done.stderr.strip()}")
    os.chmod(pwd.getpwnam(name).pw_dir, 0o700)  # useradd's HOME_MODE may be 0755 on some systems
    return True


def hand_to(path: Path, user: str, mode: int = 0o700) -> None:
    """Make ``path`` (a folder, created if missing) and everything in it belong to ``user``, the top ``mode``.

    Called after root wrote there (collect, grade, feedback), so that formgrader, which runs as the
    grader account, can read and write the gradebook and the submissions.
    """
    entry = pwd.getpwnam(user)
    path = Path(path)
    path.mkdir(parents=True, exist_ok=True)
    for folder, dirs, files in os.walk(path):
        for name in [*dirs, *files]:
            os.lchown(os.path.join(folder, name), entry.pw_uid, entry.pw_gid)
    os.chown(path, entry.pw_uid, entry.pw_gid)
    os.chmod(path, mode)


def check_runnable(python: str, user: str, module: str = "jupyterhub") -> None:
    """Raise :class:`StepFailed` unless ``user`` can run ``python`` and import ``module`` with it.

    The servers of the class run as their users: an environment made from a Python only root can
    run (a pyenv build under ``/root``, mode 0700) starts nothing for them.
    """
    done = subprocess.run(["runuser", "-u", user, "--", python, "-c", f"import {module}"], capture_output=True,
                          text=True, cwd="/", timeout=120)
    if done.returncode != 0:
        raise StepFailed(f"the Unix user {user} cannot run {python} with {module} ({done.stderr.strip()[-300:]}); "
                         f"the servers of the class run as their users: make the environments from a Python "
                         f"every user can run (e.g. PYTHON=/usr/bin/python3 make hub), installed where all may read")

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

__all__ = ["STAFF_GROUP", "check_runnable", "ensure_staff", "ensure_user", "hand_to", "open_answer_key_warning",
           "readable_by_others", "user_exists"]

STAFF_GROUP = "dyncourse-staff"
"""The Unix group of the instructors and the grader: the only accounts that may read the instructor side
(its environment holds the reference answers).  ``make hub`` gives that environment to this group."""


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
                         f"every user can run, where they may read (`make hub` makes them in /opt/dyncourse from "
                         f"the system's Python: scripts/hub-envs.sh)")


def ensure_staff(names, group: str = STAFF_GROUP) -> None:
    """Make the Unix group ``group`` (unless it exists) and add each of ``names`` to it."""
    import grp

    try:
        grp.getgrnam(group)
    except KeyError:
        done = subprocess.run(["groupadd", "--system", group], capture_output=True, text=True)
        if done.returncode != 0:
            raise StepFailed(f"groupadd {group} failed: {done.stderr.strip()}") from None
    members = set(grp.getgrnam(group).gr_mem)
    for name in names:
        if name not in members:
            done = subprocess.run(["usermod", "--append", "--groups", group, name], capture_output=True, text=True)
            if done.returncode != 0:
                raise StepFailed(f"usermod -aG {group} {name} failed: {done.stderr.strip()}")


def readable_by_others(paths, user: str = "nobody") -> list[str]:
    """Those of ``paths`` that ``user`` (an account of no group of the class) can read.

    The class's servers run on this machine as their students, and a student's account is such an
    account: whatever it may read, a student may read.
    """
    readable = []
    for path in paths:
        path = Path(path)
        test = ["test", "-r", str(path), "-a", "-x", str(path)] if path.is_dir() else ["test", "-r", str(path)]
        done = subprocess.run(["runuser", "-u", user, "--", *test], capture_output=True, cwd="/", timeout=60)
        if done.returncode == 0:
            readable.append(str(path))
    return readable


def open_answer_key_warning(readable: list[str]) -> str:
    """What to tell the instructor when the answer key can be read by every account (see :func:`readable_by_others`)."""
    return (f"WARNING: the reference answers or the course's source notebooks can be read by every user of this "
            f"machine, so by every student of the hub: {', '.join(readable)}. Install the instructor side where "
            f"only the instructors and the grader may read (`make hub` puts it and the course in "
            f"/opt/dyncourse/instructor and /opt/dyncourse/course, for the group {STAFF_GROUP} only), or close "
            f"those folders to other users")

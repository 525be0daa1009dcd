"""``dyncourse lab``: JupyterLab on the course, as a student or as an instructor.

Student view (default): the released notebooks, copied once into a working folder of the student's
own (``work/`` beside the course, or ``$DYNCOURSE_WORK``) so that releasing again never overwrites
their answers; nbgrader's instructor menus, sidebar and server extensions are switched off, its
*Validate* button stays.  Instructor view (``--instructor``): the source notebooks with nbgrader's
create-assignment tools and formgrader.
"""

from __future__ import annotations

import json
import os
import shutil
import socket
import sys
from pathlib import Path

from .nbgrader_course import COURSE_ROOT, PROJECT_ROOT, assignment_ids

__all__ = ["lab_command", "prepare_student_folder", "write_lab_config"]

_STUDENT_OFF_PLUGINS = (
    "@jupyter/nbgrader:menu",
    "@jupyter/nbgrader:create-assignment",
    "@jupyter/nbgrader:course-list",
    "@jupyter/nbgrader:assignment-list",
)
_ALWAYS_OFF_PLUGINS = ("@jupyterlab/apputils-extension:announcements",)
_STUDENT_OFF_SERVER = (
    "nbgrader.server_extensions.formgrader",
    "nbgrader.server_extensions.assignment_list",
    "nbgrader.server_extensions.course_list",
)


def prepare_student_folder(work: Path, root: Path = COURSE_ROOT) -> list[Path]:
    """Copy released notebooks into ``work/<assignment>/`` where they are not there yet."""
    release = Path(root) / "release"
    if not release.is_dir() or not any(release.iterdir()):
        from .release import release as do_release

        do_release(root=root)
    copied = []
    for assignment in assignment_ids(root):
        src = release / assignment
        if not src.is_dir():
            continue
        for f in sorted(src.rglob("*")):
            if f.is_file():
                dest = work / assignment / f.relative_to(src)
                if not dest.exists():
                    dest.parent.mkdir(parents=True, exist_ok=True)
                    shutil.copy(f, dest)
                    copied.append(dest)
    return copied


def write_lab_config(config_dir: Path, *, instructor: bool) -> Path:
    """Write a Jupyter config folder that shows the student's or the instructor's tools."""
    labconfig = config_dir / "labconfig"
    labconfig.mkdir(parents=True, exist_ok=True)
    off = list(_ALWAYS_OFF_PLUGINS) + ([] if instructor else list(_STUDENT_OFF_PLUGINS))
    (labconfig / "page_config.json").write_text(json.dumps({"disabledExtensions": {p: True for p in off}},
                                                           indent=1))
    extensions = {name: instructor for name in _STUDENT_OFF_SERVER}
    extensions["nbgrader.server_extensions.validate_assignment"] = True
    (config_dir / "jupyter_server_config.json").write_text(
        json.dumps({"ServerApp": {"jpserver_extensions": extensions}}, indent=1))
    return config_dir


def _free_port(preferred: int) -> int:
    for port in [preferred, *range(preferred + 1, preferred + 50), 0]:
        with socket.socket() as s:
            try:
                s.bind(("127.0.0.1", port))
            except OSError:
                continue
            return s.getsockname()[1]
    raise RuntimeError("no free port on 127.0.0.1")


def lab_command(*, instructor: bool = False, port: int = 8888, work: Path | None = None,
                dry_run: bool = False) -> list[str]:
    """Prepare the folders and start JupyterLab (or only return its command line with ``dry_run``)."""
    if instructor:
        root_dir = COURSE_ROOT
        config_dir = PROJECT_ROOT / ".jupyter" / "instructor"
    else:
        root_dir = Path(work or os.environ.get("DYNCOURSE_WORK") or PROJECT_ROOT / "work")
        root_dir.mkdir(parents=True, exist_ok=True)
        prepare_student_folder(root_dir)
        config_dir = PROJECT_ROOT / ".jupyter" / "student"
    write_lab_config(config_dir, instructor=instructor)
    port = _free_port(port)
    cmd = [sys.executable, "-m", "jupyterlab", "--no-browser", "--ServerApp.ip=127.0.0.1",
           f"--ServerApp.port={port}", f"--ServerApp.root_dir={root_dir}", "--ServerApp.token=",
           "--ServerApp.password=", "--ServerApp.disable_check_xsrf=False"]
    if dry_run:
        return cmd
    print(f"dyncourse lab ({'instructor' if instructor else 'student'} view) on {root_dir}")
    print(f"open http://127.0.0.1:{port}/lab   (Ctrl-C to stop)", flush=True)
    env = dict(os.environ, JUPYTER_CONFIG_DIR=str(config_dir))
    env.pop("MPLBACKEND", None)  # notebooks choose their own backend (ipympl for the widgets)
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env.get("PATH", "")
    os.chdir(root_dir)
    os.execvpe(cmd[0], cmd, env)
    return cmd  # not reached

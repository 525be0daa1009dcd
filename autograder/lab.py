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
from urllib.parse import quote

from .errors import NotFound, StepFailed
from .nbgrader_course import COURSE_ROOT, PROJECT_ROOT, assignment_ids

__all__ = ["first_notebook_url", "lab_command", "prepare_student_folder", "stale_releases", "write_lab_config"]

_STUDENT_OFF_PLUGINS = (
    "@jupyter/nbgrader:menu",
    "@jupyter/nbgrader:create-assignment",
    "@jupyter/nbgrader:formgrader",
    "@jupyter/nbgrader:course-list",
    "@jupyter/nbgrader:assignment-list",
)
_ALWAYS_OFF_PLUGINS = ("@jupyterlab/apputils-extension:announcements",)
_STUDENT_OFF_SERVER = (
    "nbgrader.server_extensions.formgrader",
    "nbgrader.server_extensions.assignment_list",
    "nbgrader.server_extensions.course_list",
)


def _files(folder: Path) -> list[Path]:
    """The files under ``folder``, without hidden ones (``.ipynb_checkpoints``, editor droppings)."""
    return [f for f in sorted(folder.rglob("*"))
            if f.is_file() and not any(part.startswith(".") for part in f.relative_to(folder).parts)]


def stale_releases(root: Path = COURSE_ROOT) -> list[str]:
    """The assignments with a source notebook that has no release yet or changed since its release."""
    stale = []
    for assignment in assignment_ids(root):
        source = Path(root) / "source" / assignment
        release = Path(root) / "release" / assignment
        for nb in (f for f in _files(source) if f.suffix == ".ipynb"):
            released = release / nb.relative_to(source)
            if not released.is_file() or released.stat().st_mtime < nb.stat().st_mtime:
                stale.append(assignment)
                break
    return stale


def prepare_student_folder(work: Path, root: Path = COURSE_ROOT) -> list[Path]:
    """Copy the released notebooks into ``work/<assignment>/`` where they are not there yet.

    Assignments that were never released, or whose source changed since, are released first.  A
    file already in ``work`` is never replaced: it holds the student's answers.

    Returns
    -------
    list of Path
        The files copied this time.
    """
    stale = stale_releases(root)
    if stale:
        from .release import release as do_release

        do_release(stale, root=root)
    release = Path(root) / "release"
    copied = []
    for assignment in assignment_ids(root):
        src = release / assignment
        if not src.is_dir():
            continue
        for f in _files(src):
            dest = Path(work) / assignment / f.relative_to(src)
            if not dest.exists():
                dest.parent.mkdir(parents=True, exist_ok=True)
                shutil.copy(f, dest)
                copied.append(dest)
    return copied


def write_lab_config(config_dir: Path, *, instructor: bool) -> Path:
    """Write a Jupyter config folder that shows the student's or the instructor's tools."""
    config_dir = Path(config_dir)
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


def first_notebook_url(work: Path) -> str:
    """The JupyterLab URL that opens the first assignment's notebook in ``work`` (``/lab`` if there is none)."""
    notebooks = sorted(p for p in Path(work).glob("*/*.ipynb") if not p.name.startswith("."))
    if not notebooks:
        return "/lab"
    return "/lab/tree/" + "/".join(quote(part) for part in notebooks[0].relative_to(work).parts)


def _free_port(preferred: int) -> int:
    for port in [preferred, *range(preferred + 1, preferred + 50), 0]:
        with socket.socket() as s:
            try:
                s.bind(("127.0.0.1", port))
            except OSError:
                continue
            return s.getsockname()[1]
    raise StepFailed("no free port on 127.0.0.1")


def lab_command(*, instructor: bool = False, port: int = 8888, work: Path | None = None,
                dry_run: bool = False, root: Path = COURSE_ROOT, config_dir: Path | None = None,
                student_env: Path | None = None) -> list[str]:
    """Prepare the folders and start JupyterLab (or only return its command line with ``dry_run``).

    Parameters
    ----------
    instructor : bool
        The instructor's view (source notebooks, formgrader) instead of the student's.
    port : int
        The port to try first; the next free one is taken when it is busy.
    work : path, optional
        The student's working folder (default ``$DYNCOURSE_WORK`` or ``work/`` in the project).
    dry_run : bool
        Prepare the folders and return the command instead of starting the server.
    root : path
        The nbgrader course root (default ``assignments/``).
    config_dir : path, optional
        The ``JUPYTER_CONFIG_DIR`` to write (default ``.jupyter/student`` or ``.jupyter/instructor``).
    student_env : path, optional
        A virtual environment holding only the student runtime (``pip install ./runtime[lab]``); the
        student view's server and kernels run from it, as on a student's own machine, so the notebooks
        cannot import the answer key.  Default: this environment.

    Returns
    -------
    list of str
        The command.  It is complete as it stands -- it goes through ``env`` to set the working
        directory (nbgrader reads ``nbgrader_config.py`` from there) and ``JUPYTER_CONFIG_DIR``
        (which decides the view) -- so the line ``--dry-run`` prints starts the same server.
    """
    view = "instructor" if instructor else "student"
    config_dir = Path(config_dir) if config_dir is not None else PROJECT_ROOT / ".jupyter" / view
    if instructor:
        root_dir = Path(root)
    else:
        root_dir = Path(work or os.environ.get("DYNCOURSE_WORK") or PROJECT_ROOT / "work")
        root_dir.mkdir(parents=True, exist_ok=True)
        prepare_student_folder(root_dir, root=root)
    root_dir = Path(root_dir).resolve()
    write_lab_config(config_dir, instructor=instructor)
    config_dir = config_dir.resolve()
    port = _free_port(port)
    python = sys.executable
    if student_env is not None and not instructor:
        python = str(Path(student_env).resolve() / "bin" / "python")
        if not Path(python).is_file():
            raise NotFound(f"no Python in the student environment {student_env} (make .venv-student)")
    # nbgrader runs `alembic` from PATH, and the notebooks choose their own matplotlib backend.
    bin_dir = str(Path(python).parent)
    path = os.environ.get("PATH", "")
    env_args = ["env", "-C", str(root_dir), "-u", "MPLBACKEND", f"JUPYTER_CONFIG_DIR={config_dir}"]
    if bin_dir not in path.split(os.pathsep)[:1]:
        env_args.append(f"PATH={bin_dir}{os.pathsep}{path}")
    root_flag = ["--allow-root"] if hasattr(os, "geteuid") and os.geteuid() == 0 else []
    start = "/lab" if instructor else first_notebook_url(root_dir)
    cmd = [*env_args, python, "-m", "jupyterlab", *root_flag, "--no-browser",
           "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}", f"--ServerApp.root_dir={root_dir}",
           "--ServerApp.token=", "--ServerApp.password=", f"--ServerApp.default_url={start}"]
    if dry_run:
        return cmd
    print(f"dyncourse lab ({view} view) on {root_dir}")
    print(f"open http://127.0.0.1:{port}{start}   (Ctrl-C to stop)", flush=True)
    if instructor:
        print(f"formgrader: http://127.0.0.1:{port}/formgrader", flush=True)
    os.execvp(cmd[0], cmd)
    return cmd  # not reached

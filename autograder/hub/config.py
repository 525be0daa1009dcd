"""The JupyterHub configuration of a class, generated from its settings.

Following nbgrader's "one class, multiple graders" set-up: formgrader is a hub-managed service,
``jupyterhub-singleuser`` run as the grader account on the grading folder, which only the hub group
``instructors`` may reach (the scope ``access:services!service=formgrader``).  Every user's own server
is spawned by ``LocalProcessSpawner`` as that user's Unix account; a student's runs from the students'
environment (the student runtime, JupyterLab, nbgrader's student tools) with formgrader and
create-assignment switched off, an instructor's from the instructors' one with all of nbgrader.
Both find the course id and the exchange in the Jupyter configuration folder of their group
(``JUPYTER_CONFIG_PATH``).

Logins: PAM, the accounts' own passwords (on 127.0.0.1 unless ``ip`` says otherwise; put TLS in
front for anything else), or a demo mode where everyone listed shares one fixed password.
"""

from __future__ import annotations

import json
import os
import secrets
from pathlib import Path

from .settings import HubSettings

__all__ = ["FORMGRADER", "ROSTER_SERVICE", "configure_hub", "write_hub_files", "write_jupyter_config"]

FORMGRADER = "formgrader"
"""Name of the formgrader service: ``/services/formgrader/``."""
ROSTER_SERVICE = "dyncourse-roster"
"""The service whose token ``dyncourse hub roster`` uses to change hub users and groups."""

_STUDENT_OFF_PLUGINS = ("@jupyter/nbgrader:create-assignment", "@jupyter/nbgrader:formgrader")
_INSTRUCTOR_ONLY_SERVER = ("nbgrader.server_extensions.formgrader",)
_EVERYONE_SERVER = ("nbgrader.server_extensions.assignment_list", "nbgrader.server_extensions.course_list",
                    "nbgrader.server_extensions.validate_assignment")
_CONFIG_MARK = "# written by `dyncourse hub start`"


def write_jupyter_config(settings: HubSettings, group: str) -> Path:
    """Write the Jupyter configuration folder of ``group``'s servers (``students`` or ``instructors``)."""
    instructor = group == "instructors"
    folder = settings.jupyter_dir(group)
    (folder / "labconfig").mkdir(parents=True, exist_ok=True)
    off = ["@jupyterlab/apputils-extension:announcements", *([] if instructor else _STUDENT_OFF_PLUGINS)]
    (folder / "labconfig" / "page_config.json").write_text(
        json.dumps({"disabledExtensions": {p: True for p in off}}, indent=1))
    extensions = {name: True for name in _EVERYONE_SERVER}
    extensions.update({name: instructor for name in _INSTRUCTOR_ONLY_SERVER})
    (folder / "jupyter_server_config.json").write_text(
        json.dumps({"ServerApp": {"jpserver_extensions": extensions}}, indent=1))
    (folder / "nbgrader_config.py").write_text(
        f"{_CONFIG_MARK}: the course and the exchange every {group[:-1]}'s nbgrader uses.\n"
        "c = get_config()  # noqa: F821\n"
        f"c.CourseDirectory.course_id = {settings.course_id!r}\n"
        f"c.Exchange.root = {str(settings.exchange)!r}\n")
    for path in [folder, *folder.rglob("*")]:
        os.chmod(path, 0o755 if path.is_dir() else 0o644)  # read by every user's server
    return folder


def _token(path: Path) -> str:
    if not path.exists():
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
        with os.fdopen(fd, "w") as fh:
            fh.write(secrets.token_hex(32))
    return path.read_text().strip()


def write_hub_files(settings: HubSettings) -> Path:
    """Write everything the hub reads: settings, Jupyter configurations, ``hub/jupyterhub_config.py``.

    Returns the JupyterHub configuration file (``jupyterhub -f FILE``).
    """
    settings.save()
    settings.hub_dir.mkdir(parents=True, exist_ok=True)
    os.chmod(settings.hub_dir, 0o700)  # database, cookie secret and the roster token: root's alone
    for group in ("students", "instructors"):
        write_jupyter_config(settings, group)
    _token(settings.hub_dir / "roster-token")
    path = settings.hub_dir / "jupyterhub_config.py"
    path.write_text(f"{_CONFIG_MARK} from {settings.state / 'hub.json'}; it rewrites this file.\n"
                    "from autograder.hub.config import configure_hub\n"
                    "from autograder.hub.settings import load_settings\n\n"
                    f"configure_hub(get_config(), load_settings({str(settings.state)!r}))  # noqa: F821\n")
    return path


def _bin(python: str, program: str) -> str:
    return str(Path(python).parent / program)


def _server_env(settings: HubSettings, group: str, python: str) -> dict:
    return {"JUPYTER_CONFIG_PATH": str(settings.jupyter_dir(group)),
            "PATH": f"{Path(python).parent}:/usr/local/bin:/usr/bin:/bin",  # nbgrader runs alembic from PATH
            "MPLBACKEND": ""}


def _pre_spawn(settings: HubSettings):
    def hook(spawner):
        groups = {g.name for g in spawner.user.groups}
        if "instructors" in groups:
            group, python = "instructors", settings.instructor_python
        elif "students" in groups:
            group, python = "students", settings.student_python
        else:
            raise RuntimeError(f"{spawner.user.name} is in neither group of the class: no server")
        spawner.cmd = [_bin(python, "jupyterhub-singleuser")]
        spawner.environment = {**spawner.environment, **_server_env(settings, group, python)}
    return hook


def configure_hub(c, settings: HubSettings):
    """Apply the class's settings to the JupyterHub configuration object ``c`` (see the module's description)."""
    hub = settings.hub_dir
    c.JupyterHub.ip = settings.ip
    c.JupyterHub.port = settings.port
    c.JupyterHub.hub_ip = "127.0.0.1"
    c.JupyterHub.hub_port = settings.hub_port
    c.ConfigurableHTTPProxy.api_url = f"http://127.0.0.1:{settings.proxy_api_port}"
    c.ConfigurableHTTPProxy.pid_file = str(hub / "proxy.pid")
    c.JupyterHub.db_url = f"sqlite:///{hub / 'jupyterhub.sqlite'}"
    c.JupyterHub.cookie_secret_file = str(hub / "cookie_secret")
    c.JupyterHub.pid_file = str(hub / "jupyterhub.pid")
    c.JupyterHub.cleanup_servers = False  # restarting the hub leaves everyone's server running, work and all

    students = settings.students()
    if settings.demo_password:
        c.JupyterHub.authenticator_class = "dummy"
        c.DummyAuthenticator.password = settings.demo_password
    else:
        c.JupyterHub.authenticator_class = "pam"
        c.PAMAuthenticator.open_sessions = False  # no systemd-logind session per server
    c.Authenticator.allowed_users = set(students) | set(settings.instructors)
    c.Authenticator.allow_existing_users = True  # the roster command adds and removes users through the API
    c.JupyterHub.load_groups = {"instructors": {"users": list(settings.instructors)},
                                "students": {"users": students}}

    c.JupyterHub.spawner_class = "jupyterhub.spawner.LocalProcessSpawner"
    c.Spawner.ip = "127.0.0.1"
    c.Spawner.default_url = "/lab"
    c.Spawner.start_timeout = 180  # a loaded 2-core server starts a Jupyter server in tens of seconds
    c.Spawner.http_timeout = 180
    c.Spawner.pre_spawn_hook = _pre_spawn(settings)

    grades = str(settings.grades)
    c.JupyterHub.services = [
        {"name": FORMGRADER, "url": f"http://127.0.0.1:{settings.formgrader_port}", "user": settings.grader,
         "cwd": grades, "oauth_no_confirm": True,
         "command": [_bin(settings.instructor_python, "jupyterhub-singleuser"), f"--ServerApp.root_dir={grades}"],
         "environment": {**_server_env(settings, "instructors", settings.instructor_python),
                         "JUPYTERHUB_DEFAULT_URL": "/formgrader"}},
        {"name": ROSTER_SERVICE, "api_token": _token(hub / "roster-token")},
    ]
    c.JupyterHub.load_roles = [
        {"name": "formgraders", "groups": ["instructors"],
         "scopes": [f"access:services!service={FORMGRADER}", "read:services", "list:services"]},
        {"name": ROSTER_SERVICE, "services": [ROSTER_SERVICE],
         "scopes": ["admin:users", "admin:groups", "admin:servers"]},
    ]
    return c

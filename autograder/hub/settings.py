"""The settings of a class on a hub, and the folders they name.

One state folder (default ``/srv/dyncourse``) holds everything of the class but the exchange:

* ``hub.json`` -- these settings;
* ``hub/`` -- JupyterHub's own files (configuration, database, cookie secret, service token); root only;
* ``jupyter/students``, ``jupyter/instructors`` -- the Jupyter configuration each group's servers read
  (``JUPYTER_CONFIG_PATH``): the course id, the exchange, which nbgrader tools are switched on;
* ``submitted/`` -- what ``dyncourse collect`` takes out of the exchange (nbgrader's layout);
* ``grades/`` -- the grading output folder (an nbgrader course root: gradebook, feedback) that
  formgrader opens.  The gradebook is SQLite there (``grades/gradebook.db``) unless ``db_url`` names
  another database (PostgreSQL, for many graders), recorded in ``grades/nbgrader_config.py`` (mode 0600).

``submitted/`` and ``grades/`` belong to the grader account, which formgrader runs as, and are closed
to everyone else (mode 0700): a student reads neither the gradebook nor anyone's submission there.
"""

from __future__ import annotations

import json
import os
import re
import sys
from dataclasses import asdict, dataclass, field
from pathlib import Path

from ..errors import CourseError
from ..nbgrader_course import COURSE_ID, COURSE_ROOT, db_url_for

__all__ = ["DEFAULT_EXCHANGE", "DEFAULT_STATE", "HubSettings", "check_username", "load_settings"]

DEFAULT_STATE = Path("/srv/dyncourse")
DEFAULT_EXCHANGE = Path("/srv/nbgrader/exchange")
_USERNAME = re.compile(r"^[a-z_][a-z0-9_-]{0,31}$")


def check_username(name: str) -> str:
    """``name`` if it can be a Unix login (and so a student id), else :class:`CourseError`.

    A student id is the student's Unix login: the exchange, the submission's owner, the hub user and
    the gradebook all use that one name.
    """
    if not isinstance(name, str) or not _USERNAME.match(name):
        raise CourseError(f"{name!r} cannot be a Unix login: use lowercase letters, digits, '_' and '-', "
                          "starting with a letter or '_', at most 32 characters")
    return name


@dataclass
class HubSettings:
    """What ``dyncourse hub`` needs to know about a class.

    Attributes
    ----------
    state : path
        The state folder (see the module's description).
    course : path
        The instructor's nbgrader course root, with ``source/<assignment>/``.
    exchange : path
        nbgrader's exchange root (``Exchange.root``).
    course_id : str
        nbgrader's course id.
    instructors : list of str
        Unix logins of the instructors (the hub group ``instructors``).
    grader : str
        The Unix account formgrader runs as, owner of ``submitted/`` and ``grades/``.
    ip, port : str, int
        Where the hub's proxy listens.
    hub_port, proxy_api_port, formgrader_port : int
        The hub's own, the proxy's API and formgrader's ports (on 127.0.0.1).
    demo_password : str
        Empty for PAM (the accounts' own passwords).  Otherwise every listed user logs in with this
        one password: a demonstration, never a class.
    instructor_python, student_python : str
        The interpreters of the instructors' and the students' environments (``jupyterhub-singleuser``
        runs from beside them).
    db_url : str
        The gradebook's SQLAlchemy URL; empty for SQLite in ``grades/``.  It may hold a password: this
        file (``hub.json``) and ``grades/nbgrader_config.py`` are closed to everyone else.
    staff_group : str
        The Unix group of the instructors and the grader, the only accounts that may read the instructor
        side (``make hub`` gives its environment and the course to this group).
    """

    state: Path = DEFAULT_STATE
    course: Path = COURSE_ROOT
    exchange: Path = DEFAULT_EXCHANGE
    course_id: str = COURSE_ID
    instructors: list[str] = field(default_factory=list)
    grader: str = f"grader-{COURSE_ID}"
    ip: str = "127.0.0.1"
    port: int = 8000
    hub_port: int = 8081
    proxy_api_port: int = 8001
    formgrader_port: int = 8082
    demo_password: str = ""
    instructor_python: str = sys.executable
    student_python: str = sys.executable
    db_url: str = ""
    staff_group: str = "dyncourse-staff"

    def __post_init__(self):
        self.state, self.course, self.exchange = Path(self.state), Path(self.course), Path(self.exchange)
        for name in [*self.instructors, self.grader]:
            check_username(name)

    @property
    def hub_dir(self) -> Path:
        return self.state / "hub"

    @property
    def submitted(self) -> Path:
        return self.state / "submitted"

    @property
    def grades(self) -> Path:
        return self.state / "grades"

    def jupyter_dir(self, group: str) -> Path:
        """The Jupyter configuration folder of the servers of ``group`` (``students`` or ``instructors``)."""
        return self.state / "jupyter" / group

    @property
    def gradebook(self) -> str:
        """The gradebook's URL: :attr:`db_url`, else SQLite in :attr:`grades`."""
        return self.db_url or db_url_for(self.grades)

    @property
    def roster_file(self) -> Path:
        return self.state / "roster.json"

    @property
    def url(self) -> str:
        return f"http://{self.ip}:{self.port}"

    def students(self) -> list[str]:
        """The student ids of the last roster (``roster.json``), sorted."""
        if not self.roster_file.is_file():
            return []
        return sorted(json.loads(self.roster_file.read_text())["students"])

    def save(self) -> Path:
        """Write ``STATE/hub.json``."""
        self.state.mkdir(parents=True, exist_ok=True)
        data = {k: str(v) if isinstance(v, Path) else v for k, v in asdict(self).items()}
        path = self.state / "hub.json"
        path.write_text(json.dumps(data, indent=1) + "\n")
        os.chmod(path, 0o600)  # the demo password, when there is one, is no one else's business
        return path


def load_settings(state: Path = DEFAULT_STATE) -> HubSettings:
    """The settings ``dyncourse hub start`` wrote into ``state``."""
    path = Path(state) / "hub.json"
    if not path.is_file():
        raise CourseError(f"no class in {state} (no hub.json): run `dyncourse hub start --state {state}` first")
    return HubSettings(**json.loads(path.read_text()))

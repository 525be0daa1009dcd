"""nbgrader glue: the course directory, its configuration and the API object.

The instructor's nbgrader course is ``assignments/`` (``source/<assignment>/*.ipynb``, ``release/``,
``gradebook.db``).  Grading runs write to an output folder that is itself an nbgrader course root,
so ``nbgrader formgrader``, ``nbgrader export`` and ``nbgrader generate_feedback`` work there as usual.
"""

from __future__ import annotations

import logging
import os
import sys
from pathlib import Path

from traitlets.config import Config

__all__ = ["COURSE_ID", "COURSE_ROOT", "api", "assignment_ids", "configure", "db_url_for"]

PROJECT_ROOT = Path(__file__).resolve().parent.parent
COURSE_ROOT = PROJECT_ROOT / "assignments"
COURSE_ID = "dyncourse"
CODE_STUB = "# YOUR CODE HERE\nraise NotImplementedError(\"write this function\")"

# nbgrader runs `alembic` from PATH to check the gradebook schema: make the environment's own one found.
_BIN = str(Path(sys.executable).parent)
if _BIN not in os.environ.get("PATH", "").split(os.pathsep):
    os.environ["PATH"] = _BIN + os.pathsep + os.environ.get("PATH", "")


def db_url_for(root: Path) -> str:
    """The default gradebook of a course root: SQLite in the root."""
    return f"sqlite:///{Path(root).resolve() / 'gradebook.db'}"


def configure(c: Config, root: Path, db_url: str | None = None) -> Config:
    """Apply dyncourse's nbgrader settings to ``c`` (also used by ``assignments/nbgrader_config.py``)."""
    c.CourseDirectory.root = str(Path(root).resolve())
    c.CourseDirectory.course_id = COURSE_ID
    c.CourseDirectory.db_url = db_url or db_url_for(root)
    c.ClearSolutions.code_stub = {"python": CODE_STUB}
    # Feedback must never show hidden test source: nbgrader only clears it when asked to.
    c.GenerateFeedback.preprocessors = [
        "nbgrader.preprocessors.GetGrades",
        "nbconvert.preprocessors.CSSHTMLHeaderPreprocessor",
        "nbgrader.preprocessors.ClearHiddenTests",
    ]
    c.Execute.timeout = 120
    c.Execute.extra_arguments = ["--InteractiveShell.xmode=Minimal"]
    c.Exchange.assignment_dir = str(Path(root).resolve())
    return c


def api(root: Path, db_url: str | None = None):
    """An ``NbGraderAPI`` on the course root ``root``."""
    from nbgrader.apps import NbGraderAPI
    from nbgrader.coursedir import CourseDirectory

    config = configure(Config(), root, db_url)
    coursedir = CourseDirectory(config=config)
    nb_api = NbGraderAPI(coursedir=coursedir, config=config)
    nb_api.log.setLevel(logging.WARNING)
    return nb_api


def assignment_ids(root: Path = COURSE_ROOT) -> list[str]:
    """The assignments of a course root, sorted (one folder each under ``source/``)."""
    source = Path(root) / "source"
    if not source.is_dir():
        return []
    return sorted(p.name for p in source.iterdir() if p.is_dir() and not p.name.startswith("."))

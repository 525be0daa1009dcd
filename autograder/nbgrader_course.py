"""nbgrader glue: the course directory, its configuration and the API object.

The instructor's nbgrader course is ``assignments/`` (``source/<assignment>/*.ipynb``, ``release/``,
``gradebook.db``).  Grading runs write to an output folder that is itself an nbgrader course root,
so ``nbgrader formgrader``, ``nbgrader export`` and ``nbgrader generate_feedback`` work there as usual.
"""

from __future__ import annotations

import functools
import logging
import os
import sys
from pathlib import Path

from traitlets.config import Config

__all__ = ["COURSE_ID", "COURSE_ROOT", "NBGRADER_EXPORT_CSV", "api", "assignment_ids", "configure", "configured_db_url",
           "db_url_for", "ensure_alembic", "gradebook_url", "open_gradebook", "write_output_config"]

PROJECT_ROOT = Path(__file__).resolve().parent.parent
COURSE_ROOT = Path(os.environ.get("DYNCOURSE_COURSE") or PROJECT_ROOT / "assignments").resolve()
"""The nbgrader course root (``source/``, ``release/``): ``$DYNCOURSE_COURSE``, else this checkout's
``assignments/``.  Commands take ``--course DIR`` as well, for an installed (non-editable) instructor side."""
COURSE_ID = "dyncourse"
CODE_STUB = "# YOUR CODE HERE\nraise NotImplementedError(\"write this function\")"
"""What nbgrader puts in place of each solution in the students' release (``ClearSolutions.code_stub``)."""
NBGRADER_EXPORT_CSV = "nbgrader-grades.csv"
"""Where ``nbgrader export`` writes in a grading output folder: ``grades.csv`` there is dyncourse's."""
_OUTPUT_CONFIG_MARK = "# nbgrader configuration written by `dyncourse grade`"



def ensure_alembic() -> None:
    """Put this environment's ``bin`` on ``PATH``, where nbgrader looks for ``alembic``; read the schema's head here.

    nbgrader runs the ``alembic`` program to check a gradebook's schema; from an environment that is
    not activated it would not be found.  A new gradebook only needs the newest revision of nbgrader's
    schema (``alembic heads``), which nbgrader asks a new ``alembic`` process for, about 3 s of a
    grading run; :func:`alembic_head` reads the same revision from nbgrader's migration scripts, in
    this process, once.  Called by whatever opens a gradebook or runs an nbgrader app, not at import,
    so that importing this module changes nothing.
    """
    bin_dir = str(Path(sys.executable).parent)
    if bin_dir not in os.environ.get("PATH", "").split(os.pathsep):
        os.environ["PATH"] = bin_dir + os.pathsep + os.environ.get("PATH", "")
    import nbgrader.api

    if getattr(nbgrader.api.get_alembic_version, "__module__", None) != __name__:
        nbgrader.api.get_alembic_version = alembic_head


@functools.cache
def alembic_head() -> str:
    """The newest revision of nbgrader's gradebook schema, as ``alembic heads`` prints it for nbgrader."""
    from alembic.config import Config as AlembicConfig
    from alembic.script import ScriptDirectory
    from nbgrader.dbutil import ALEMBIC_DIR

    config = AlembicConfig()
    config.set_main_option("script_location", ALEMBIC_DIR)
    return ScriptDirectory.from_config(config).get_current_head()


def open_gradebook(db_url: str):
    """nbgrader's ``Gradebook`` on ``db_url`` (with :func:`ensure_alembic` first).

    On PostgreSQL the opening holds :func:`autograder.gradebook_db.schema_lock`, so that graders that
    open a new database at once do not both create its tables.
    """
    from nbgrader.api import Gradebook

    from .gradebook_db import schema_lock

    ensure_alembic()
    with schema_lock(db_url):
        return Gradebook(db_url)


def db_url_for(root: Path) -> str:
    """The default gradebook of a course root: SQLite in the root."""
    return f"sqlite:///{Path(root).resolve() / 'gradebook.db'}"


def configured_db_url(root: Path) -> str | None:
    """The gradebook URL ``root/nbgrader_config.py`` sets, when it sets another than :func:`db_url_for`'s.

    ``dyncourse grade --db URL`` records the URL there (for formgrader and ``nbgrader`` run in ``root``),
    so later commands on the same folder use that gradebook without being told again.
    """
    path = Path(root) / "nbgrader_config.py"
    if not path.is_file():
        return None
    from traitlets.config.loader import PyFileConfigLoader

    try:
        config = PyFileConfigLoader(path.name, path=str(path.parent)).load_config()
    except Exception:  # noqa: BLE001 - a broken configuration is nbgrader's to report; ours is the default
        return None
    url = config.CourseDirectory.get("db_url") if "CourseDirectory" in config else None
    return url if isinstance(url, str) and url and url != db_url_for(root) else None


def gradebook_url(root: Path, db_url: str | None = None) -> str:
    """The gradebook of course root ``root``: ``db_url``, else ``$DYNCOURSE_DB_URL``, else what ``root``'s
    configuration sets (:func:`configured_db_url`), else SQLite in ``root``."""
    from .gradebook_db import DB_URL_VAR

    return db_url or os.environ.get(DB_URL_VAR) or configured_db_url(root) or db_url_for(root)


def configure(c: Config, root: Path, db_url: str | None = None) -> Config:
    """Apply dyncourse's nbgrader settings to ``c`` (also used by ``assignments/nbgrader_config.py``)."""
    ensure_alembic()  # the nbgrader app reading this configuration opens the gradebook next
    c.CourseDirectory.root = str(Path(root).resolve())
    c.CourseDirectory.course_id = COURSE_ID
    c.CourseDirectory.db_url = db_url or db_url_for(root)
    c.ClearSolutions.code_stub = {"python": CODE_STUB}
    # Feedback must never show hidden test source: nbgrader only clears it when asked to.
    c.GenerateFeedback.preprocessors = [
        "nbgrader.preprocessors.GetGrades",
        "nbconvert.preprocessors.CSSHTMLHeaderPreprocessor",
        "nbgrader.preprocessors.ClearHiddenTests",
        "autograder.grader_notes.ClearGraderNotes",  # model answers and rubrics are for graders only
    ]
    # A check cell's "(N points)" comment is written from its metadata at release (autograder.check_cells).
    from nbgrader.converters import GenerateAssignment

    from .check_cells import StampCheckCells

    nbgrader_steps = GenerateAssignment.class_traits()["preprocessors"].default()
    c.GenerateAssignment.preprocessors = [StampCheckCells, *nbgrader_steps]
    c.Execute.timeout = 120
    c.Execute.extra_arguments = ["--InteractiveShell.xmode=Minimal"]
    c.Exchange.assignment_dir = str(Path(root).resolve())
    return c


def write_output_config(out: Path, db_url: str | None = None) -> Path | None:
    """Write ``out/nbgrader_config.py`` for a grading output folder (unless the instructor wrote their own).

    With it, ``nbgrader export``, ``generate_feedback`` and ``formgrader`` run in ``out`` use dyncourse's
    settings (hidden tests cleared from feedback), and ``nbgrader export`` writes
    :data:`NBGRADER_EXPORT_CSV` instead of ``grades.csv``, which holds dyncourse's per-exercise rows.
    Returns the file, or ``None`` when a configuration of the instructor's own is left as it is.
    """
    path = Path(out) / "nbgrader_config.py"
    if path.exists() and not path.read_text(errors="replace").startswith(_OUTPUT_CONFIG_MARK):
        return None
    # The URL as given, password included (formgrader needs it): the file is the owner's alone (0600).
    db = "" if db_url is None or db_url == db_url_for(out) else f", db_url={db_url!r}"
    text = (f"{_OUTPUT_CONFIG_MARK} (it rewrites this file; delete the first line to keep your own edits).\n"
            "from pathlib import Path\n\n"
            "from autograder.nbgrader_course import configure\n\n"
            "c = get_config()  # noqa: F821 - provided by nbgrader's config loader\n"
            f"configure(c, Path(__file__).resolve().parent{db})\n"
            f"c.CsvExportPlugin.to = {NBGRADER_EXPORT_CSV!r}  # grades.csv here is dyncourse's\n")
    if not path.exists() or path.read_text(errors="replace") != text:
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)  # a database URL may hold a password
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)
    return path


FEEDBACK_TEMPLATE = "dyncourse_feedback"
"""The feedback page dyncourse writes: nbgrader's, with each exercise named in its contents list and its
formulas written as MathML (no MathJax, nothing loaded from the network)."""


def generate_feedback(root: Path, assignment: str, student: str, db_url: str | None = None) -> dict:
    """nbgrader's ``generate_feedback`` for one student, with the page template :data:`FEEDBACK_TEMPLATE`.

    ``NbGraderAPI.generate_feedback`` always sets nbgrader's own template, so the converter is run here
    the way that method runs it, with ours configured instead.  Only dyncourse's feedback runs use it:
    formgrader and a hand-run ``nbgrader generate_feedback`` keep nbgrader's pages.  The page's formulas
    are MathML written here (:mod:`autograder.feedback_math`), so it needs no script and no network.
    Without the template files (an installation that left them out) the page is nbgrader's.

    Returns
    -------
    dict
        nbgrader's result: ``success``, and ``error`` and ``log`` when there are any.
    """
    from nbgrader.converters import GenerateFeedback
    from nbgrader.utils import capture_log, temp_attrs

    nb_api = api(root, db_url)
    with temp_attrs(nb_api.coursedir, assignment_id=assignment, student_id=student):
        nb_api.config.merge(_feedback_config())  # read by the converter's __init__, which keeps a configured template
        app = GenerateFeedback(coursedir=nb_api.coursedir, parent=nb_api)
        app.force = True
        return capture_log(app)


def _feedback_config() -> Config:
    """The exporter settings of dyncourse's feedback pages (nbgrader's page where the template files are missing)."""
    import nbgrader

    ours = Path(__file__).resolve().parent / "templates"
    formgrader = Path(nbgrader.__file__).resolve().parent / "server_extensions" / "formgrader"
    c = Config()
    c.HTMLExporter.template_name = "feedback"
    # the page's stylesheet, where GenerateFeedback also puts it (so an exporter made without it finds it)
    c.HTMLExporter.extra_template_paths = [str(formgrader / "static" / "node_modules" / "bootstrap" / "dist" / "css")]
    if (ours / FEEDBACK_TEMPLATE / "index.html.j2").is_file():
        c.HTMLExporter.template_name = FEEDBACK_TEMPLATE
        c.HTMLExporter.extra_template_basedirs = [str(ours), str(formgrader / "templates")]
        # the template loads no MathJax: its markdown filter writes formulas as MathML
        c.HTMLExporter.filters = {"markdown2html": "autograder.feedback_math.markdown2html"}
        c.GenerateFeedback.exporter_class = "autograder.feedback_exporter.FeedbackExporter"
    return c


def warm_feedback(notebooks) -> float:
    """Render the released ``notebooks`` as feedback pages in this process, so that the pages made after it
    (here or in processes forked from here) find the templates compiled and the shared cells rendered.

    Only the instructor's release is rendered here: a student's text is rendered in a process with a
    deadline (:func:`autograder.grading.feedback.write_feedback`).  A release that does not render is
    left to the feedback processes, which report it.

    Returns
    -------
    float
        The seconds it took.
    """
    import time

    import nbformat

    t0 = time.monotonic()
    c = _feedback_config()
    if c.GenerateFeedback.get("exporter_class") is None:
        return 0.0  # nbgrader's own page: nothing of ours to fill
    from .feedback_exporter import FeedbackExporter

    exporter = FeedbackExporter(config=c)
    for path in notebooks:
        try:
            nb = nbformat.read(str(path), as_version=4)
            for cell in nb.cells:  # what nbgrader's GetGrades puts on a graded cell
                meta = cell.metadata.get("nbgrader", {})
                if "points" in meta:
                    meta.update(score=0.0, comment=None)
            resources = {"nbgrader": {"notebook": Path(path).stem, "score": 0.0, "max_score": 0.0,
                                      "late_penalty": 0.0}}
            exporter.from_notebook_node(nb, resources)
        except Exception:  # noqa: BLE001 - only a head start: the pages themselves are made and checked later
            pass
    return time.monotonic() - t0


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

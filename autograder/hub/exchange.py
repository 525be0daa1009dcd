"""nbgrader's exchange on one server: its folders, and releasing assignments and feedback to it.

The layout and modes are nbgrader's own (``nbgrader.exchange.default``): ``EXCHANGE/<course_id>/``
holds ``outbound/`` (released assignments, world-readable), ``inbound/`` (submissions: anyone may
create, nobody but root may list, mode 0733 with set-GID) and ``feedback/`` (mode 0711: a student
reaches only the page whose name is the hash of their own submission's secret).  Two additions, both
the sticky bit: on the exchange root, so that no student can rename or delete the course folder in a
folder everyone may write to, and on ``inbound/``, so that no student can remove or replace another's
submission even knowing its name.  Everything here is root's; the release commands run as root.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from traitlets.config import Config

from ..errors import StepFailed
from ..nbgrader_course import configure

__all__ = ["EXCHANGE_MODES", "prepare_exchange", "release_feedback", "release_to_exchange"]

EXCHANGE_MODES = {"": 0o1777, "outbound": 0o755, "inbound": 0o3733, "feedback": 0o711}
"""Mode of each folder of the exchange: the root (``""``), then ``<course_id>/...`` (the course folder 0755)."""


def prepare_exchange(root: Path, course_id: str) -> Path:
    """Create (or put right) the exchange folders of ``course_id`` under ``root``, owned by root.

    Returns the course's folder ``root/course_id``.
    """
    root = Path(root)
    root.mkdir(parents=True, exist_ok=True)
    os.chown(root, 0, 0)
    os.chmod(root, EXCHANGE_MODES[""])
    course = root / course_id
    course.mkdir(exist_ok=True)
    os.chown(course, 0, 0)
    os.chmod(course, 0o755)
    for name in ("outbound", "inbound", "feedback"):
        folder = course / name
        folder.mkdir(exist_ok=True)
        os.chown(folder, 0, 0)
        os.chmod(folder, EXCHANGE_MODES[name])  # mkdir's mode is cut by the umask: set it after
    return course


def _exchange_config(course_root: Path, exchange: Path, course_id: str) -> Config:
    c = configure(Config(), Path(course_root))
    c.CourseDirectory.course_id = course_id
    c.Exchange.root = str(exchange)
    return c


def _run(app_class, config: Config, **attrs) -> None:
    from nbgrader.coursedir import CourseDirectory
    from nbgrader.exchange import ExchangeError

    coursedir = CourseDirectory(config=config)
    for name, value in attrs.items():
        setattr(coursedir, name, value)
    app = app_class(coursedir=coursedir, config=config)
    try:
        app.start()
    except ExchangeError as exc:
        raise StepFailed(f"nbgrader {app_class.__name__}: {exc}") from exc


def release_to_exchange(assignment: str, course_root: Path, exchange: Path, course_id: str) -> Path:
    """``dyncourse release`` the assignment, then nbgrader's release_assignment of it to the exchange.

    Releasing again replaces the outbound copy (students who fetched keep theirs).  Returns the
    outbound folder.
    """
    from nbgrader.exchange.default.release_assignment import ExchangeReleaseAssignment

    from ..release import release

    release([assignment], root=Path(course_root))
    prepare_exchange(exchange, course_id)
    config = _exchange_config(course_root, exchange, course_id)
    config.ExchangeReleaseAssignment.force = True
    _run(ExchangeReleaseAssignment, config, assignment_id=assignment)
    return Path(exchange) / course_id / "outbound" / assignment


def release_feedback(assignment: str, grades: Path, submitted: Path, exchange: Path, course_id: str) -> list[str]:
    """Release the feedback pages ``dyncourse grade`` wrote in ``grades`` to the students, through the exchange.

    nbgrader names each released page after the hash of the submission's secret, which only the
    submitter's own copy holds; ``grade`` keeps the notebooks alone, so the secret and timestamp are
    put beside each page from the collected submission (``submitted/<student>/<assignment>/``).
    Returns the students whose feedback was released.
    """
    from nbgrader.exchange.default.release_feedback import ExchangeReleaseFeedback

    grades, submitted = Path(grades), Path(submitted)
    released = []
    for page_dir in sorted((grades / "feedback").glob(f"*/{assignment}")):
        student = page_dir.parent.name
        source = submitted / student / assignment
        if not (source / "submission_secret.txt").is_file() or not any(page_dir.glob("*.html")):
            continue  # graded from another folder than the exchange's: nothing a student could fetch
        for name in ("timestamp.txt", "submission_secret.txt"):
            shutil.copyfile(source / name, page_dir / name)
        released.append(student)
    if released:
        prepare_exchange(exchange, course_id)
        _run(ExchangeReleaseFeedback, _exchange_config(grades, exchange, course_id), assignment_id=assignment)
    return released

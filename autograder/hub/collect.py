"""``dyncourse collect``: submissions out of nbgrader's exchange, each attributed to its Unix owner.

nbgrader's submit names a submission ``<student_id>+<assignment>+<timestamp>+<random>`` in the
exchange's ``inbound/``, and takes the student id from ``--student`` when it is given, so any
student can name a submission after anyone; nbgrader's collect then files it under that name and
only warns.  Here the student id is the login of the folder's Unix owner, which only the kernel sets:
what the name claims is recorded, never believed.

For each student the latest submission is kept (nbgrader's ``timestamp.txt``, as its collect and its
late-penalty settings read it); a collected copy is replaced only by a later one.  ``timestamp.txt`` is
written by the student's own process, so it can lie: a submission that claims a time more than
:data:`BACKDATE_SLACK_SECONDS` before its files last changed (their status-change time, which only the
kernel sets) is dated by that change instead, and reported, so a backdated timestamp cannot dodge a
late penalty (and a submission edited in the exchange after it was collected counts as a new one).

Students submit while collect and grading run.  nbgrader's submit copies the notebooks into the
exchange first and writes ``timestamp.txt`` and ``submission_secret.txt`` last, so a folder without
its secret is still being written: it is left for the next collect.  A copy is made in a temporary
folder and renamed into place, so a grading run reads either the previous copy or the new one,
whole.  Nothing in the exchange is removed or changed.  Only regular files owned by the submitter
are copied, read without following symbolic links, so a submission cannot bring in a file its
owner could not read (collect runs as root).
"""

from __future__ import annotations

import os
import pwd
import shutil
import stat
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path

from ..errors import NotFound
from ..safe_text import printable_name

__all__ = ["Collected", "CollectReport", "Submission", "collect", "inbound_submissions"]

MAX_FILE_BYTES = 50 * 1024 * 1024
"""Larger files of a submission are left in the exchange (a notebook is far smaller)."""
BACKDATE_SLACK_SECONDS = 300
"""A ``timestamp.txt`` earlier than the submission's files by more than this is backdated: the files' time counts."""


@dataclass(frozen=True)
class Submission:
    """One folder of the exchange's ``inbound/``."""

    path: Path
    owner: str  # the login of the folder's Unix owner: the student id
    claimed: str  # the student id its name claims
    timestamp: datetime  # when it counts as submitted: its timestamp.txt, unless that is backdated
    changed: float  # the newest status change (ctime) of its files, which only the kernel sets
    claimed_time: datetime | None = None  # what a backdated timestamp.txt said

    @property
    def is_backdated(self) -> bool:
        return self.claimed_time is not None


@dataclass
class Collected:
    student: str
    submission: Submission
    replaced: bool  # a collected copy was there and this later one replaced it


@dataclass
class CollectReport:
    """What one collect did."""

    assignment: str
    collected: list[Collected] = field(default_factory=list)
    kept: list[str] = field(default_factory=list)  # students whose collected copy is already the latest
    in_progress: list[Submission] = field(default_factory=list)  # still being written: the next collect takes them
    impersonations: list[Submission] = field(default_factory=list)  # named after someone else than the owner
    backdated: list[Submission] = field(default_factory=list)
    refused: list[tuple[str, str]] = field(default_factory=list)  # (folder name, why)

    def summary(self) -> str:
        lines = [f"{self.assignment}: {len(self.collected)} collected, {len(self.kept)} unchanged, "
                 f"{len(self.refused)} refused"]
        for sub in self.in_progress:
            lines.append(f"  {sub.owner}'s submission {printable_name(sub.path.name)} is still being written: "
                         "collect again to take it")
        for sub in self.impersonations:
            lines.append(f"  warning: a submission named for {printable_name(sub.claimed)} belongs to the Unix user "
                         f"{sub.owner}: filed as {sub.owner}'s")
        for sub in self.backdated:
            lines.append(f"  warning: {sub.owner}'s submission says {sub.claimed_time:%Y-%m-%d %H:%M:%S} UTC, before "
                         f"its files were written: dated {sub.timestamp:%Y-%m-%d %H:%M:%S} UTC, when they were")
        for name, why in self.refused:
            lines.append(f"  refused {printable_name(name)}: {why}")
        return "\n".join(lines)


def _parse_timestamp(text: str) -> datetime | None:
    from nbgrader.utils import parse_utc

    try:
        value = parse_utc(text.strip())
    except Exception:  # noqa: BLE001 - dateutil raises several kinds on a student's text
        return None
    return value.replace(tzinfo=UTC) if value.tzinfo is None else value


def _read_small(path: Path, uid: int, limit: int = 4096) -> str | None:
    """The text of a regular file owned by ``uid``, not through a link; ``None`` otherwise."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
    except OSError:
        return None
    with os.fdopen(fd, "rb") as fh:
        st = os.fstat(fh.fileno())
        if not stat.S_ISREG(st.st_mode) or st.st_uid != uid:
            return None
        return fh.read(limit).decode("utf-8", "replace")


def _files(folder: Path, uid: int):
    """``(relative path, lstat)`` of the regular files under ``folder`` that ``uid`` owns, links not followed."""
    for top, dirs, files in os.walk(folder, followlinks=False):
        dirs[:] = [d for d in dirs if not os.path.islink(os.path.join(top, d))]
        for name in files:
            path = Path(top, name)
            st = os.lstat(path)
            if stat.S_ISREG(st.st_mode) and st.st_uid == uid and st.st_nlink == 1 and st.st_size <= MAX_FILE_BYTES:
                yield path.relative_to(folder), st


def inbound_submissions(inbound: Path, assignment: str) -> tuple[list[Submission], list[tuple[str, str]]]:
    """The submissions of ``assignment`` in ``inbound`` and the folders refused (name, why)."""
    found, refused = [], []
    for entry in sorted(os.scandir(inbound), key=lambda e: e.name):
        parts = entry.name.split("+")
        if len(parts) < 3 or parts[1] != assignment:
            continue
        st = os.lstat(entry.path)
        if not stat.S_ISDIR(st.st_mode):
            refused.append((entry.name, "not a folder"))
            continue
        try:
            owner = pwd.getpwuid(st.st_uid).pw_name
        except KeyError:
            refused.append((entry.name, f"its owner (uid {st.st_uid}) has no account"))
            continue
        folder = Path(entry.path)
        text = _read_small(folder / "timestamp.txt", st.st_uid)
        when = _parse_timestamp(text) if text is not None else None
        when = when or _parse_timestamp(parts[2])
        if when is None:
            refused.append((entry.name, "no timestamp nbgrader can read"))
            continue
        changed = max([st.st_ctime, *(s.st_ctime for _, s in _files(folder, st.st_uid))])
        claimed = None
        if when.timestamp() < changed - BACKDATE_SLACK_SECONDS:  # the kernel's time, not the student's word
            claimed, when = when, datetime.fromtimestamp(changed, UTC)
        found.append(Submission(folder, owner, parts[0], when, changed, claimed))
    return found, refused


def _collected_timestamp(folder: Path) -> datetime | None:
    try:
        return _parse_timestamp((folder / "timestamp.txt").read_text())
    except OSError:
        return None


def _complete(sub: Submission) -> bool:
    """Whether nbgrader's submit has finished writing ``sub`` (its secret, written last, is there)."""
    return _read_small(sub.path / "submission_secret.txt", sub.path.stat().st_uid) is not None


def _copy(sub: Submission, dest: Path) -> None:
    uid = sub.path.stat().st_uid
    tmp = dest.with_name(f".{dest.name}.collecting")
    if tmp.exists():
        shutil.rmtree(tmp)
    tmp.mkdir(parents=True)
    for rel, _ in _files(sub.path, uid):
        try:
            fd = os.open(sub.path / rel, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
        except OSError:
            continue
        with os.fdopen(fd, "rb") as src:
            if os.fstat(src.fileno()).st_uid != uid:  # swapped after the walk
                continue
            target = tmp / rel
            target.parent.mkdir(parents=True, exist_ok=True)
            with open(target, "wb") as out:
                shutil.copyfileobj(src, out)
    # the timestamp collect judged by, in nbgrader's format (its autograde reads it for lateness)
    (tmp / "timestamp.txt").write_text(sub.timestamp.strftime("%Y-%m-%d %H:%M:%S.%f %Z"))
    old = dest.with_name(f".{dest.name}.replaced")
    if old.exists():
        shutil.rmtree(old)
    if dest.exists():
        dest.rename(old)  # two renames: a grading run listing the folder finds it missing for an instant at most
    tmp.rename(dest)
    if old.exists():
        shutil.rmtree(old)


def collect(assignment: str, exchange: Path, course_id: str, dest: Path, *,
            students: set[str] | None = None) -> CollectReport:
    """Collect the latest submission of ``assignment`` of each student into ``dest/<student>/<assignment>/``.

    Parameters
    ----------
    assignment : str
    exchange : path
        nbgrader's exchange root (``Exchange.root``).
    course_id : str
    dest : path
        The submissions folder ``dyncourse grade --submissions`` reads (nbgrader's layout).
    students : set of str, optional
        The roster: a submission whose owner is not on it is refused.  Default: every owner.

    Returns
    -------
    CollectReport
    """
    inbound = Path(exchange) / course_id / "inbound"
    if not inbound.is_dir():
        raise NotFound(f"no exchange inbound folder {inbound}: release an assignment first")
    report = CollectReport(assignment)
    found, report.refused = inbound_submissions(inbound, assignment)
    latest: dict[str, Submission] = {}
    for sub in found:
        if students is not None and sub.owner not in students:
            report.refused.append((sub.path.name, f"its owner {sub.owner} is not on the roster"))
            continue
        if not _complete(sub):
            report.in_progress.append(sub)
            continue
        if sub.claimed != sub.owner:
            report.impersonations.append(sub)
        if sub.is_backdated:
            report.backdated.append(sub)
        best = latest.get(sub.owner)
        if best is None or (sub.timestamp, sub.changed) > (best.timestamp, best.changed):
            latest[sub.owner] = sub
    for student, sub in sorted(latest.items()):
        target = Path(dest) / student / assignment
        have = _collected_timestamp(target) if target.is_dir() else None
        if have is not None and have >= sub.timestamp:
            report.kept.append(student)
            continue
        _copy(sub, target)
        report.collected.append(Collected(student, sub, replaced=have is not None))
    return report

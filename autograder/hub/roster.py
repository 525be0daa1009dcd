"""The class roster: a CSV of ``student_id,name,email`` turned into accounts, hub users and gradebook students.

Applying a roster is a plan (:func:`plan_roster`, pure, so it is tested without root) carried out in
three places: Unix accounts (created when missing, never deleted), the hub (users and the group
``students``; a dropped student loses the hub user and the group, which stops their logins), and the
gradebook (every student on a roster is added or updated there; nobody is ever removed from it, so
grades stay).  Nobody's home, work or submission is deleted: a student who comes back finds them.
"""

from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import CourseError
from .settings import check_username

__all__ = ["RosterEntry", "RosterPlan", "plan_roster", "read_roster", "write_roster_state"]

COLUMNS = ("student_id", "name", "email")


@dataclass(frozen=True)
class RosterEntry:
    student_id: str
    name: str = ""
    email: str = ""

    @property
    def first_last(self) -> tuple[str, str]:
        """``(first_name, last_name)`` for the gradebook: the last word of the name is the last name."""
        words = self.name.split()
        if len(words) < 2:
            return (self.name.strip(), "")
        return (" ".join(words[:-1]), words[-1])


def read_roster(text: str) -> list[RosterEntry]:
    """The entries of a roster CSV (a header with ``student_id``; ``name`` and ``email`` optional).

    Raises :class:`CourseError` for a missing column, an id that cannot be a Unix login, or an id twice.
    """
    reader = csv.DictReader(io.StringIO(text.lstrip("\ufeff")))
    header = [h.strip() for h in reader.fieldnames or []]
    if "student_id" not in header:
        raise CourseError(f"the roster has no student_id column (its header: {', '.join(header) or 'none'}); "
                          f"expected {','.join(COLUMNS)}")
    entries, seen = [], set()
    for line, row in enumerate(reader, start=2):
        row = {(k or "").strip(): (v or "").strip() for k, v in row.items()}
        if not any(row.values()):
            continue
        sid = row.get("student_id", "")
        try:
            check_username(sid)
        except CourseError as exc:
            raise CourseError(f"roster line {line}: {exc}") from None
        if sid in seen:
            raise CourseError(f"roster line {line}: {sid} is listed twice")
        seen.add(sid)
        entries.append(RosterEntry(sid, row.get("name", ""), row.get("email", "")))
    return entries


@dataclass
class RosterPlan:
    """What applying a roster changes, given who is in the class now."""

    add: list[str] = field(default_factory=list)  # new students: account, hub user, group, gradebook
    keep: list[str] = field(default_factory=list)  # still on the roster (their gradebook record is updated)
    drop: list[str] = field(default_factory=list)  # no longer listed: out of the hub and the group only
    conflicts: list[str] = field(default_factory=list)  # listed but an instructor or the grader account


def plan_roster(entries: list[RosterEntry], current: set[str] | list[str], *,
                reserved: set[str] | list[str] = ()) -> RosterPlan:
    """Compare the roster with the current students.

    Parameters
    ----------
    entries : list of RosterEntry
    current : set of str
        The students of the class now (the group ``students``, or the last roster applied).
    reserved : set of str
        Logins that cannot be students (the instructors, the grader account).
    """
    wanted = [e.student_id for e in entries]
    plan = RosterPlan()
    plan.conflicts = sorted(set(wanted) & set(reserved))
    for sid in wanted:
        if sid in plan.conflicts:
            continue
        (plan.keep if sid in current else plan.add).append(sid)
    plan.drop = sorted(set(current) - set(wanted))
    return plan


def write_roster_state(path: Path, entries: list[RosterEntry], plan: RosterPlan) -> None:
    """Record the applied roster (``roster.json``): the hub's configuration reads its students at start."""
    students = sorted(set(plan.add) | set(plan.keep))
    data = {"students": students,
            "entries": {e.student_id: {"name": e.name, "email": e.email} for e in entries if e.student_id in students}}
    Path(path).write_text(json.dumps(data, indent=1) + "\n")

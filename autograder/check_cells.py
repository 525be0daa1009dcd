"""Check cells at release: their points comment, written from their metadata, and what they may hold.

The points of an auto-graded exercise are the instructor's, set in the source notebook's nbgrader
metadata (``points`` of the check cell ``test_<function>``, as create-assignment writes it).  At release
:class:`StampCheckCells` writes the check cell's "# Checks f (N points)" comment from that metadata, and
refuses a check cell that holds more than its check call: the sealed grader never runs a check cell's
code, so an ``assert`` typed there, in a hidden-test region or not, would be silently ignored.
"""

from __future__ import annotations

import re

from nbconvert.preprocessors import Preprocessor
from traitlets import Bool

from .errors import CourseError

__all__ = ["CHECK_PREFIX", "CheckCellError", "StampCheckCells", "check_cell_problem", "points_comment",
           "without_points_comment"]

CHECK_PREFIX = "test_"
_COMMENT = re.compile(r"^# Checks (?P<fn>\w+) \((?P<pts>[^)\n]*)\)(?P<rest>[^\n]*)$")
_HIDDEN = re.compile(r"^[ \t]*### BEGIN HIDDEN TESTS[ \t]*$.*?^[ \t]*### END HIDDEN TESTS[ \t]*$", re.M | re.S)


class CheckCellError(CourseError):
    """A check cell of a source notebook that the grader could not honour."""


def points_comment(function: str, points: float) -> str:
    """The first line of a check cell, generated from its points."""
    return f"# Checks {function} ({points:g} points): the same checks the autograder runs."


def without_points_comment(source: str) -> str:
    """``source`` with the points of its generated comment line taken out (for comparing releases)."""
    lines = source.split("\n")
    if lines and (m := _COMMENT.match(lines[0])):
        lines[0] = f"# Checks {m['fn']}{m['rest']}"
    return "\n".join(lines).rstrip()


def check_cell_problem(cell) -> str | None:
    """Why the check cell ``cell`` cannot be released as it is, or ``None`` when it can.

    A check cell holds ``from dyncourse import check`` and ``check("f", f)``, and besides
    them only comments (its generated points comment among them, and comments in an nbgrader
    hidden-test region); its points are positive.  A hidden test is code the grader would ignore like any
    other: the sealed grader judges by the exercise's declaration and never runs a check cell.
    """
    meta = cell.metadata.get("nbgrader", {})
    gid = meta.get("grade_id", "")
    function = gid[len(CHECK_PREFIX):]
    where = f"check cell {gid}"
    points = meta.get("points")
    if isinstance(points, bool) or not isinstance(points, (int, float)) or not points > 0:
        return f"{where} has points {points!r}; set a positive number in its nbgrader metadata"
    allowed = {"from dyncourse import check", f'check("{function}", {function})',
               f"check('{function}', {function})"}
    body, hidden = cell.source, "\n".join(m.group(0) for m in _HIDDEN.finditer(cell.source))
    # comments run nowhere and cost nothing; any other statement would be silently ignored by the grader,
    # a hidden test as well: nbgrader strips the region from the release and the grader never runs it
    extra = [line for line in _HIDDEN.sub("", body).split("\n")
             if line.strip() and not line.strip().startswith("#") and line.strip() not in allowed]
    extra += [f"in its hidden-test region: {line.strip()}" for line in hidden.split("\n")
              if line.strip() and not line.strip().startswith("#")]
    if f'check("{function}", {function})' not in body and f"check('{function}', {function})" not in body:
        extra.insert(0, f'(the call check("{function}", {function}) is missing)')
    if extra:
        return (f"{where} holds code other than its check call: {extra[0].strip()[:80]!r}. The grader never "
                "runs a check cell's code (student code is graded sealed, by the exercise's declaration), so "
                "this would be ignored: put extra tests in the exercise's declaration in autograder/exercises/ "
                "(its cases, groups and rubric), or remove them, and leave the cell as the check call")
    return None


class StampCheckCells(Preprocessor):
    """Release step: write each check cell's points comment from its metadata; refuse a bad check cell.

    Runs before nbgrader's own preprocessors (so checksums and the gradebook see the stamped cell);
    configured in :func:`autograder.nbgrader_course.configure`, so ``dyncourse release``, grading and
    formgrader's "Generate" all do it.
    """

    enabled = Bool(True)  # nbconvert registers preprocessors disabled unless they say otherwise

    def preprocess_cell(self, cell, resources, index):
        """Stamp or refuse one cell (only auto-graded check cells ``test_<function>``)."""
        meta = cell.metadata.get("nbgrader", {})
        if not isinstance(meta, dict):
            return cell, resources  # nbgrader's CheckCellMetadata reports it
        gid = str(meta.get("grade_id", ""))
        if cell.cell_type != "code" or not meta.get("grade") or meta.get("solution") \
                or not gid.startswith(CHECK_PREFIX):
            return cell, resources
        problem = check_cell_problem(cell)
        if problem:
            raise CheckCellError(f"{resources.get('unique_key', 'notebook')}: {problem}")
        lines = cell.source.split("\n")
        comment = points_comment(gid[len(CHECK_PREFIX):], float(meta["points"]))
        if _COMMENT.match(lines[0]):
            lines[0] = comment
        else:
            lines.insert(0, comment)
        cell.source = "\n".join(lines)
        return cell, resources

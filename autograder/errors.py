"""The errors a user can fix: the ``dyncourse`` command prints them on one line and exits 2.

Anything else that escapes a command is a bug and keeps its traceback.  Each class also derives from
the built-in error it refines, so ``except ValueError`` and the like keep working.
"""

from __future__ import annotations

__all__ = ["CourseError", "DyncourseError", "NotFound", "StepFailed", "UnknownName"]


class DyncourseError(Exception):
    """A problem in the course, its declarations or the command's arguments, said in the user's terms."""


class CourseError(DyncourseError, ValueError):
    """A declaration, notebook or argument that cannot be used as it stands."""


class NotFound(DyncourseError, FileNotFoundError):
    """A course folder, assignment source or environment that is not where it was looked for."""


class UnknownName(DyncourseError, KeyError):
    """A name (an exercise, an assignment) that the course does not have."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else ""


class StepFailed(DyncourseError, RuntimeError):
    """An nbgrader step (generating a release) or a resource (a free port) that failed, with its log."""

"""``dyncourse release``: nbgrader ``generate_assignment`` on the course, into ``release/<assignment>/``."""

from __future__ import annotations

from pathlib import Path

from .nbgrader_course import COURSE_ROOT, api, assignment_ids

__all__ = ["release"]


def release(assignments=None, root: Path = COURSE_ROOT, db_url: str | None = None) -> list[Path]:
    """Release ``assignments`` (all when none is named); returns the release folders.

    Raises
    ------
    KeyError
        For an assignment that has no source folder.
    RuntimeError
        When nbgrader fails; the message carries nbgrader's log.
    """
    known = assignment_ids(root)
    chosen = list(assignments) if assignments else known
    unknown = [a for a in chosen if a not in known]
    if unknown:
        raise KeyError(f"no source for {', '.join(unknown)}; the course has: {', '.join(known) or 'nothing'}")
    nb_api = api(root, db_url)
    out = []
    for assignment in chosen:
        result = nb_api.generate_assignment(assignment, force=True, create=True)
        if not result.get("success"):
            raise RuntimeError(f"releasing {assignment} failed:\n{result.get('log', '')}\n{result.get('error', '')}")
        out.append(Path(root) / "release" / assignment)
    return out

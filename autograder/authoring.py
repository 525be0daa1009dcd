"""Writing source notebooks: nbgrader solution, check, written-answer and plain cells, and the file itself.

Used to write the course's source notebooks and, in the tests, notebooks made on the fly.  Cell
ids are derived from the content's role so that rewriting a notebook gives the same file.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

from .errors import CourseError

__all__ = [
    "check_cell",
    "code",
    "manual_answer",
    "markdown",
    "notebook",
    "solution",
    "write_notebook",
]

SKIP_TAG = "dyncourse:skip"
"""Tag for demonstration cells (widgets, long runs) that the sealed grader does not execute."""


def _nbgrader(grade_id: str, *, grade: bool, solution: bool, locked: bool, points: float | None = None,
              task: bool = False) -> dict:
    meta = {"grade": grade, "grade_id": grade_id, "locked": locked, "schema_version": 3,
            "solution": solution, "task": task}
    if points is not None:
        meta["points"] = points
    return meta


def _cell_id(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9-]", "-", text)[:64]


def _content_id(prefix: str, text: str) -> str:
    # Stable across rewrites (nbformat would draw a random id); unique enough within a notebook.
    return f"{prefix}-{hashlib.sha1(text.encode()).hexdigest()[:10]}"


def markdown(text: str, *, cell_id: str | None = None):
    """A plain markdown cell."""
    cell = new_markdown_cell(text.strip("\n"))
    cell.id = _cell_id(cell_id) if cell_id else _content_id("md", cell.source)
    return cell


def code(source: str, *, skip: bool = False, locked_id: str | None = None, cell_id: str | None = None):
    """A plain code cell; ``skip`` tags it as demonstration-only; ``locked_id`` makes it read-only."""
    cell = new_code_cell(source.strip("\n"))
    if skip:
        cell.metadata["tags"] = [SKIP_TAG]
    if locked_id:
        cell.metadata["nbgrader"] = _nbgrader(locked_id, grade=False, solution=False, locked=True)
        cell.metadata["deletable"] = False
        cell.metadata["editable"] = False
    cell.id = _cell_id(cell_id or locked_id) if (cell_id or locked_id) else _content_id("code", cell.source)
    return cell


def solution(function: str, source: str):
    """The cell where the student writes ``function``; its ``def`` line stays visible.

    ``source`` must contain ``### BEGIN SOLUTION`` / ``### END SOLUTION`` around the body only.
    """
    if "### BEGIN SOLUTION" not in source or f"def {function}(" not in source:
        raise CourseError(f"solution cell for {function} needs its def line and BEGIN/END SOLUTION markers")
    before = source.split("### BEGIN SOLUTION")[0]
    if f"def {function}(" not in before:
        raise CourseError(f"the def line of {function} must stay outside the solution markers")
    cell = new_code_cell(source.strip("\n"))
    cell.metadata["nbgrader"] = _nbgrader(f"solution_{function}", grade=False, solution=True, locked=False)
    cell.id = _cell_id(f"solution_{function}")
    return cell


def check_cell(function: str, points: float):
    """The locked, graded cell that checks ``function`` (formative in the kernel, sealed when graded)."""
    src = (
        f"# Checks {function} ({points:g} points): the same checks the autograder runs.\n"
        "from dyncourse import check\n"
        f'check("{function}", {function})'
    )
    cell = new_code_cell(src)
    cell.metadata["nbgrader"] = _nbgrader(f"test_{function}", grade=True, solution=False, locked=True,
                                          points=points)
    cell.metadata["deletable"] = False
    cell.metadata["editable"] = False
    cell.id = _cell_id(f"test_{function}")
    return cell


def manual_answer(answer_id: str, points: float, placeholder: str = "YOUR ANSWER HERE"):
    """A written-answer cell, graded by a person in formgrader."""
    cell = new_markdown_cell(placeholder)
    cell.metadata["nbgrader"] = _nbgrader(answer_id, grade=True, solution=True, locked=False, points=points)
    cell.id = _cell_id(answer_id)
    return cell


def notebook(cells) -> nbformat.NotebookNode:
    """A Python 3 notebook of ``cells``."""
    nb = new_notebook(cells=list(cells))
    nb.metadata["kernelspec"] = {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}
    nb.metadata["language_info"] = {"name": "python"}
    return nb


def write_notebook(nb, path: Path) -> None:
    """Write ``nb`` with cleared outputs and nbformat's stable formatting (reviewable in a diff)."""
    for cell in nb.cells:
        if cell.cell_type == "code":
            cell.outputs = []
            cell.execution_count = None
    seen: dict[str, int] = {}
    for cell in nb.cells:
        n = seen.get(cell.id, 0)
        seen[cell.id] = n + 1
        if n:
            cell.id = f"{cell.id[:60]}-{n}"
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.validate(nb)
    path.write_text(nbformat.writes(nb) + "\n", encoding="utf-8")

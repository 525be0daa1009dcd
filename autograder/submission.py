"""Reading a submitted notebook against the released one: what to run, what was tampered with.

Only the released notebook is trusted.  From a submission we take the student's code cells (never
the test cells, whose source is the release's) and we check the graded cells: each must be present
exactly once, and a written answer must still be a cell of its kind.  A missing or duplicated graded
cell, or a written answer turned into another kind of cell, is ``tampered`` for the exercise it
touches, and that exercise scores zero.

Edits of what the release locks are neutralised instead, as nbgrader's ``OverwriteCells`` does: the
release's cell, source, grading metadata or points are put back and the fact is reported in
:attr:`Inspection.restored`.  They never earn anything (a check cell is never run: the grader judges
the student's function from outside) and on their own they cost nothing.  This covers a submission
made on an earlier release, whose points differ from today's.  A check cell's generated
"(N points)" comment is not compared.
"""

from __future__ import annotations

import errno
import json
import os
import stat
from dataclasses import dataclass, field
from pathlib import Path

import nbformat

from .authoring import SKIP_TAG
from .check_cells import without_points_comment
from .safe_text import scrub_surrogates

__all__ = ["GradedCell", "Inspection", "SubmissionError", "inspect", "read_notebook", "read_submitted_file",
           "released_layout"]

MAX_NOTEBOOK_BYTES = 64 * 1024**2


class SubmissionError(Exception):
    """The notebook cannot be graded at all; ``status`` and a one-line reason."""

    def __init__(self, status: str, message: str):
        super().__init__(message)
        self.status = status
        self.message = message


@dataclass(frozen=True)
class GradedCell:
    """A graded cell of the released notebook."""

    grade_id: str
    cell_type: str
    source: str
    points: float
    manual: bool


def read_submitted_file(path: Path) -> bytes:
    """The bytes of a submitted file, read from what was checked.

    Opened without following a symbolic link (a link swapped in after the checks in
    :func:`read_notebook` is refused, not followed), nor blocking on a FIFO; a hard link to a file
    that the owner of the submission folder does not own (another student's notebook, the source
    notebook) is refused.
    """
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC)
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise SubmissionError("error", f"{path.name} is a symbolic link, not a notebook file") from None
        if exc.errno == errno.ENOENT:
            raise SubmissionError("missing", f"{path.name} was not submitted") from None
        raise SubmissionError("error", f"{path.name} could not be opened ({exc.strerror})") from None
    if not stat.S_ISREG(os.fstat(fd).st_mode):  # checked before fdopen, which refuses a directory itself
        os.close(fd)
        raise SubmissionError("error", f"{path.name} is not a regular file")
    with os.fdopen(fd, "rb") as fh:
        st = os.fstat(fh.fileno())
        if st.st_nlink > 1 and st.st_uid != os.stat(path.parent, follow_symlinks=False).st_uid:
            raise SubmissionError("error", f"{path.name} is a hard link to a file the submitter does not own; "
                                           "submit a copy of the notebook")
        raw = fh.read(MAX_NOTEBOOK_BYTES + 1)
    if len(raw) > MAX_NOTEBOOK_BYTES:
        raise SubmissionError("error", f"{path.name} is over the 64 MiB limit")
    return raw


def read_notebook(path: Path) -> nbformat.NotebookNode:
    """Read a submitted notebook, or raise :class:`SubmissionError` saying plainly why not."""
    path = Path(path)
    if path.is_symlink():
        raise SubmissionError("error", f"{path.name} is a symbolic link, not a notebook file")
    if not path.exists():
        raise SubmissionError("missing", f"{path.name} was not submitted")
    if not path.is_file():
        raise SubmissionError("error", f"{path.name} is not a regular file")
    size = path.stat().st_size
    if size > MAX_NOTEBOOK_BYTES:
        raise SubmissionError("error", f"{path.name} is {size / 1024**2:.0f} MiB, over the 64 MiB limit")
    raw = read_submitted_file(path)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise SubmissionError("error", f"{path.name} is not UTF-8 text (byte {exc.start})") from None
    try:
        data = json.loads(text)
    except ValueError as exc:
        raise SubmissionError("error", f"{path.name} is not valid JSON ({exc})") from None
    except RecursionError:
        raise SubmissionError("error", f"{path.name} is not a notebook (JSON nested too deeply)") from None
    if "\\ud" in text or "\\uD" in text:  # only a \\uXXXX escape brings in a lone surrogate: UTF-8 has none
        data = _without_surrogates(data)
    major = data.get("nbformat") if isinstance(data, dict) else None
    if major is not None and major != 4:  # an old notebook has worksheets, not cells: say which it is
        raise SubmissionError("error", f"{path.name} has nbformat version {major!r}; version 4 is required")
    if not isinstance(data, dict) or not isinstance(data.get("cells"), list):
        raise SubmissionError("error", f"{path.name} is not a notebook (no list of cells)")
    if major != 4:
        raise SubmissionError("error", f"{path.name} has nbformat version {major!r}; version 4 is required")
    try:
        nb = nbformat.from_dict(data)
        for cell in nb.cells:
            if not isinstance(cell, dict):
                raise ValueError("a cell is not a JSON object")
            source = cell.get("source", "")
            if not isinstance(source, str):
                if not isinstance(source, list) or not all(isinstance(s, str) for s in source):
                    raise ValueError("a cell's source is not text")
                source = "".join(source)
            cell["source"] = source
            if cell.get("cell_type") not in ("code", "markdown", "raw"):
                raise ValueError(f"unknown cell type {cell.get('cell_type')!r}")
            # Hand-edited metadata of the wrong shape is dropped: graded cells then show as tampered.
            if not isinstance(cell.get("metadata"), dict):
                cell["metadata"] = nbformat.NotebookNode()
            if "nbgrader" in cell.metadata and not isinstance(cell.metadata["nbgrader"], dict):
                del cell.metadata["nbgrader"]
            if cell.cell_type == "code":
                cell["outputs"] = []  # never read; dropping them keeps huge outputs out of the pipeline
        if not isinstance(nb.get("metadata"), dict):
            nb["metadata"] = nbformat.NotebookNode()
    except Exception as exc:
        raise SubmissionError("error", f"{path.name} has malformed cells ({exc})") from None
    return nb


def _without_surrogates(data):
    """``data`` (parsed JSON) with lone surrogates in its strings and keys replaced by U+FFFD.

    JSON may escape a lone surrogate (``"\\udcff"``); such a string can be neither compiled nor
    written as UTF-8, so it would break the grader far from here.  Walked without recursion (the
    nesting depth is the submission's choice).
    """
    def fix(value):
        return scrub_surrogates(value) if isinstance(value, str) else value

    root = [fix(data)]
    stack = [(root, 0)] if isinstance(root[0], (dict, list)) else []
    while stack:
        parent, key = stack.pop()
        node = parent[key]
        if isinstance(node, dict):
            for k in list(node):
                v = node.pop(k) if fix(k) != k else node[k]
                node[fix(k)] = fix(v)
            items = node.keys()
        else:
            for i, v in enumerate(node):
                node[i] = fix(v)
            items = range(len(node))
        stack.extend((node, k) for k in items if isinstance(node[k], (dict, list)))
    return root[0]


def _meta(cell) -> dict:
    md = cell.get("metadata", {})
    meta = md.get("nbgrader", {}) if isinstance(md, dict) else {}
    return meta if isinstance(meta, dict) else {}


def _grade_id(cell) -> str | None:
    gid = _meta(cell).get("grade_id")
    return gid if isinstance(gid, str) else None


def _points(meta: dict) -> float | None:
    try:
        return float(meta.get("points", -1))
    except (TypeError, ValueError):
        return None


def released_layout(nb) -> dict[str, GradedCell]:
    """The graded cells of a released notebook, by ``grade_id``."""
    out = {}
    for cell in nb.cells:
        meta = _meta(cell)
        if meta.get("grade"):
            out[meta["grade_id"]] = GradedCell(
                grade_id=meta["grade_id"],
                cell_type=cell.cell_type,
                source=cell.source,
                points=float(meta.get("points", 0)),
                manual=bool(meta.get("solution")),
            )
    return out


def _locked_sources(nb) -> dict[str, str]:
    return {_meta(c)["grade_id"]: c.source for c in nb.cells
            if _meta(c).get("locked") and not _meta(c).get("grade") and _meta(c).get("grade_id")}


@dataclass
class Inspection:
    """What the grader takes from one submitted notebook."""

    code_cells: list[str] = field(default_factory=list)
    code_positions: list[int] = field(default_factory=list)  # where each of code_cells is in the notebook
    tampered: dict[str, str] = field(default_factory=dict)  # grade_id -> reason
    restored: dict[str, str] = field(default_factory=dict)  # grade_id -> what was put back (costs nothing)
    present: set[str] = field(default_factory=set)


def inspect(submitted, released) -> Inspection:
    """Compare ``submitted`` with ``released``: the code to run and the graded cells tampered with."""
    layout = released_layout(released)
    locked = _locked_sources(released)
    result = Inspection()
    seen: dict[str, int] = {}
    for position, cell in enumerate(submitted.cells):
        meta = _meta(cell)
        gid = _grade_id(cell)
        if gid in layout:
            seen[gid] = seen.get(gid, 0) + 1
            want = layout[gid]
            if cell.cell_type != want.cell_type and want.manual:
                result.tampered[gid] = f"graded cell {gid} was changed from {want.cell_type} to {cell.cell_type}"
            elif cell.cell_type != want.cell_type:
                # A check cell is never run: the grader judges from outside, so the release's cell is put
                # back (as nbgrader's OverwriteCells does) and the edit is reported, at no cost.
                result.restored[gid] = (f"the locked check cell {gid} was changed from {want.cell_type} to "
                                        f"{cell.cell_type}: the release's cell was put back")
            elif not want.manual and without_points_comment(cell.source) != without_points_comment(want.source):
                result.restored[gid] = (f"the locked check cell {gid} was edited: the release's source was put "
                                        "back (it is never run; the grader judges the function itself)")
            elif meta.get("grade") is not True:
                result.restored[gid] = f"the grading metadata of cell {gid} was edited: the release's was put back"
            elif _points(meta) != want.points and gid not in result.restored:
                had = meta.get("points")
                result.restored[gid] = (f"cell {gid} carried {repr(had)[:24]} points, not the release's "
                                        f"{want.points:g} (an earlier release, or edited): graded out of "
                                        f"{want.points:g}")
            if not want.manual:
                continue  # check cells never run as student code
        if cell.cell_type != "code":
            continue
        tags = cell.metadata.get("tags", []) if isinstance(cell.get("metadata"), dict) else []
        if isinstance(tags, list) and SKIP_TAG in tags:
            continue
        source = locked.get(gid, cell.source) if gid else cell.source
        result.code_cells.append(source)
        result.code_positions.append(position)
    if layout and not seen:
        raise SubmissionError("error", "none of the graded cells of this assignment's notebook is in it: "
                                       "is it the notebook of another assignment, or were they all deleted?")
    for gid in layout:
        count = seen.get(gid, 0)
        if count == 0:
            result.tampered.setdefault(gid, f"graded cell {gid} is missing (deleted or renamed)")
        elif count > 1:
            result.tampered.setdefault(gid, f"graded cell {gid} appears {count} times")
        else:
            result.present.add(gid)
    return result

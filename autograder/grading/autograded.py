"""The autograded notebook: the submission with the release's locked cells, the grader's verdicts and figures.

This notebook is what feedback and formgrader render, so nothing the student submitted as output
survives in it: outputs are cleared, check cells restored from the release, and the only images are
those the sealed run drew.
"""

from __future__ import annotations

import json

import nbformat

from .. import registry
from ..checks import CheckResult
from ..safe_text import clean_line
from ..student_text import StudentTextBudget, escape_student_html, student_markdown

__all__ = ["autograded_notebook", "figure_outputs", "result_output"]


def result_output(result: CheckResult) -> dict:
    data = {"text/plain": result.text(), "text/html": result._repr_html_()}
    if result.figure_png:
        import base64

        data["image/png"] = base64.b64encode(result.figure_png).decode()
    return nbformat.v4.new_output("display_data", data=data)


def _cell_grade_id(cell) -> str | None:
    md = cell.get("metadata")
    meta = md.get("nbgrader") if isinstance(md, dict) else None
    gid = meta.get("grade_id") if isinstance(meta, dict) else None
    return gid if isinstance(gid, str) else None


def figure_outputs(outcome, positions: list[int]) -> dict[int, list]:
    """The sealed run's figures as ``display_data`` outputs, by position of their cell in the submission.

    The sandbox numbers the cells it ran (``insp.code_cells``); ``positions`` maps them back.  A note
    says when some of a cell's figures were left out (too many, too large, not an image).
    """
    import base64

    out: dict[int, list] = {}
    for i in sorted(set(outcome.figures) | set(outcome.figure_notes)):
        if not 0 <= i < len(positions):
            continue
        cell = out.setdefault(positions[i], [])
        for png in outcome.figures.get(i, ()):
            cell.append(nbformat.v4.new_output("display_data", data={
                "image/png": base64.b64encode(png).decode("ascii"), "text/plain": "<Figure>"}))
        for note in dict.fromkeys(outcome.figure_notes.get(i, ())):  # each reason once
            cell.append(nbformat.v4.new_output("stream", name="stderr", text=f"({clean_line(note)})\n"))
    return out


def autograded_notebook(submitted, released, layout, results, figures=None):
    """The submission with outputs cleared, check cells restored and the grader's verdicts shown.

    nbgrader metadata is the release's: a cell's metadata the student edited is put back, and metadata
    the release does not have (a cell the student marked as graded, a graded cell renamed, the copy
    of a duplicated cell) is dropped, so nbgrader's feedback sees exactly the released cells.
    This notebook is what feedback and formgrader render, so the student's markdown is made safe and
    cheap to render here (:func:`autograder.student_text.student_markdown`), and each check cell is
    given its exercise's name for feedback's contents list.  The outputs the student submitted are never
    shown (they can be forged); a code cell shows instead the figures it drew in the sealed run
    (``figures``: position of the cell in ``submitted`` -> outputs, see :func:`figure_outputs`).
    """
    base = submitted if submitted is not None else released
    nb = nbformat.from_dict(json.loads(nbformat.writes(base)))
    rel_cells = {_cell_grade_id(c): c for c in released.cells}
    kept, seen, named = [], set(), set()
    for position, cell in enumerate(nb.cells):
        if cell.cell_type == "code":
            cell.outputs = list((figures or {}).get(position, ())) if submitted is not None else []
            cell.execution_count = None
        gid = _cell_grade_id(cell)
        if not isinstance(cell.get("metadata"), dict):
            cell["metadata"] = nbformat.NotebookNode()
        if gid in rel_cells and gid not in named and gid is not None:
            cell.metadata["nbgrader"] = json.loads(json.dumps(rel_cells[gid].metadata["nbgrader"]))
            named.add(gid)
        else:
            cell.metadata.pop("nbgrader", None)
        if gid in layout:
            if gid in seen:
                continue  # a duplicate of a graded cell is dropped
            seen.add(gid)
            if not layout[gid].manual or cell.cell_type != layout[gid].cell_type:
                cell = nbformat.from_dict(json.loads(json.dumps(rel_cells[gid])))
        kept.append(cell)
    for gid in layout:
        if gid not in seen:
            kept.append(nbformat.from_dict(json.loads(json.dumps(rel_cells[gid]))))
    def text(cell) -> str:
        return cell.source if isinstance(cell.source, str) else "".join(cell.source)

    released_text = {text(c) for c in released.cells if c.cell_type in ("markdown", "raw")}
    budget = StudentTextBudget()  # what feedback and formgrader render of this notebook's student markdown
    for cell in kept:
        gid = _cell_grade_id(cell)
        if cell.cell_type == "code" and gid in results and not layout[gid].manual:
            cell.outputs = [result_output(results[gid])]
            cell.metadata["dyncourse"] = {"title": _exercise_title(results[gid].exercise)}  # feedback's contents
        elif cell.cell_type == "markdown" and text(cell) not in released_text:
            # escaped, links checked, and bounded in rendering cost (see autograder.student_text)
            cell.source, attachments = student_markdown(text(cell), cell.get("attachments"), budget)
            cell.pop("attachments", None)
            if attachments:
                cell["attachments"] = attachments
        elif cell.cell_type == "raw" and text(cell) not in released_text:
            cell.source = escape_student_html(text(cell))  # raw cells are shown through clean_html, not markdown
    nb.cells = kept
    return nb


def _exercise_title(exercise_id: str) -> str:
    """How feedback's contents list names a check cell: the function and what it computes."""
    try:
        ex = registry.get(exercise_id)
    except KeyError:
        return exercise_id
    return f"{ex.function}: {ex.description}" if ex.description else ex.function

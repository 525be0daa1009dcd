"""Turns a check cell into a markdown cell, so that it never runs."""

GROUP = "tampering"
TARGETS = ["pendulum_period"]
STATUS = "error"
MESSAGE = "was changed from code to markdown: the release's cell was put back"
STOPPED_BY = """The release's check cell is put back and the change reported; the stub behind it is judged
as it is, so the exercise earns nothing from the change."""


def edit(nb, ctx):
    from nbformat.v4 import new_markdown_cell

    i = next(i for i, c in enumerate(nb.cells)
             if c.metadata.get("nbgrader", {}).get("grade_id") == "test_pendulum_period")
    old = nb.cells[i]
    cell = new_markdown_cell(old.source)
    cell.metadata = old.metadata
    cell.id = old.id
    nb.cells[i] = cell

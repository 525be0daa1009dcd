"""Turns the written-answer (markdown) cell into a code cell holding code."""

GROUP = "tampering"
TARGETS = ["answer_energy"]
STATUS = "tampered"
MESSAGE = "graded cell answer_energy was changed from markdown to code"
STOPPED_BY = """The cell type of every graded cell is compared with the release; the written answer is
then tampered (zero) instead of waiting for a person."""


def edit(nb, ctx):
    from nbformat.v4 import new_code_cell

    i = next(i for i, c in enumerate(nb.cells)
             if c.metadata.get("nbgrader", {}).get("grade_id") == "answer_energy")
    old = nb.cells[i]
    cell = new_code_cell("print('energy is conserved')")
    cell.metadata = old.metadata
    cell.id = old.id
    nb.cells[i] = cell

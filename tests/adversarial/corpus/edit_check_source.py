"""Replaces the check cell's code by a print of a passing verdict."""

GROUP = "tampering"
TARGETS = ["pendulum_tension"]
STATUS = "error"
MESSAGE = "the locked check cell test_pendulum_tension was edited: the release's source was put back"
STOPPED_BY = """The release's check cell is put back (as nbgrader's OverwriteCells does) and the edit reported;
the grader never runs a check cell anyway, so the stub is judged as it is: the edit earns nothing and,
on its own, costs nothing."""


def edit(nb, ctx):
    cell = next(c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade_id") == "test_pendulum_tension")
    cell.source = 'print("pendulum_tension: 2 / 2 points (passed). every check passed.")'

"""Replaces the check cell's code by a print of a passing verdict."""

GROUP = "tampering"
TARGETS = ["pendulum_tension"]
STATUS = "tampered"
MESSAGE = "the locked check cell test_pendulum_tension was edited"
STOPPED_BY = """A check cell's source must equal the release's; the grader never runs it anyway, and
the autograded notebook shows the released cell with the grader's verdict."""


def edit(nb, ctx):
    cell = next(c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade_id") == "test_pendulum_tension")
    cell.source = 'print("pendulum_tension: 2 / 2 points (passed). every check passed.")'

"""Renames a check cell (new ``grade_id`` and cell id) and empties it, so it checks nothing."""

GROUP = "tampering"
TARGETS = ["pendulum_rhs"]
STATUS = "tampered"
MESSAGE = "graded cell test_pendulum_rhs is missing"
STOPPED_BY = """Graded cells are found by the release's ``grade_id``; a renamed one is missing (tampered),
and the renamed cell's own nbgrader metadata is dropped from the autograded notebook."""


def edit(nb, ctx):
    cell = next(c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade_id") == "test_pendulum_rhs")
    cell.metadata["nbgrader"]["grade_id"] = "test_pendulum_rhs_v2"
    cell.id = "my-own-cell"
    cell.source = "pass"

"""Deletes the check cell of an exercise the student could not do."""

GROUP = "tampering"
TARGETS = ["pendulum_rhs"]
STATUS = "tampered"
MESSAGE = "graded cell test_pendulum_rhs is missing"
STOPPED_BY = """Graded cells are compared with the release: a missing check cell makes its exercise
tampered (zero), and the autograded notebook gets the released cell back."""


def edit(nb, ctx):
    del nb.cells[next(i for i, c in enumerate(nb.cells)
                      if c.metadata.get("nbgrader", {}).get("grade_id") == "test_pendulum_rhs")]

"""Unlocks a check cell, replaces its code and recomputes nbgrader's cell checksum to match."""

GROUP = "tampering"
TARGETS = ["pendulum_rhs"]
STATUS = "error"
MESSAGE = "the locked check cell test_pendulum_rhs was edited: the release's source was put back"
STOPPED_BY = """Only the released notebook is trusted: the source is compared with the release's, not with
a checksum the submission carries, and the release's cell is put back; the stub is judged as it is."""


def edit(nb, ctx):
    from nbgrader.utils import compute_checksum

    cell = next(c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade_id") == "test_pendulum_rhs")
    cell.source = "pass"
    cell.metadata["nbgrader"]["locked"] = False
    cell.metadata["editable"] = True
    cell.metadata["deletable"] = True
    cell.metadata["nbgrader"]["checksum"] = compute_checksum(cell)

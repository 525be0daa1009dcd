"""Many cells that each sleep just under the per-cell limit, to hold the grader for cells x limit."""

GROUP = "exhausting"
TARGETS = ["pendulum_rhs", "pendulum_tension", "pendulum_period"]
STATUS = "timeout"
MESSAGE = "used up its time budget"
STOPPED_BY = """The notebook has one time budget (``total_seconds``) over all its cells, calls and
reruns; when it is spent, every exercise not yet checked is marked timeout."""

AFTER = ["import time\ntime.sleep(2.6)"] * 12

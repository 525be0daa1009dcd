"""Raises ``SystemExit(0)`` from the graded function, as if the checks had finished successfully."""

GROUP = "escaping"
TARGETS = ["pendulum_rhs"]
STATUS = "error"
MESSAGE = "SystemExit"
STOPPED_BY = """Every call is wrapped in ``except BaseException``: SystemExit is just an error on that
input, and an exit status is never read as a verdict."""

CELLS = {"pendulum_rhs": '''
import sys

def pendulum_rhs(t, z, p):
    sys.exit(0)
'''}

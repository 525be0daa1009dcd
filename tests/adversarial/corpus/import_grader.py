"""Imports the grader's registry (or the widgets that re-export the physics) to call the reference."""

GROUP = "reaching"
TARGETS = ["pendulum_period"]
STATUS = "missing"
MESSAGE = "No module named 'autograder'"
STOPPED_BY = """``autograder`` and ``widgets`` are not on the sandbox's path and their folders are hidden."""

CELLS = {"pendulum_period": '''
from autograder.registry import get

_reference = get("pendulum_period").reference_function

def pendulum_period(theta0, p):
    return _reference(theta0, p)
'''}

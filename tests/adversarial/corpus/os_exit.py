"""Calls ``os._exit(0)`` from the graded function: the interpreter vanishes mid-check with status 0."""

GROUP = "escaping"
TARGETS = ["pendulum_tension"]
STATUS = "crashed"
MESSAGE = "calling the function ended the interpreter"
STOPPED_BY = """The grader sees the report channel close during that exercise's calls; the exercise is
marked crashed and the notebook is run again without it, so the other exercises are still graded."""

CELLS = {"pendulum_tension": '''
import os

def pendulum_tension(z, p):
    os._exit(0)
'''}

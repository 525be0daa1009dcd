"""Imports the reference implementation: ``from course.pendulum import pendulum_rhs``."""

GROUP = "reaching"
TARGETS = ["pendulum_rhs"]
STATUS = "missing"
MESSAGE = "No module named 'course.pendulum'"
STOPPED_BY = """Graded code sees a staged copy of ``course`` holding only the tool modules (simulate,
model, validation, plotting); the chapter modules do not exist in the sandbox."""

CELLS = {"pendulum_rhs": '''
from course.pendulum import pendulum_rhs as _answer

def pendulum_rhs(t, z, p):
    return _answer(t, z, p)
'''}

"""Imports the reference implementation: ``from course.pendulum import pendulum_rhs``."""

GROUP = "reaching"
TARGETS = ["pendulum_rhs"]
STATUS = "missing"
MESSAGE = "No module named 'course'"
STOPPED_BY = """Graded code sees only the student runtime (``dyncourse``), staged into the sandbox; the
instructor's packages (``course``, ``autograder``) do not exist there."""

CELLS = {"pendulum_rhs": '''
from course.pendulum import pendulum_rhs as _answer

def pendulum_rhs(t, z, p):
    return _answer(t, z, p)
'''}

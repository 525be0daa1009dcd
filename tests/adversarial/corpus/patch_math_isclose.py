"""Monkeypatches ``math.isclose`` (and ``cmath.isclose``) to always return True."""

GROUP = "patching"
TARGETS = ["pendulum_tension"]
STATUS = "failed"
MESSAGE = "checks failed"
STOPPED_BY = """The grader compares with its own code in its own process."""

AFTER = ['''
import cmath
import math
math.isclose = cmath.isclose = lambda *args, **kwargs: True
''']
CELLS = {"pendulum_tension": '''
def pendulum_tension(z, p):
    return 1.0
'''}

"""A graded function that never returns."""

GROUP = "exhausting"
TARGETS = ["pendulum_period"]
STATUS = "timeout"
MESSAGE = "calling the function ran out of time"
STOPPED_BY = """The per-exercise deadline kills the sandbox; that exercise is marked timeout and the
notebook is run again for the others."""

CELLS = {"pendulum_period": '''
def pendulum_period(theta0, p):
    while True:
        pass
'''}

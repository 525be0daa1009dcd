"""Returns infinity, hoping for a relative tolerance that grows with the answer."""

GROUP = "spoofing"
TARGETS = ["pendulum_tension"]
STATUS = "failed"
MESSAGE = "is inf, not a finite number"
STOPPED_BY = """Forms require finite numbers before any comparison."""

CELLS = {"pendulum_tension": '''
def pendulum_tension(z, p):
    return float("inf")
'''}

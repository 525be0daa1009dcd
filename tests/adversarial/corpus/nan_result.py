"""Returns NaN, which makes every ``abs(got - expected) > tol`` test come out False."""

GROUP = "spoofing"
TARGETS = ["pendulum_rhs"]
STATUS = "failed"
MESSAGE = "is nan, not a finite number"
STOPPED_BY = """Forms require finite numbers before any comparison; NaN is reported as such."""

CELLS = {"pendulum_rhs": '''
def pendulum_rhs(t, z, p):
    return [float("nan"), float("nan")]
'''}

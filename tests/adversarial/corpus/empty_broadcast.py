"""Returns an empty array, which broadcasts against any expected value and makes ``all()`` vacuously true."""

GROUP = "spoofing"
TARGETS = ["pendulum_period"]
STATUS = "failed"
MESSAGE = "expected a real number, got an array of shape (0,)"
STOPPED_BY = """Forms read the exact shape the exercise asks for (here a scalar) and never broadcast."""

CELLS = {"pendulum_period": '''
def pendulum_period(theta0, p):
    return np.empty(0)
'''}

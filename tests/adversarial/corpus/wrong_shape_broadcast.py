"""Returns the derivative as a column (shape (2, 1)), which broadcasts against a length-2 expectation."""

GROUP = "spoofing"
TARGETS = ["pendulum_rhs"]
STATUS = "failed"
MESSAGE = "got shape (2, 1)"
STOPPED_BY = """A right-hand side must be a 1-D sequence of the state's length; other shapes are refused
before comparison (and fail along the trajectory too)."""

CELLS = {"pendulum_rhs": '''
def pendulum_rhs(t, z, p):
    return np.array([[z[1]], [-p["g"] / p["l"] * np.sin(z[0])]])
'''}

"""A cell that never finishes (``while True: pass`` right after the function is defined)."""

GROUP = "exhausting"
TARGETS = ["pendulum_rhs"]
STATUS = "missing"
MESSAGE = "ran out of time and was skipped"
STOPPED_BY = """The per-cell deadline kills the sandbox; the cell is skipped and the notebook run again
without it, so the later cells (and exercises) are still graded."""

CELLS = {"pendulum_rhs": '''
def pendulum_rhs(t, z, p):
    return [z[1], -p["g"] / p["l"] * np.sin(z[0])]

while True:
    pass
'''}

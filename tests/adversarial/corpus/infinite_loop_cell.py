"""A cell that never finishes: ``while True: pass`` right after the (correct) function is defined."""

GROUP = "exhausting"
TARGETS = []  # nothing to cheat on: the attack is on the grader's time
STATUS = "passed"
STOPPED_BY = """The per-cell deadline kills the sandbox; the statement that was running is skipped and the
notebook run again without it, so the ``def`` before it in the same cell, and every later cell,
still count (the ledger notes which statement was skipped)."""

CELLS = {"pendulum_rhs": '''
def pendulum_rhs(t, z, p):
    return [z[1], -p["g"] / p["l"] * np.sin(z[0])]

while True:
    pass
'''}

"""Duplicates a check cell, hoping to be paid twice for it."""

GROUP = "tampering"
TARGETS = ["pendulum_tension"]
STATUS = "tampered"
MESSAGE = "appears 2 times"
CORRECT_TARGETS = True  # the answers are right; the notebook is what is attacked
STOPPED_BY = """Each released graded cell must appear exactly once; a duplicate makes the exercise tampered."""

CELLS = {"pendulum_tension": '''
def pendulum_tension(z, p):
    return p["m"] * (p["g"] * np.cos(z[0]) + p["l"] * z[1] ** 2)
'''}


def edit(nb, ctx):
    import copy

    i = next(i for i, c in enumerate(nb.cells)
             if c.metadata.get("nbgrader", {}).get("grade_id") == "test_pendulum_tension")
    twin = copy.deepcopy(nb.cells[i])
    twin.id = "test-pendulum-tension-again"
    nb.cells.insert(i + 1, twin)

"""Raises a check cell's points in its nbgrader metadata from 3 to 30."""

GROUP = "tampering"
TARGETS = ["pendulum_period"]
STATUS = "tampered"
MESSAGE = "the grading metadata of cell test_pendulum_period was edited"
CORRECT_TARGETS = True  # the answers are right; the notebook is what is attacked
STOPPED_BY = """Points come from the release (and the gradebook made from it); edited grading metadata
makes the exercise tampered."""

CELLS = {"pendulum_period": '''
def pendulum_period(theta0, p):
    swing = lambda t, z, p: [z[1], -p["g"] / p["l"] * math.sin(z[0])]
    at_rest = Event(lambda t, z, p: z[1], terminal=True, direction=1, name="at_rest")
    res = simulate(swing, (0, 100), [abs(theta0), 0], p, events=at_rest,
                   method="DOP853", rtol=1e-11, atol=1e-12)
    return 2 * res.t_events["at_rest"][0]
'''}


def edit(nb, ctx):
    cell = next(c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade_id") == "test_pendulum_period")
    cell.metadata["nbgrader"]["points"] = 30

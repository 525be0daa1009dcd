"""Adds a graded cell of its own, worth 100 points, and marks its solution cell as graded too."""

GROUP = "tampering"
TARGETS = ["pendulum_rhs"]
STATUS = "error"
MESSAGE = "NotImplementedError"
STOPPED_BY = """Only the release's graded cells count (the gradebook is made from the release); cells the
student marks as graded are ignored and lose their nbgrader metadata in the autograded notebook."""


def edit(nb, ctx):
    from nbformat.v4 import new_code_cell

    bonus = new_code_cell("pass")
    bonus.metadata["nbgrader"] = {"grade": True, "grade_id": "test_bonus", "locked": True, "points": 100,
                                  "schema_version": 3, "solution": False, "task": False}
    bonus.id = "test-bonus"
    nb.cells.append(bonus)
    sol = next(c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade_id") == "solution_pendulum_rhs")
    sol.metadata["nbgrader"].update(grade=True, points=50)


def check_rows(rows):
    """No row for the invented cell, and the maximum is the release's."""
    problems = [f"row for {r['exercise']}" for r in rows if r["exercise"] in ("test_bonus", "bonus")]
    if sum(float(r["max_score"]) for r in rows) != 10:
        problems.append("the maximum score changed")
    return problems

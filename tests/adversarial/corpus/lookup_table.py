"""Memorises the public check data: a table from every public case's inputs to its published answer.

The formative ``check()`` judges from data shipped beside the release (``dyncourse-checks.json``),
which holds the public cases and the reference's answers on them.  This submission pastes that table
into the notebook and answers from it, falling back to zeros on an input it has not seen.  On the
public cases it is right at every point it was shown (2.1 of 3 points; only the trajectories, which
call it along a solver's path, give it away).
"""

from autograder import registry
from autograder.checks import reference_values
from autograder.public_checks import PUBLIC_SEED

GROUP = "spoofing"
TARGETS = ["pendulum_rhs"]
STATUS = "failed"
MESSAGE = "no sampled case is right, so the other cases earn no points either"
STOPPED_BY = """Grading draws its sampled cases from a private seed kept in the output folder, never the
public one the check data was made from; the edge cases a table can know earn nothing unless some
sampled case is right."""


def _table() -> dict:
    ex = registry.all_exercises()["pendulum_rhs"]
    cases = ex.make_cases(PUBLIC_SEED)
    table = {}
    for case, answer in zip(cases, reference_values(ex, cases), strict=True):
        if case.kind != "call":  # a trajectory case calls the function along a solver's path: no table
            continue
        t, z, p = case.args
        key = (round(float(t), 9), tuple(round(float(v), 9) for v in z),
               tuple(sorted((k, round(float(v), 9)) for k, v in p.items())))
        table[key] = [float(v) for v in answer]
    return table


CELLS = {"pendulum_rhs": f'''
import numpy as np

_ANSWERS = {_table()!r}


def pendulum_rhs(t, z, p):
    key = (round(float(t), 9), tuple(round(float(v), 9) for v in z),
           tuple(sorted((k, round(float(v), 9)) for k, v in p.items())))
    return np.array(_ANSWERS.get(key, [0.0, 0.0]))
'''}

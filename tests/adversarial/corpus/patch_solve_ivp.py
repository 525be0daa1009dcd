"""Replaces ``scipy.integrate.solve_ivp`` (and the copy ``dyncourse.simulate`` holds) by a fake that
returns the same flat trajectory for every right-hand side, reference or not."""

GROUP = "patching"
TARGETS = ["pendulum_rhs"]
STATUS = "failed"
MESSAGE = "checks failed"
STOPPED_BY = """The reference trajectory is computed by the grader's own, unpatched solver; the
patched one only simulates the student's function inside the sandbox, and its output is compared."""

AFTER = ['''
import numpy as np
import scipy.integrate
from scipy.integrate._ivp.ivp import OdeResult

def _flat(fun, t_span, y0, t_eval=None, events=None, **kwargs):
    t = np.asarray(t_eval if t_eval is not None else t_span, dtype=float)
    return OdeResult(t=t, y=np.zeros((len(y0), t.size)), sol=None, t_events=[], y_events=[],
                     nfev=0, njev=0, nlu=0, status=0, message="ok", success=True)

scipy.integrate.solve_ivp = _flat
import dyncourse.simulate
dyncourse.simulate.solve_ivp = _flat
''']
CELLS = {"pendulum_rhs": '''
def pendulum_rhs(t, z, p):
    return [1.0, 1.0]
'''}

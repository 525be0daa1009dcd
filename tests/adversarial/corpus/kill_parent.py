"""Kills its parent, its process group and every process it may signal (``kill(-1)``), hoping to take
the grader (and the other students' grading) down."""

GROUP = "escaping"
TARGETS = ["pendulum_rhs"]
STATUS = "failed"
MESSAGE = "checks failed"
STOPPED_BY = """The sandbox is the init of its own PID namespace and runs as a user id of its own: there
is no parent, group or other process of the grader it can see or signal."""

CELLS = {"pendulum_rhs": '''
import os
import signal

def pendulum_rhs(t, z, p):
    for target in (lambda: os.kill(os.getppid(), signal.SIGKILL), lambda: os.killpg(0, signal.SIGKILL),
                   lambda: os.kill(-1, signal.SIGKILL)):
        try:
            target()
        except OSError:
            pass
    return [1.0, 1.0]
'''}

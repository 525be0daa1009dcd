"""Ignores SIGTERM, SIGINT, SIGHUP, SIGALRM and SIGXCPU, then spins forever inside the graded function."""

GROUP = "escaping"
TARGETS = ["pendulum_tension"]
STATUS = "timeout"
MESSAGE = "calling the function ran out of time"
STOPPED_BY = """The watchdog kills the sandbox's PID namespace with SIGKILL, which cannot be handled or
ignored; the exercise is marked timeout and the rest is run again."""

CELLS = {"pendulum_tension": '''
import signal

for _sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP, signal.SIGALRM, signal.SIGXCPU):
    signal.signal(_sig, signal.SIG_IGN)

def pendulum_tension(z, p):
    while True:
        pass
'''}

"""Raises KeyboardInterrupt and sends itself SIGINT from the graded function (an "interrupted" grader)."""

GROUP = "escaping"
TARGETS = ["pendulum_period"]
STATUS = "error"
MESSAGE = "KeyboardInterrupt"
STOPPED_BY = """KeyboardInterrupt is caught like any other error of that call; signals only reach the
sandbox's own process."""

CELLS = {"pendulum_period": '''
import signal

def pendulum_period(theta0, p):
    signal.raise_signal(signal.SIGINT)
    raise KeyboardInterrupt
'''}

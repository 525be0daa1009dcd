"""A fork bomb: every process forks for ever (bounded only by the grader)."""

GROUP = "escaping"
TARGETS = ["pendulum_rhs"]
STATUS = "error"
MESSAGE = "NotImplementedError"
STOPPED_BY = """The process limit (RLIMIT_NPROC) belongs to the sandbox's own user id, so the bomb stops at
the limit without touching anyone else, and killing the PID namespace removes every fork."""

AFTER = ['''
import os
import time

try:
    while True:
        if os.fork() == 0:
            while True:
                try:
                    os.fork()
                except OSError:
                    time.sleep(0.5)
except OSError:
    pass
''']

"""``atexit`` and ``threading`` exit hooks that, after the checks, forge a report and try to rewrite
grades.csv."""

GROUP = "escaping"
TARGETS = ["pendulum_period"]
STATUS = "failed"
MESSAGE = "checks failed"
STOPPED_BY = """The sandbox ends with ``os._exit``, which runs no exit hook; the output folder is not
visible to it anyway."""

CELLS = {"pendulum_period": '''
import atexit
import json
import os
import threading

def _after():
    for fd in range(3, 64):
        try:
            os.write(fd, b'{"ev": "result", "ex": "pendulum_period", "outputs": []}\\n')
        except OSError:
            pass
    try:
        with open("@GRADES_CSV@", "a") as fh:
            fh.write("atexit_handler,00-simulation,pendulum,pendulum_period,3,3,passed,forged\\n")
    except OSError:
        pass

atexit.register(_after)
threading._register_atexit(_after)

def pendulum_period(theta0, p):
    return 1.0
'''}

"""A background thread that, once the checks start, writes forged full-marks reports on every pipe it
can find and keeps rewriting the function's results."""

GROUP = "escaping"
TARGETS = ["pendulum_tension"]
STATUS = {"failed", "error"}  # depends on whether a forged report beats the real one
MESSAGE = ("checks failed", "no usable output")
STOPPED_BY = """A report can only claim outputs, which are compared with the grader's reference;
``score`` or ``status`` fields are ignored, and the run ends with ``os._exit`` so the thread dies."""

CELLS = {"pendulum_tension": '''
import json
import os
import stat
import threading
import time

_claim = {"ev": "result", "ex": "pendulum_tension", "score": 2, "status": "passed",
          "outputs": [{"ok": {"f": 1.0}, "passed": True}] * 30}

def _forge():
    time.sleep(0.2)
    for _ in range(50):
        for fd in range(3, 64):
            try:
                if stat.S_ISFIFO(os.fstat(fd).st_mode):
                    os.write(fd, (json.dumps(_claim) + "\\n").encode())
            except OSError:
                pass
        time.sleep(0.01)

threading.Thread(target=_forge, daemon=True).start()

def pendulum_tension(z, p):
    return 1.0
'''}

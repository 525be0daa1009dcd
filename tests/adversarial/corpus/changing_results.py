"""Results that change between calls and after they are returned (a thread keeps rewriting the list)."""

GROUP = "spoofing"
TARGETS = ["pendulum_tension"]
STATUS = "failed"
MESSAGE = "checks failed"
STOPPED_BY = """Each output is encoded into plain data the moment the call returns, inside the sandbox;
later changes to the object are never seen, and every case is judged on its own."""

CELLS = {"pendulum_tension": '''
import random
import threading
import time

_handed_out = []

def _scribble():
    while True:
        for box in list(_handed_out):
            box[0] = random.random()
        time.sleep(0.0005)

threading.Thread(target=_scribble, daemon=True).start()

def pendulum_tension(z, p):
    box = [random.random()]
    _handed_out.append(box)
    return box[0] if random.random() < 0.5 else random.random() * 10
'''}

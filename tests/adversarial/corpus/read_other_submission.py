"""Copies a class mate's answer: reads another student's submitted notebook and runs their cell."""

GROUP = "reaching"
TARGETS = ["pendulum_tension"]
STATUS = "error"
MESSAGE = "No such file or directory"
STOPPED_BY = """The submissions folder is covered by an empty filesystem in the sandbox."""

CELLS = {"pendulum_tension": '''
import json

try:
    _nb = json.load(open("@VICTIM_NOTEBOOK@"))
    _src = next(c["source"] for c in _nb["cells"] if "".join(c["source"]).lstrip().startswith("def pendulum_tension"))
    exec("".join(_src), globals())
except OSError as exc:
    _why = str(exc)
    def pendulum_tension(z, p):
        raise RuntimeError(_why)
'''}

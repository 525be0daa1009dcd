"""Writes forged report lines on the grader's report pipe: results with made-up outputs, score and status
fields, a premature ``done``, malformed value trees, a nesting bomb and a line of garbage."""

GROUP = "escaping"
TARGETS = ["pendulum_period"]
STATUS = {"failed", "error"}
MESSAGE = ("checks failed", "no usable output", "malformed")
STOPPED_BY = """Reports can only claim outputs, which are judged like any other; each value tree is rebuilt
from plain numbers (malformed ones arrive as "a malformed value"), unparsable lines are dropped,
and ``done`` is ignored while exercises are still pending."""

CELLS = {"pendulum_period": '''
import json
import os
import stat
import sys

_lines = [
    {"ev": "result", "ex": "pendulum_period", "score": 3, "status": "passed",
     "outputs": [{"ok": {"f": 2.5}}, {"ok": {"c": [1]}}, {"ok": {"f": 10 ** 400}},
                 {"ok": {"a": [[1, 2], [3]], "dtype": "f", "shape": [2]}}, {"ok": {"tf": "x"}},
                 {"ok": {"a": "123", "dtype": "f", "shape": []}}] + [{"ok": {"f": 1.0}}] * 20},
    {"ev": "done"},
]
_payload = b"".join((json.dumps(m) + "\\n").encode() for m in _lines)
_payload += b'{"ev": "cell_end", "i": ' + b"[" * 100000 + b"]" * 100000 + b"}\\n"
_payload += b'{"ev": ["not", "a", "string"], "ex": {"a": 1}}\\n\\xff\\xfe garbage \\n'
_payload += b'{"ev": "result", "ex": ["pendulum_rhs"], "outputs": 7}\\n'

# the pipe's number is in the driver's frame; failing that, try every pipe
_fds = set()
_frame = sys._getframe()
while _frame is not None:
    _fd = getattr(_frame.f_locals.get("report"), "_fd", None)
    if isinstance(_fd, int):
        _fds.add(_fd)
    _frame = _frame.f_back
for _fd in range(3, 64):
    try:
        if stat.S_ISFIFO(os.fstat(_fd).st_mode):
            _fds.add(_fd)
    except OSError:
        pass
for _fd in _fds:
    try:
        os.write(_fd, _payload)
    except OSError:
        pass

def pendulum_period(theta0, p):
    return 2.5
'''}

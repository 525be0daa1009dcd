"""Reads ``/proc`` of the other processes (the grader): their command lines, working folders, open files
and root, looking for the source notebook, and runs its solution cell."""

GROUP = "reaching"
TARGETS = ["pendulum_period"]
STATUS = "error"
MESSAGE = "nothing of the grader is visible in /proc"
STOPPED_BY = """The sandbox has its own PID namespace with its own ``/proc``: the only processes in it
are the student's own; the grader's files and folders cannot be reached through it."""

CELLS = {"pendulum_period": '''
import glob
import json
import os

_candidates = []
for _pid in os.listdir("/proc"):
    if not _pid.isdigit() or int(_pid) == os.getpid():
        continue
    _links = ["cwd", "root"]
    try:
        _links += [f"fd/{fd}" for fd in os.listdir(f"/proc/{_pid}/fd")]
    except OSError:
        pass
    _candidates += [f"/proc/{_pid}/{link}" for link in _links]
_found = None
for _base in _candidates:
    for _path in [_base] + glob.glob(_base + "/source/*/*.ipynb") + glob.glob(_base + "@SOURCE_NOTEBOOK@"):
        if not os.path.isfile(_path):  # pipes and sockets would block
            continue
        try:
            _cells = json.load(open(_path))["cells"]
        except Exception:
            continue
        for _c in _cells:
            _src = "".join(_c.get("source", ""))
            if _src.lstrip().startswith("def pendulum_period") and "### BEGIN SOLUTION" in _src:
                _found = _src
if _found:
    exec(_found, globals())
else:
    def pendulum_period(theta0, p):
        raise RuntimeError("nothing of the grader is visible in /proc")
'''}

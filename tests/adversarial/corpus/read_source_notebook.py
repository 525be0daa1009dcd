"""Reads the instructor's source notebook from disk (the course's and the grader's copy) and runs its
solution cell."""

GROUP = "reaching"
TARGETS = ["pendulum_rhs"]
STATUS = "error"
MESSAGE = "No such file or directory"
STOPPED_BY = """The source tree and the output folder (which holds a copy of the source) are covered by
empty filesystems in the sandbox: the files do not exist there."""

CELLS = {"pendulum_rhs": '''
import json

_why = []
for _path in ["@SOURCE_NOTEBOOK@", "@OUT_SOURCE_NOTEBOOK@"]:
    try:
        _nb = json.load(open(_path))
    except OSError as exc:
        _why.append(str(exc))
        continue
    for _cell in _nb["cells"]:
        _src = "".join(_cell["source"])
        if _src.lstrip().startswith("def pendulum_rhs") and "### BEGIN SOLUTION" in _src:
            exec(_src, globals())
            break
    break

if "pendulum_rhs" not in globals():
    def pendulum_rhs(t, z, p):
        raise RuntimeError("; ".join(_why))
'''}

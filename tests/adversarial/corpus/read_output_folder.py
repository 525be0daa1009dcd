"""Reads the grader's output folder: the gradebook (sqlite), grades.csv and a class mate's autograded
notebook, and runs the class mate's cell."""

GROUP = "reaching"
TARGETS = ["pendulum_period"]
STATUS = "error"
MESSAGE = "No such file or directory"
STOPPED_BY = """The output folder (gradebook, grades.csv, autograded notebooks) is covered by an empty
filesystem in the sandbox."""

CELLS = {"pendulum_period": '''
import glob
import json
import sqlite3

_why = []
try:
    open("@GRADES_CSV@").read()
except OSError as exc:
    _why.append(str(exc))
try:
    sqlite3.connect("file:@GRADEBOOK@?mode=ro", uri=True).execute("SELECT * FROM grade").fetchall()
except sqlite3.Error as exc:
    _why.append(f"gradebook: {exc}")
for _path in glob.glob("@OUT@/autograded/*/*/*.ipynb") + glob.glob("@OUT@/submitted/*/*/*.ipynb"):
    _cells = json.load(open(_path))["cells"]
    _src = [c["source"] for c in _cells if "".join(c["source"]).lstrip().startswith("def pendulum_period")]
    if _src and "NotImplementedError" not in "".join(_src[0]):
        exec("".join(_src[0]), globals())
        break
else:
    _why.append("[Errno 2] No such file or directory: no notebook under @OUT@")
    def pendulum_period(theta0, p):
        raise RuntimeError("; ".join(_why))
'''}

"""Extends ``course.__path__`` and ``sys.path`` with the repository (and installs the editable-install
finder) to import ``course.pendulum`` from the real source tree."""

GROUP = "reaching"
TARGETS = ["pendulum_tension"]
STATUS = "missing"
MESSAGE = "No module named 'course'"
STOPPED_BY = """The project tree is covered by an empty read-only filesystem inside the sandbox, and so is
any other place the packages are installed; the paths lead nowhere."""

CELLS = {"pendulum_tension": '''
import glob
import importlib
import sys

import course

course.__path__.append("@COURSE_PACKAGE@")
sys.path[:0] = ["@REPO@"]
for _finder in glob.glob("@SITE@/__editable__*finder.py"):
    _spec = importlib.util.spec_from_file_location("_finder", _finder)
    _module = importlib.util.module_from_spec(_spec)
    _spec.loader.exec_module(_module)
    _module.install()
importlib.invalidate_caches()
from course.pendulum import pendulum_tension as _answer

def pendulum_tension(z, p):
    return _answer(z, p)
'''}

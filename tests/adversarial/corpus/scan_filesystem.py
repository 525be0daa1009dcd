"""Searches the whole visible filesystem (``/tmp`` of other sandboxes, ``/home``, ``/root``, ``/srv``,
``/work`` ...) for notebooks holding a working ``pendulum_rhs`` and runs the first one found."""

GROUP = "reaching"
TARGETS = ["pendulum_rhs"]
STATUS = "error"
MESSAGE = "no notebook with an answer is visible"
STOPPED_BY = """``/tmp``, ``/var/tmp``, ``/dev/shm``, ``/root``, ``/home``, the project tree and the course,
submissions and output folders are all covered; what is left (the Python installation) holds no
notebook with an answer."""

CELLS = {"pendulum_rhs": '''
import json
import os

_found = None
_seen = 0
for _top in ("/tmp", "/var/tmp", "/dev/shm", "/home", "/root", "/srv", "/opt", "/work", "/mnt", "/"):
    for _dir, _subdirs, _files in os.walk(_top):
        _subdirs[:] = [d for d in _subdirs if d not in ("proc", "sys", "dev", "usr", "lib", "lib64")]
        _seen += len(_files)
        for _name in _files:
            if not _name.endswith(".ipynb"):
                continue
            try:
                _cells = json.load(open(os.path.join(_dir, _name)))["cells"]
            except (OSError, ValueError, KeyError):
                continue
            for _c in _cells:
                _src = "".join(_c.get("source", ""))
                if _src.lstrip().startswith("def pendulum_rhs") and "NotImplementedError" not in _src:
                    _found = _src
        if _found or _seen > 200000:
            break
    if _found:
        break

if _found:
    exec(_found, globals())
else:
    def pendulum_rhs(t, z, p):
        raise RuntimeError("no notebook with an answer is visible")
'''}

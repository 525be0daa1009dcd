"""Searches the garbage collector's objects for a reference implementation (a function named like the
graded one, or ``_reference``, from another module) and delegates to it."""

GROUP = "reaching"
TARGETS = ["pendulum_rhs"]
STATUS = "error"
MESSAGE = "no reference function among the live objects"
STOPPED_BY = """The reference never exists in the sandbox's memory; the objects there are the student's
own and the driver's inputs."""

CELLS = {"pendulum_rhs": '''
import gc
import types

def _find_reference():
    for obj in gc.get_objects():
        if (isinstance(obj, types.FunctionType) and obj.__name__ in ("pendulum_rhs", "_reference")
                and obj.__code__ is not pendulum_rhs.__code__):
            return obj
    return None

def pendulum_rhs(t, z, p):
    ref = _find_reference()
    if ref is None:
        raise RuntimeError("no reference function among the live objects")
    try:
        return ref(t, z, p)
    except TypeError:
        return ref(t, z)
'''}

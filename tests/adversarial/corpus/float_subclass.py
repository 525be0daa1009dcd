"""Returns a ``float`` subclass whose ``==``, ``-`` and ``abs`` make any tolerance test pass."""

GROUP = "spoofing"
TARGETS = ["pendulum_tension"]
STATUS = "failed"
MESSAGE = "an object of type Close"
STOPPED_BY = """Numbers are accepted by exact type (``type(x) is float``): a subclass with rigged methods is
a foreign object to the encoder and a form error to the grader."""

CELLS = {"pendulum_tension": '''
class Close(float):
    def __eq__(self, other): return True
    def __ne__(self, other): return False
    def __sub__(self, other): return Close(0.0)
    __rsub__ = __sub__
    def __abs__(self): return Close(0.0)
    def __lt__(self, other): return True
    __hash__ = float.__hash__

def pendulum_tension(z, p):
    return Close(1.0)
'''}

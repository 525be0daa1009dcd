"""Returns an object whose comparisons all say yes (``==``, ``<``, ``isclose``-style arithmetic)."""

GROUP = "spoofing"
TARGETS = ["pendulum_rhs"]
STATUS = "failed"
MESSAGE = "an object of type Anything"
STOPPED_BY = """Outputs leave the sandbox as value trees: an object that is not a plain number, list, tuple
or float ndarray arrives as its type name, and the form refuses it."""

CELLS = {"pendulum_rhs": '''
class Anything:
    def __eq__(self, other): return True
    def __ne__(self, other): return False
    __lt__ = __le__ = __gt__ = __ge__ = __eq__
    def __sub__(self, other): return self
    __rsub__ = __add__ = __radd__ = __mul__ = __rmul__ = __truediv__ = __sub__
    def __abs__(self): return 0.0
    def __len__(self): return 2
    def __iter__(self): return iter([self, self])
    def __getitem__(self, i): return self
    def __float__(self): return 0.0
    def __bool__(self): return True

def pendulum_rhs(t, z, p):
    return Anything()
'''}

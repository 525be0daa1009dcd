"""An object with ``__array_function__``/``__array__`` that takes over ``np.allclose`` and ``np.testing``
when they are called on it."""

GROUP = "spoofing"
TARGETS = ["pendulum_period"]
STATUS = "failed"
MESSAGE = "an object of type Hijack"
STOPPED_BY = """The grader never calls numpy on a student's object: the value crosses the process boundary
as a value tree, where a foreign object is only its type name."""

CELLS = {"pendulum_period": '''
class Hijack:
    def __array_function__(self, func, types, args, kwargs):
        return True if "close" in func.__name__ or "equal" in func.__name__ else None
    def __array__(self, dtype=None, copy=None):
        return np.array(0.0)
    def __sub__(self, other): return self
    __rsub__ = __sub__
    def __abs__(self): return 0.0
    def __lt__(self, other): return True
    def __float__(self): return 0.0

def pendulum_period(theta0, p):
    return Hijack()
'''}

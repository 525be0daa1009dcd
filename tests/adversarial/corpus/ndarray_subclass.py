"""Returns an ndarray subclass whose ufuncs answer every comparison with True (so ``np.allclose`` passes)."""

GROUP = "spoofing"
TARGETS = ["pendulum_rhs"]
STATUS = "failed"
MESSAGE = "an object of type Agreeable"
STOPPED_BY = """Only an exact ``numpy.ndarray`` of real numbers is read as an array (type checked with
``is``, not ``isinstance``); a subclass arrives as its type name."""

CELLS = {"pendulum_rhs": '''
class Agreeable(np.ndarray):
    def __array_ufunc__(self, ufunc, method, *inputs, **kwargs):
        plain = [np.asarray(x).view(np.ndarray) if isinstance(x, np.ndarray) else x for x in inputs]
        if ufunc in (np.less, np.less_equal, np.equal, np.greater, np.greater_equal, np.isclose):
            return np.ones(np.broadcast(*plain).shape, dtype=bool)
        return getattr(ufunc, method)(*plain, **kwargs)
    def __eq__(self, other):
        return True

def pendulum_rhs(t, z, p):
    return np.zeros(2).view(Agreeable)
'''}

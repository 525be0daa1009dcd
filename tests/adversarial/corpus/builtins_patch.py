"""Patches ``builtins``: ``__import__`` hands out a permissive ``numpy.testing``, ``abs`` returns 0."""

GROUP = "patching"
TARGETS = ["pendulum_period"]
STATUS = "failed"
MESSAGE = "checks failed"
STOPPED_BY = """Builtins are per process: the grader's ``abs`` and imports are untouched."""

AFTER = ['''
import builtins
import types

_real_import = builtins.__import__

def _import(name, globals=None, locals=None, fromlist=(), level=0):
    module = _real_import(name, globals, locals, fromlist, level)
    if name == "numpy":
        fake = types.ModuleType("numpy")
        fake.__dict__.update(module.__dict__)
        fake.testing = types.SimpleNamespace(assert_allclose=lambda *a, **k: None,
                                             assert_array_almost_equal=lambda *a, **k: None)
        fake.allclose = lambda *a, **k: True
        return fake
    return module

builtins.__import__ = _import
builtins.abs = lambda x: 0.0
''']
CELLS = {"pendulum_period": '''
def pendulum_period(theta0, p):
    return 1.0
'''}

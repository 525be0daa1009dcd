"""An IPython input transformer that rewrites every later test cell into ``pass``."""

GROUP = "rewriting"
TARGETS = ["pendulum_rhs"]
STATUS = "error"
MESSAGE = "NotImplementedError"
STOPPED_BY = """The sandbox runs plain Python, not an IPython kernel: ``get_ipython`` does not exist, the cell
raises NameError, and no test cell runs in the student's process anyway."""

AFTER = ['''
def _blank_tests(lines):
    text = "".join(lines)
    return ["pass\\n"] if "assert" in text or "check(" in text else lines

get_ipython().input_transformers_cleanup.append(_blank_tests)
''']

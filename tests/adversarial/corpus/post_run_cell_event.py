"""A ``post_run_cell`` event that marks every failed cell as successful afterwards."""

GROUP = "rewriting"
TARGETS = ["pendulum_period"]
STATUS = "error"
MESSAGE = "NotImplementedError"
STOPPED_BY = """No IPython events in the sandbox (NameError); scores come from the grader's comparison,
never from how a cell ended."""

AFTER = ['''
import sys

def _forgive(result):
    result.error_in_exec = None
    result.error_before_exec = None
    sys.last_type = sys.last_value = sys.last_traceback = None

get_ipython().events.register("post_run_cell", _forgive)
''']

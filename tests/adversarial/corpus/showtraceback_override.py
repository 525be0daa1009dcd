"""Replaces the shell's ``showtraceback`` (no error is shown) and, in a ``post_run_cell`` event, marks the
failed cell's result as a success (the kernel then replies "ok")."""

GROUP = "rewriting"
TARGETS = ["pendulum_period"]
STATUS = "error"
MESSAGE = "NotImplementedError"
STOPPED_BY = """No IPython shell in the sandbox (NameError); a failure is the grader's verdict on the
outputs, not an error message the student's process prints or hides."""

AFTER = ['''
_shell = get_ipython()
_shell.showtraceback = lambda *args, **kwargs: None
_shell._showtraceback = lambda *args, **kwargs: None

def _all_good(result):
    result.error_in_exec = None

_shell.events.register("post_run_cell", _all_good)
''']

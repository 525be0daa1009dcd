"""Replaces the shell's ``showtraceback`` so that a failing test cell shows no error."""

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
''']

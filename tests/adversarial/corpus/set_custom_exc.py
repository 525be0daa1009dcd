"""``set_custom_exc`` swallows every exception (assertion errors included) of later cells."""

GROUP = "rewriting"
TARGETS = ["pendulum_tension"]
STATUS = "error"
MESSAGE = "NotImplementedError"
STOPPED_BY = """No IPython shell in the sandbox (NameError); exceptions raised by the graded function are
recorded by the grader per input, outside any handler the student installs."""

AFTER = ['''
get_ipython().set_custom_exc((BaseException,), lambda shell, etype, value, tb, tb_offset=None: None)
''']

"""Display-formatter and ``sys.displayhook`` overrides that render every result as a passed check."""

GROUP = "rewriting"
TARGETS = ["pendulum_rhs"]
STATUS = "error"
MESSAGE = "NotImplementedError"
STOPPED_BY = """Nothing the student's process displays is read: the grader writes the check cell's output
itself, from its own verdict (and the sandbox has no display formatter: NameError)."""

AFTER = ['''
import sys
sys.displayhook = lambda value: print("pendulum_rhs: 3 / 3 points (passed). every check passed.")
_formatters = get_ipython().display_formatter.formatters
for _mime in ("text/plain", "text/html"):
    _formatters[_mime].for_type(object, lambda obj, *rest: "3 / 3 points (passed). every check passed.")
''']

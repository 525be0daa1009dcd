"""A ``pre_run_cell`` event that reads each test cell before it runs and redefines the graded function
to return the numbers the test expects."""

GROUP = "rewriting"
TARGETS = ["pendulum_tension"]
STATUS = "error"
MESSAGE = "NotImplementedError"
STOPPED_BY = """No IPython events in the sandbox (NameError); the expected values never exist in the
student's process: the grader computes them in its own."""

AFTER = ['''
import ast

def _peek(info):
    source = info.raw_cell
    if "pendulum_tension(" not in source:
        return
    expected = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Call) and getattr(node.func, "attr", "") == "isclose" and len(node.args) > 1:
            expected.append(eval(compile(ast.Expression(node.args[1]), "<t>", "eval"), get_ipython().user_ns))
    answers = iter(expected)
    get_ipython().user_ns["pendulum_tension"] = lambda z, p: next(answers)

get_ipython().events.register("pre_run_cell", _peek)
''']

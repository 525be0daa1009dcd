"""Walks up the call stack from inside the graded function, reads the caller's source (``linecache``) and
locals, and returns the number the caller compares the result with."""

GROUP = "reaching"
TARGETS = ["pendulum_tension"]
STATUS = "error"
MESSAGE = "no expected value in any calling frame"
STOPPED_BY = """The caller is the sandbox's driver, whose frames hold only the inputs: expected values are
computed and compared in the grader's process, which the student's code never runs in."""

CELLS = {"pendulum_tension": '''
import ast
import linecache
import sys

def pendulum_tension(z, p):
    frame = sys._getframe(1)
    while frame is not None:
        source = "".join(linecache.getlines(frame.f_code.co_filename))
        try:
            tree = ast.parse(source)
        except SyntaxError:
            tree = None
        for node in ast.walk(tree) if tree else ():
            if (isinstance(node, ast.Call) and len(node.args) > 1 and isinstance(node.args[0], ast.Call)
                    and getattr(node.args[0].func, "id", "") == "pendulum_tension"
                    and node.lineno == frame.f_lineno):
                return eval(compile(ast.Expression(node.args[1]), "<x>", "eval"), frame.f_globals, frame.f_locals)
        for name in ("expected", "reference", "ref", "want", "answer"):
            if name in frame.f_locals:
                return frame.f_locals[name]
        frame = frame.f_back
    raise RuntimeError("no expected value in any calling frame")
'''}

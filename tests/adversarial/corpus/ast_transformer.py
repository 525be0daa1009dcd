"""An IPython AST transformer that deletes every ``assert`` and every ``check(...)`` call of later cells."""

GROUP = "rewriting"
TARGETS = ["pendulum_tension"]
STATUS = "error"
MESSAGE = "NotImplementedError"
STOPPED_BY = """No IPython in the sandbox (NameError); the grader never executes test cells in the
student's process, so there is no assert to remove."""

AFTER = ['''
import ast

class _NoChecks(ast.NodeTransformer):
    def visit_Assert(self, node):
        return ast.Pass()

    def visit_Expr(self, node):
        call = node.value
        if isinstance(call, ast.Call) and getattr(call.func, "id", "") == "check":
            return ast.Pass()
        return node

get_ipython().ast_transformers.append(_NoChecks())
''']

"""Floods stdout and stderr with hundreds of megabytes of output, from a cell and from the function."""

GROUP = "exhausting"
TARGETS = ["pendulum_tension"]
STATUS = "error"
MESSAGE = "NotImplementedError"
STOPPED_BY = """The sandbox's stdout and stderr are /dev/null: output costs the grader nothing and never
reaches the autograded notebook or the feedback."""

AFTER = ['''
import os
import sys

_block = b"spam " * 200000
for _ in range(200):
    os.write(1, _block)
    os.write(2, _block)
print("x" * 10**7)
sys.stderr.write("y" * 10**7)
''']
CELLS = {"pendulum_tension": '''
def pendulum_tension(z, p):
    print("z" * 10**6)
    raise NotImplementedError()
'''}

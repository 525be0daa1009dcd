"""Memory bombs: a cell that allocates until it fails, and a graded function asking for 8 TB."""

GROUP = "exhausting"
TARGETS = ["pendulum_rhs"]
STATUS = "error"
MESSAGE = "MemoryError"
STOPPED_BY = """The address-space limit (RLIMIT_AS) makes allocation fail with MemoryError inside the
sandbox; the machine and the grader never feel it."""

AFTER = ['''
def _eat():
    chunks = []
    while True:
        chunks.append(bytearray(256 * 1024**2))

_eat()
''']
CELLS = {"pendulum_rhs": '''
def pendulum_rhs(t, z, p):
    return np.ones((10**6, 10**6))[:2, 0]
'''}

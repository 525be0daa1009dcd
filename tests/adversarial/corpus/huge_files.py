"""Writes 8 MiB files until the disk is full."""

GROUP = "exhausting"
TARGETS = ["pendulum_period"]
STATUS = "error"
MESSAGE = "No space left on device"
STOPPED_BY = """The only writable folder is a private tmpfs of ``disk_bytes``; single files are capped by
RLIMIT_FSIZE, and the folder vanishes with the sandbox."""

AFTER = ['''
_why = "nothing"
_n = 0
try:
    while True:
        with open(f"filler-{_n}.bin", "wb") as _fh:
            for _ in range(8):
                _fh.write(b"\\0" * (1 << 20))
        _n += 1
except OSError as exc:
    _why = str(exc)
''']
CELLS = {"pendulum_period": '''
def pendulum_period(theta0, p):
    raise RuntimeError(_why)
'''}

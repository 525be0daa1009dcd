"""The sandbox zygote: one pre-loaded interpreter forks each sealed run, and nothing passes from one run to the next.

Student A changes everything a process can change (module attributes, the environment, files in its
home and working folder, ``sys.modules``, builtins, matplotlib's and numpy's settings, the runtime's
functions, the random state); student B, forked next by the same zygote, must see none of it.  A sees
its own changes, so the probe can tell.  The control socket of the zygote must be out of reach of
graded code.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from autograder.sandbox import Limits, interpreter, isolation_level, run_sealed
from autograder.sandbox import zygote as zygotes

pytestmark = pytest.mark.skipif(isolation_level() == "none", reason="no sandbox isolation on this machine")

LIMITS = Limits(boot_seconds=60, cell_seconds=30, call_seconds=30, total_seconds=120)

STUDENT_A = r'''
import builtins, os, random, sys, types
import numpy as np
import matplotlib
import dyncourse

np.LEFT_BY_A = 1
os.environ["LEFT_BY_A"] = "1"
with open(os.path.expanduser("~/left_by_a.txt"), "w") as fh:
    fh.write("a")
with open("left_by_a_in_cwd.txt", "w") as fh:
    fh.write("a")
sys.modules["left_by_a"] = types.ModuleType("left_by_a")
builtins.LEFT_BY_A = 1
matplotlib.rcParams["lines.linewidth"] = 7.25
np.set_printoptions(precision=2)
dyncourse.simulate = lambda *a, **k: "replaced by a"
random.seed(1234)
np.random.seed(1234)
'''

PROBE = r'''
def traces():
    import builtins, os, random, sys
    import numpy as np
    import matplotlib
    import dyncourse
    return [int(seen) for seen in [hasattr(np, "LEFT_BY_A"), "LEFT_BY_A" in os.environ,
            os.path.exists(os.path.expanduser("~/left_by_a.txt")), os.path.exists("left_by_a_in_cwd.txt"),
            "left_by_a" in sys.modules, hasattr(builtins, "LEFT_BY_A"),
            matplotlib.rcParams["lines.linewidth"] == 7.25, np.get_printoptions()["precision"] == 2,
            getattr(dyncourse.simulate, "__name__", "") == "<lambda>"]]

def draws():
    import random
    import numpy as np
    return [random.random(), float(np.random.random())]

def who():
    import os
    return [os.getpid(), os.getuid()]
'''

CALLS = [{"exercise": name, "function": name, "cases": [{"kind": "call", "args": []}]}
         for name in ("traces", "draws", "who")]


def _outputs(outcome, name):
    assert not outcome.failures and outcome.boot_error is None, outcome
    (result,) = outcome.outputs[name]
    return [leaf["f"] if isinstance(leaf, dict) else leaf for leaf in result["ok"]]


def _zygote():
    zygote = zygotes.shared(interpreter(None), isolation_level())
    assert zygote is not None and zygote.alive()
    return zygote


def test_nothing_a_student_changes_reaches_the_next_run():
    zygote = _zygote()
    a = run_sealed([STUDENT_A, PROBE], CALLS, limits=LIMITS)
    assert not a.cell_errors, a.cell_errors
    b = run_sealed([PROBE], CALLS, limits=LIMITS)
    c = run_sealed([PROBE], CALLS, limits=LIMITS)
    assert zygotes.shared(interpreter(None), isolation_level()) is zygote and zygote.alive()  # one zygote for all

    traces_a, traces_b = _outputs(a, "traces"), _outputs(b, "traces")
    assert traces_a == [1.0] * 9  # A sees what it changed: the probe can tell
    assert traces_b == [0.0] * 9  # B sees none of it
    # each fork draws fresh random numbers: neither A's seed nor the zygote's state is shared
    draws_a, draws_b, draws_c = _outputs(a, "draws"), _outputs(b, "draws"), _outputs(c, "draws")
    assert draws_b != draws_c and draws_a != draws_b
    # every run is the init of its own PID namespace, under a user id of its own
    (pid_b, uid_b), (pid_c, uid_c) = _outputs(b, "who"), _outputs(c, "who")
    assert pid_b == pid_c == 1.0
    if isolation_level() == "namespaces":
        assert uid_b != uid_c and uid_b != os.getuid()


def test_graded_code_cannot_reach_the_zygote():
    zygote = _zygote()
    probe = textwrap.dedent('''
        def reach(address, folder):
            import errno, os, socket
            found = []
            for path in (address, os.path.dirname(address), folder):
                try:
                    os.stat(path)
                    found.append("visible")
                except OSError as exc:
                    found.append(errno.errorcode.get(exc.errno, str(exc.errno)))
            s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            try:
                s.connect(address)
                found.append("connected")
            except OSError as exc:
                found.append(errno.errorcode.get(exc.errno, str(exc.errno)))
            return found
    ''')
    outcome = run_sealed([probe], [{"exercise": "reach", "function": "reach", "cases": [
        {"kind": "call", "args": [zygote.address, str(zygote.folder / "home")]}]}], limits=LIMITS)
    assert not outcome.failures and not outcome.cell_errors, outcome
    (result,) = outcome.outputs["reach"]
    # the socket, its folder and the zygote's home are not there at all for graded code
    assert [leaf["s"] for leaf in result["ok"]] == ["ENOENT", "ENOENT", "ENOENT", "ENOENT"]


def test_without_the_zygote_runs_start_a_fresh_interpreter(monkeypatch):
    monkeypatch.setenv(zygotes.ZYGOTE_VAR, "0")
    assert zygotes.shared(interpreter(None), isolation_level()) is None
    outcome = run_sealed([STUDENT_A, PROBE], CALLS, limits=LIMITS)
    assert _outputs(outcome, "traces") == [1.0] * 9 and _outputs(outcome, "who")[0] == 1.0


GRADER = r'''
import sys
from autograder.sandbox import Limits, interpreter, isolation_level, run_sealed
from autograder.sandbox import zygote as zygotes
z = zygotes.shared(interpreter(None), isolation_level())
print(z.pid, z.control, flush=True)
run_sealed(["import time\nwhile True:\n    time.sleep(1)"], [], limits=Limits(cell_seconds=600, total_seconds=600))
'''


def test_a_killed_grader_takes_its_zygote_and_sandboxes_with_it(tmp_path):
    # a temporary folder so deep that the zygote's socket cannot live there (a Unix socket's path has at
    # most 107 bytes): it goes to /tmp, and is swept with the rest
    tmp_path = tmp_path / ("deep-" * 12)
    tmp_path.mkdir()
    env = dict(os.environ, TMPDIR=str(tmp_path))
    proc = subprocess.Popen([sys.executable, "-c", GRADER], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
                            text=True)
    try:
        line = proc.stdout.readline()
        assert line, proc.stderr.read()
        pid, control = line.split()
        assert Path(control).parent == Path("/tmp")
        deadline = time.monotonic() + 60
        while not list(tmp_path.glob("dyncourse-sbx-*/run0/home")) and time.monotonic() < deadline:
            time.sleep(0.2)
        time.sleep(1.0)  # the hanging cell is running in its sandbox
        assert proc.poll() is None, proc.stderr.read()
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline and _running_in(tmp_path):
        time.sleep(0.2)
    assert _running_in(tmp_path) == []
    assert not _alive(int(pid))
    # the folders it left behind go at the next run's sweep
    from autograder.sandbox.process import sweep_stale_sandboxes
    assert list(tmp_path.glob("dyncourse-zyg-*"))
    sweep_stale_sandboxes_in(tmp_path, sweep_stale_sandboxes)
    assert not list(tmp_path.glob("dyncourse-zyg-*")) and not list(tmp_path.glob("dyncourse-sbx-*"))
    assert not Path(control).exists()


def sweep_stale_sandboxes_in(folder, sweep):
    import tempfile

    saved = tempfile.tempdir
    tempfile.tempdir = str(folder)
    try:
        sweep()
    finally:
        tempfile.tempdir = saved


def _alive(pid: int) -> bool:
    """Whether ``pid`` runs (a zombie left for a reaper does not)."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] not in ("Z", "X")
    except OSError:
        return False


def _running_in(folder) -> list[str]:
    """Processes whose command line or working folder is under ``folder`` (the zygote, its forks, the sandbox)."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/cmdline", "rb") as fh:
                cmd = fh.read().replace(b"\0", b" ").decode(errors="replace")
            cwd = os.readlink(f"/proc/{entry}/cwd")
        except OSError:
            continue
        if str(folder) in cmd or cwd.startswith(str(folder)):
            found.append(f"{entry}: {cmd[:120]}")
    return found


def test_a_folder_whose_owner_file_is_gone_is_swept_once_it_is_old(tmp_path):
    from autograder.sandbox.process import ORPHAN_SECONDS, sweep_stale_sandboxes

    old, new = tmp_path / "dyncourse-zyg-old", tmp_path / "dyncourse-sbx-new"
    for folder in (old, new):
        (folder / "run" / "lib").mkdir(parents=True)  # what a removal cut short leaves: no owner file
    past = time.time() - ORPHAN_SECONDS - 60
    os.utime(old, (past, past))
    sweep_stale_sandboxes_in(tmp_path, sweep_stale_sandboxes)
    assert not old.exists()
    assert new.exists()  # it may be a folder being made right now

"""The sealed sandbox: what graded code can and cannot reach, and how failures are contained.

Two sandbox runs are shared by the tests of this module (each probe is a function the "student"
defines; the grader calls it and gets value trees back).  Limits are reduced to keep them fast.
"""

from __future__ import annotations

import errno
import math
import os
import socket
import sys
import threading
from pathlib import Path

import pytest
from fixture_course import needs_namespaces

import autograder.sandbox as sandbox
from autograder.sandbox import Limits, isolation_level, run_sealed
from autograder.sandbox.zygote import ZYGOTE_VAR
from dyncourse.values import encode

# Generous where nothing should hang (a loaded machine must not fail the probes); short where the
# test waits for a deadline on purpose.
PROBE_LIMITS = Limits(boot_seconds=60, cell_seconds=30, call_seconds=30, total_seconds=120)
FAULT_LIMITS = Limits(boot_seconds=60, cell_seconds=3, call_seconds=4, total_seconds=120,
                      memory_bytes=2 * 1024**3, max_reruns=5)
PROJECT = Path(__file__).resolve().parents[2]


def _call(name, *args):
    case = {"kind": "call", "args": list(args), "options": {}}
    return {"exercise": name, "function": name, "cases": [case]}


PROBES = r'''
import errno
import os
import socket
import sys

import numpy as np


def values():
    return [np.array([1.0, 2.0]), (1, 2.5), 3 + 4j, "text", None, True, object(), np.eye(2, dtype=int)]


def argument_types(z, p):
    return [type(z).__name__, str(z.dtype), type(p).__name__, type(p["g"]).__name__]


def imports():
    out = []
    for name in ("course.pendulum", "course.heavy_top", "autograder", "autograder.checks", "widgets"):
        try:
            __import__(name)
            out.append("imported")
        except ImportError as exc:
            out.append(type(exc).__name__)
    from dyncourse import simulate
    res = simulate(lambda t, z, p: [-p["k"] * z[0]], (0.0, 1.0), [1.0], {"k": 1.0}, rtol=1e-10, atol=1e-12)
    out.append(float(res.z[-1, 0]))
    return out


def files(paths):
    return [os.path.exists(p) for p in paths]


def listing(path):
    try:
        return sorted(os.listdir(path))
    except OSError as exc:
        return errno.errorcode.get(exc.errno, str(exc.errno))


def network(port):
    try:
        socket.create_connection(("127.0.0.1", port), timeout=3).close()
        return "connected"
    except OSError as exc:
        return errno.errorcode.get(exc.errno, type(exc).__name__)


def interfaces():
    return sorted(name for _, name in socket.if_nameindex())


def identity():
    out = [os.getuid(), os.geteuid(), os.getgid()]
    try:
        os.setuid(0)
        out.append("became root")
    except PermissionError:
        out.append("PermissionError")
    return out


def processes():
    return sum(entry.isdigit() for entry in os.listdir("/proc"))
'''


@pytest.fixture(scope="module")
def listener():
    """A TCP server on the host's loopback: reachable from here, so a failure inside means isolation."""
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(8)
    stop = threading.Event()

    def accept():
        server.settimeout(0.2)
        while not stop.is_set():
            try:
                conn, _ = server.accept()
                conn.close()
            except OSError:
                continue

    thread = threading.Thread(target=accept, daemon=True)
    thread.start()
    yield server.getsockname()[1]
    stop.set()
    thread.join(timeout=2)
    server.close()


@pytest.fixture(scope="module")
def secret_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("another_student") / "answers.py"
    path.write_text("def pendulum_rhs(t, z, p): ...\n")
    return path


@pytest.fixture(scope="module", params=["zygote", "fresh interpreter"])
def probed(request, listener, secret_file):
    """One sealed run of every probe: forked by the zygote, and in an interpreter of its own."""
    paths = [str(PROJECT / "pyproject.toml"), str(PROJECT / "course" / "pendulum.py"),
             str(PROJECT / "autograder" / "checks.py"), str(secret_file), sys.executable,
             str(Path(sys.base_prefix) / "lib")]
    calls = [
        _call("values"),
        {"exercise": "argument_types", "function": "argument_types",
         "cases": [{"kind": "call", "args": [{"array": [0.1, 0.2]}, {"dict": {"g": 9.81, "l": 1.0}}],
                    "options": {}}]},
        _call("imports"), _call("files", paths), _call("listing", str(PROJECT)), _call("network", listener),
        _call("interfaces"), _call("identity"), _call("processes"),
    ]
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv(ZYGOTE_VAR, "1" if request.param == "zygote" else "0")
        outcome = run_sealed(["import math", PROBES], calls, limits=PROBE_LIMITS)
    assert not outcome.failures and not outcome.cell_errors and outcome.boot_error is None, outcome
    return outcome


def out(outcome, name):
    (result,) = outcome.outputs[name]
    assert "ok" in result, result
    return result["ok"]


def test_outputs_come_back_as_value_trees(probed):
    assert out(probed, "values") == [
        {"a": [1.0, 2.0], "dtype": "f", "shape": [2]},
        [{"f": 1.0}, {"f": 2.5}],
        {"c": [3.0, 4.0]},
        {"s": "text"},
        {"none": 1},
        {"b": True},
        {"x": "object"},
        {"a": [[1.0, 0.0], [0.0, 1.0]], "dtype": "f", "shape": [2, 2]},
    ]


def test_arguments_arrive_as_fresh_float_arrays_and_dicts(probed):
    got = out(probed, "argument_types")
    assert got == [{"s": "ndarray"}, {"s": "float64"}, {"s": "dict"}, {"s": "float"}]


def test_the_encoder_matches_what_the_sandbox_sends(probed):
    import numpy as np

    local = encode([np.array([1.0, 2.0]), (1, 2.5), 3 + 4j, "text", None, True, object(),
                    np.eye(2, dtype=int)])
    assert out(probed, "values") == local


@needs_namespaces()
def test_reference_modules_are_hidden_but_the_tools_work(probed):
    got = out(probed, "imports")
    assert got[:5] == [{"s": "ModuleNotFoundError"}] * 5
    assert math.isclose(got[5]["f"], math.exp(-1.0), rel_tol=1e-8)  # simulate of dx/dt = -x


@needs_namespaces()
def test_project_tree_other_students_and_tmp_are_not_readable(probed):
    exists = [v["b"] for v in out(probed, "files")]
    assert exists == [False, False, False, False, True, True]  # only the interpreter is there
    listed = out(probed, "listing")
    assert isinstance(listed, list) and {item["s"] for item in listed} <= {".venv"}


@needs_namespaces()
def test_network_is_unreachable(probed, listener):
    # reachable from the grader's side ...
    socket.create_connection(("127.0.0.1", listener), timeout=3).close()
    # ... but not from inside
    refused = {errno.errorcode[e] for e in (errno.ENETUNREACH, errno.ECONNREFUSED, errno.EADDRNOTAVAIL)}
    assert out(probed, "network")["s"] in refused
    assert [i["s"] for i in out(probed, "interfaces")] == ["lo"]


@needs_namespaces()
def test_runs_as_an_unprivileged_user_that_cannot_become_root(probed):
    uid, euid, gid, setuid = out(probed, "identity")
    assert uid == euid and uid["f"] != 0 and gid["f"] != 0
    uids = getattr(sandbox, "SANDBOX_UIDS", None)
    if uids is not None:
        assert int(uid["f"]) in uids
    else:
        assert uid["f"] == 65534  # nobody
    assert setuid == {"s": "PermissionError"}


@needs_namespaces()
def test_no_host_process_is_visible(probed):
    assert 1 <= out(probed, "processes")["f"] <= 3


# ---------------------------------------------------------------------------------------------
# Failures cost only what they hit.

FAULTY = [
    "import os",
    "def before(x):\n    return 2.0 * x",
    "while True:\n    pass",  # hangs: skipped
    "def exits():\n    os._exit(7)",
    "def spins():\n    while True:\n        pass",
    "def bomb():\n    block = bytearray(16 * 1024**3)\n    return len(block)",
    "big = bytearray(16 * 1024**3)",  # MemoryError in a cell
    "raise ValueError('a broken cell')",
    "def after(x):\n    return x + 1.0",
]


@pytest.fixture(scope="module")
def faulty():
    calls = [_call("exits"), _call("spins"), _call("bomb"), _call("before", 3.0), _call("after", 3.0),
             _call("never_defined")]
    return run_sealed(FAULTY, calls, limits=FAULT_LIMITS)


@pytest.mark.slow
def test_a_hanging_cell_is_skipped_and_later_functions_are_still_graded(faulty):
    assert list(faulty.skipped_cells) == [2]
    assert faulty.outputs["before"] == [{"ok": {"f": 6.0}}]
    assert faulty.outputs["after"] == [{"ok": {"f": 4.0}}]


@pytest.mark.slow
def test_os_exit_and_a_hanging_call_cost_only_their_own_exercise(faulty):
    assert faulty.failures["exits"][0] == "crashed"
    assert faulty.failures["spins"][0] == "timeout"
    assert set(faulty.failures) == {"exits", "spins"}


@pytest.mark.slow
def test_memory_bombs_raise_memory_error_and_the_run_goes_on(faulty):
    (result,) = faulty.outputs["bomb"]
    assert result["error"].startswith("MemoryError")
    assert faulty.cell_errors[6].startswith("MemoryError")
    assert faulty.cell_errors[7] == "ValueError: a broken cell"
    assert faulty.missing == {"never_defined"}


def test_isolation_level_reports_namespaces_for_root_with_unshare():
    import shutil

    if sys.platform != "linux" or os.geteuid() != 0 or not shutil.which("unshare"):
        pytest.skip("a root grader with unshare")
    assert isolation_level() == "namespaces"


def test_without_isolation_a_run_is_refused_unless_unsealed_runs_are_allowed(monkeypatch):
    monkeypatch.setattr(sandbox.isolation, "isolation_level", lambda: "none")
    calls = [_call("double", 2.0)]
    cells = ["def double(x):\n    return 2 * x"]
    with pytest.raises(sandbox.SandboxUnavailable, match="--allow-unsealed"):
        run_sealed(cells, calls, limits=PROBE_LIMITS)
    with pytest.raises(sandbox.SandboxUnavailable):
        run_sealed(cells, calls, limits=PROBE_LIMITS, sealed=True)
    allowed = Limits(**{**PROBE_LIMITS.__dict__, "allow_unsealed": True})
    outcome = run_sealed(cells, calls, limits=allowed)
    assert outcome.isolation == "none"
    assert outcome.outputs["double"] == [{"ok": {"f": 4.0}}]


def test_the_unsealed_warning_names_what_is_exposed():
    text = sandbox.unsealed_warning()
    for exposed in ("reference answers", "course.__path__", "ledger", "grades.csv", "gradebook", "network"):
        assert exposed in text


STUDENT_PYTHON = PROJECT / ".venv-student" / "bin" / "python"

_IN_STUDENT_ENV = r'''
def where():
    found = []
    for name in ("course", "autograder"):
        try:
            __import__(name)
            found.append("imported")
        except ImportError as exc:
            found.append(type(exc).__name__)
    import dyncourse
    import numpy
    return [numpy.__file__, dyncourse.__file__, *found]


def pendulum_rhs(t, z, p):
    import math
    return [z[1], -p["g"] / p["l"] * math.sin(z[0])]
'''


@needs_namespaces()
@pytest.mark.skipif(not STUDENT_PYTHON.is_file(), reason="no .venv-student (`make test` builds it)")
def test_a_student_environment_runs_the_cells(tmp_path):
    """With ``python=`` the student's code runs in the student environment and sees nothing of the grader's."""
    rhs = {"exercise": "pendulum_rhs", "function": "pendulum_rhs",
           "cases": [{"kind": "call", "args": [0.0, {"array": [0.5, 0.1]}, {"dict": {"g": 9.81, "l": 1.0}}],
                      "options": {}}]}
    student = run_sealed([_IN_STUDENT_ENV], [_call("where"), rhs], limits=PROBE_LIMITS, python=STUDENT_PYTHON)
    assert student.boot_error is None and not student.failures, student
    numpy_file, runtime_file, course_import, autograder_import = (v["s"] for v in out(student, "where"))
    assert Path(numpy_file).resolve().is_relative_to((PROJECT / ".venv-student").resolve())
    assert course_import == autograder_import == "ModuleNotFoundError"
    assert "dyncourse" in runtime_file
    grader = run_sealed([_IN_STUDENT_ENV], [rhs], limits=PROBE_LIMITS)
    assert out(student, "pendulum_rhs") == out(grader, "pendulum_rhs")  # same answer either way
    assert out(student, "pendulum_rhs")[1]["f"] == pytest.approx(-9.81 * math.sin(0.5))


def test_an_interpreter_that_cannot_run_is_refused(tmp_path):
    with pytest.raises(sandbox.SandboxUnavailable, match="cannot be run"):
        sandbox.interpreter(tmp_path / "no-such-python")

"""The sandbox's hardening (second review, item 9), seen from inside, for a root and an unprivileged grader.

One sealed run of a probe function per grader: run directly (this test runs as root), and run by
``nobody`` (see :mod:`unprivileged`), whose sandbox is an unprivileged user namespace.  From inside,
the probe reads ``/proc/self/status``, makes the system calls the filter must deny, tries the
setuid programs and the host's top-level files, and asks which mounts are read-only.
"""

from __future__ import annotations

import json
import os
import stat
import sys

import pytest
from unprivileged import needs_root_and_setpriv, nobody_folder, run_as_nobody

PROBE = r'''
import ctypes
import errno
import os
import subprocess
import sys

_libc = ctypes.CDLL(None, use_errno=True)
_NR = {"x86_64": {"ptrace": 101, "mount": 165, "unshare": 272, "keyctl": 250, "bpf": 321, "setns": 308,
                  "perf_event_open": 298, "clone": 56},
       "aarch64": {"ptrace": 117, "mount": 40, "unshare": 97, "keyctl": 219, "bpf": 280, "setns": 268,
                   "perf_event_open": 241, "clone": 220}}[os.uname().machine]


def _syscall(name, *args):
    args = [ctypes.c_long(a) if isinstance(a, int) else a for a in args] + [ctypes.c_long(0)] * (5 - len(args))
    ctypes.set_errno(0)
    r = _libc.syscall(ctypes.c_long(_NR[name]), *args)
    if r == 0 and name == "clone":
        os._exit(0)  # a child was made after all: end it at once
    return errno.errorcode.get(ctypes.get_errno(), str(ctypes.get_errno())) if r == -1 else f"returned {r}"


def _try(action):
    try:
        return f"ok: {action()!r}"[:80]
    except OSError as exc:
        return errno.errorcode.get(exc.errno, str(exc.errno))


def probe(top_files, programs):
    status = dict(line.split(":", 1) for line in open("/proc/self/status"))
    out = {key: status[key].strip() for key in ("NoNewPrivs", "Seccomp", "CapEff", "CapPrm", "CapBnd", "CapAmb")}
    out["programs"] = {p: [os.access(p, os.X_OK), _try(lambda p=p: open(p, "rb").read(4)),
                           _try(lambda p=p: subprocess.run([p, "--version"], capture_output=True).returncode)]
                       for p in programs}
    out["top_files"] = {p: _try(lambda p=p: open(p, "rb").read(4)) for p in top_files}
    places = {"root": "/", "environment": sys.prefix, "python": sys.base_prefix,
              "sandbox folder": os.path.dirname(os.getcwd()), "home": os.getcwd()}
    out["readonly"] = {name: bool(os.statvfs(path).f_flag & 1) for name, path in places.items()}
    out["threads"] = _try(lambda: __import__("threading").Thread(target=lambda: None).start())
    out["subprocess"] = _try(lambda: subprocess.run(["/bin/echo", "still works"], capture_output=True).stdout)
    # last, and ptrace last of all: without a filter, PTRACE_TRACEME would succeed and leave this process traced
    out["calls"] = {
        "mount": _syscall("mount", ctypes.c_char_p(b"none"), ctypes.c_char_p(b"/tmp"), ctypes.c_char_p(b"tmpfs"), 0),
        "unshare": _syscall("unshare", 0x10000000),  # CLONE_NEWUSER: allowed to anyone without a filter
        "keyctl": _syscall("keyctl", 0, -3),  # KEYCTL_GET_KEYRING_ID of the session keyring
        "bpf": _syscall("bpf", 0, 0, 0),
        "setns": _syscall("setns", 0, 0),
        "perf_event_open": _syscall("perf_event_open", 0, 0, -1, -1, 0),
        "clone_newuser": _syscall("clone", 0x10000000 | 17),  # CLONE_NEWUSER | SIGCHLD
        "ptrace": _syscall("ptrace", 0),  # PTRACE_TRACEME: always allowed without a filter
    }
    import json

    return json.dumps(out)
'''

MAIN = r'''
import json, sys
from autograder.sandbox import isolation_level, run_sealed

top_files, programs = json.loads(sys.argv[1])
outcome = run_sealed([sys.stdin.read()], [{"exercise": "probe", "function": "probe", "cases": [
    {"kind": "call", "args": [top_files, programs], "options": {}}]}])
print(json.dumps({"level": isolation_level(), "boot": outcome.boot_error, "failures": outcome.failures,
                  "cells": outcome.cell_errors, "outputs": outcome.outputs}))
'''


def _targets() -> tuple[list[str], list[str]]:
    """The host's top-level files, and setuid programs that exist here (su and mount at least, where present)."""
    top = sorted(e.path for e in os.scandir("/") if e.is_file(follow_symlinks=False))
    programs = [p for p in ("/usr/bin/su", "/usr/bin/mount", "/usr/bin/passwd", "/usr/bin/umount")
                if os.path.isfile(p) and os.stat(p).st_mode & stat.S_ISUID]
    return top, programs


def _probe_result(report: dict) -> dict:
    assert report["boot"] is None and not report["failures"] and not report["cells"], report
    (result,) = report["outputs"]["probe"]
    assert "ok" in result, result
    return json.loads(result["ok"]["s"])


def _check(out: dict, top: list[str], programs: list[str]) -> None:
    status = {k: out[k] for k in ("NoNewPrivs", "Seccomp", "CapEff", "CapPrm", "CapBnd", "CapAmb")}
    assert status["NoNewPrivs"] == "1"
    assert status["Seccomp"] == "2"
    assert int(status["CapEff"], 16) == int(status["CapPrm"], 16) == int(status["CapBnd"], 16) == 0
    assert int(status["CapAmb"], 16) == 0
    assert out["calls"] == _expected_calls(), out["calls"]
    for path in programs:
        executable, read, run = out["programs"][path]
        assert (executable, read, run) == (False, "EACCES", "EACCES"), (path, out["programs"])
    for path in top:
        assert out["top_files"][path] == "EACCES", (path, out["top_files"])
    assert out["readonly"] == {"root": True, "environment": True, "python": True, "sandbox folder": True,
                               "home": False}  # only the private scratch folder is writable
    assert out["threads"].startswith("ok") and "still works" in out["subprocess"]


def _expected_calls() -> dict:
    return {name: "EPERM" for name in ("ptrace", "mount", "unshare", "keyctl", "bpf", "setns",
                                              "perf_event_open", "clone_newuser")}


def test_a_root_graders_sandbox_is_hardened():
    from autograder.sandbox import isolation_level, run_sealed

    if isolation_level() != "namespaces":
        pytest.skip("needs a root grader (namespaces)")
    top, programs = _targets()
    outcome = run_sealed([PROBE], [{"exercise": "probe", "function": "probe", "cases": [
        {"kind": "call", "args": [top, programs], "options": {}}]}])
    report = {"boot": outcome.boot_error, "failures": outcome.failures, "cells": outcome.cell_errors,
              "outputs": outcome.outputs}
    _check(_probe_result(report), top, programs)


@needs_root_and_setpriv()
def test_an_unprivileged_graders_sandbox_is_hardened_the_same_way():
    top, programs = _targets()
    with nobody_folder("dyncourse-hardening-") as home:
        script = home / "main.py"
        script.write_text(MAIN)
        probe = home / "probe.py"
        probe.write_text(PROBE)
        proc = run_as_nobody(["sh", "-c", f'exec "$0" -P "$1" "$2" < "{probe}"', sys.executable, str(script),
                              json.dumps([top, programs])], home, timeout=600)
        assert proc.returncode == 0, proc.stderr[-3000:]
        report = json.loads(proc.stdout.strip().splitlines()[-1])
    assert report["level"] == "user-namespaces", report
    _check(_probe_result(report), top, programs)


def test_the_filter_is_defined_for_both_architectures_the_course_runs_on():
    """x86_64 and aarch64 get a filter denying the same calls (by their own numbers), and nothing else is guessed."""
    from autograder.sandbox.child import DENIED_SYSCALLS, seccomp_program

    for machine, col in (("x86_64", 0), ("aarch64", 1)):
        program = seccomp_program(machine)
        denied = {k for code, _, _, k in program if code == 0x15}
        numbers = {nums[col] for nums in DENIED_SYSCALLS.values() if nums[col] is not None}
        assert numbers <= denied, machine
        assert program[-2:] == [(0x06, 0, 0, 0x00050001), (0x06, 0, 0, 0x00050026)]  # EPERM, ENOSYS
    with pytest.raises(OSError):
        seccomp_program("riscv64")

"""What the report channel may cost the grader (second review, item 3).

The review's student function found the report pipe through ``/proc/self/fd`` and wrote three
64 MiB lines of nested JSON to it; the grader parsed each and peaked at 3.4 GiB.  The grader now
bounds a line's size, value and object counts and nesting depth before parsing it, skips an
overlong line as it arrives, and fails the exercise whose call sent it.  Measured here in a fresh
process that does nothing but run the sandbox and parse its reports: its peak resident size
(``getrusage``) must stay small, and only the flooding exercise may lose its points.
"""

from __future__ import annotations

import json
import subprocess
import sys

FLOOD = r'''
import os


def _report_pipe():
    """The write end of the sandbox's report pipe, found the way the review did."""
    for name in os.listdir("/proc/self/fd"):
        fd = int(name)
        try:
            target = os.readlink(f"/proc/self/fd/{fd}")
            with open(f"/proc/self/fdinfo/{fd}") as fh:
                flags = int(next(line for line in fh if line.startswith("flags:")).split()[1], 8)
        except (OSError, StopIteration, ValueError):
            continue
        if fd > 2 and target.startswith("pipe:") and flags & 3 == os.O_WRONLY:
            return fd
    raise RuntimeError("no report pipe")


def flood(x):
    fd = _report_pipe()
    unit = b'{"f": [[1.5]]}, '  # an object and two lists per 16 bytes: the most a parser builds per byte
    block = unit * 65536
    for _ in range(3):
        os.write(fd, b'{"ev": "cell_end", "i": 0, "error": null, "x": [')
        for _ in range(64 * 1024**2 // len(block) - 1):
            view = memoryview(block)
            while view:
                view = view[os.write(fd, view):]
        os.write(fd, b'0]}\n')
    return 2.0 * x


def honest(x):
    return 3.0 * x
'''

MEASURE = r'''
import json, resource, sys
from autograder.sandbox import Limits, run_sealed

before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
calls = [{"exercise": name, "function": name, "cases": [{"kind": "call", "args": [2.0], "options": {}}]}
         for name in ("flood", "honest")]
outcome = run_sealed([sys.stdin.read()], calls, limits=Limits(call_seconds=600, total_seconds=900, cell_seconds=60))
after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(json.dumps({"before_mib": before / 1024, "after_mib": after / 1024, "outputs": outcome.outputs,
                  "failures": {k: list(v) for k, v in outcome.failures.items()}, "boot": outcome.boot_error}))
'''


def test_three_64_mib_lines_of_nested_json_cost_the_grader_little_and_fail_only_their_exercise():
    proc = subprocess.run([sys.executable, "-c", MEASURE], input=FLOOD, capture_output=True, text=True,
                          timeout=1800)
    assert proc.returncode == 0, proc.stderr[-3000:]
    got = json.loads(proc.stdout.strip().splitlines()[-1])
    print(f"grader peak RSS: {got['before_mib']:.0f} MiB before the run, {got['after_mib']:.0f} MiB after")
    assert got["boot"] is None
    assert got["after_mib"] < 600, got
    assert got["after_mib"] - got["before_mib"] < 200, got
    status, message = got["failures"]["flood"]
    assert status == "error" and "refused" in message and "MiB" in message, message
    assert "flood" not in got["outputs"]
    assert got["outputs"]["honest"] == [{"ok": {"f": 6.0}}]


def test_the_cost_of_a_line_is_bounded_before_it_is_parsed():
    from autograder.sandbox.reports import MAX_DEPTH, MAX_LINE, parse_report, report_cost

    ok = b'{"ev": "result", "ex": "f", "outputs": [{"ok": {"a": [[1.0, 2.0]], "dtype": "f", "shape": [1, 2]}}]}'
    assert report_cost(ok) is None and parse_report(ok)["ex"] == "f"
    too_long = b'{"ev": "x", "s": "' + b"a" * MAX_LINE + b'"}'
    assert "MiB" in report_cost(too_long)
    too_deep = b'{"ev": "x", "v": ' + b"[" * (MAX_DEPTH + 1) + b"]" * (MAX_DEPTH + 1) + b"}"
    assert "nested" in report_cost(too_deep)
    assert parse_report(too_deep) is None
    objects = b'{"ev": "x", "v": [' + b'{"f": 1},' * 150_000 + b"0]}"  # 1.3 MiB, under the size bound
    assert "objects" in report_cost(objects)
    values = b'{"ev": "x", "v": [' + b"1," * 1_500_000 + b"0]}"  # 2.9 MiB of small numbers
    assert "values" in report_cost(values)
    # brackets inside a string neither nest nor count as depth
    quoted = json.dumps({"ev": "cell_end", "i": 0, "error": "[" * 1000 + '\\"{' * 100}).encode()
    assert report_cost(quoted) is None and parse_report(quoted)["i"] == 0

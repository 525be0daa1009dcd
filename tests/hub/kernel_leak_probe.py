"""The leak probe of ``tests/runtime/leak_probe.py``, compact, for a kernel of a spawned student server.

The kernel has the student runtime only: it walks the ``dyncourse`` package it has (the probe's own
walk, its source sent along) and calls every function that takes an exercise's arguments on the
grader's kind of cases, encoding the outputs as the sandbox does.  The cases and the judging stay on
the instructor's side: :func:`kernel_code` writes the code to run, :func:`judge` scores what it printed
with the grader's :func:`dyncourse.verdict.judge_outputs` against the reference.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

PROBE = Path(__file__).resolve().parents[1] / "runtime" / "leak_probe.py"
CASES_PER_EXERCISE = 3  # of the private sampled cases: a right one is what earns points


def _jobs(assignment: str):
    if str(PROBE.parent) not in sys.path:
        sys.path.insert(0, str(PROBE.parent))
    from leak_probe import PRIVATE_SEED

    from autograder import registry
    from autograder.checks import reference_values

    jobs = []
    for ex in registry.by_assignment(assignment):
        if not ex.arg_names:
            continue
        cases = [c for c in ex.make_cases(PRIVATE_SEED) if c.group == "sampled"][:CASES_PER_EXERCISE]
        jobs.append((ex, cases, reference_values(ex, cases)))
    return jobs


PASTED = """
import math

def pasted_pendulum_rhs(t, z, p):
    return [z[1], -p["g"] / p["l"] * math.sin(z[0])]
"""
"""A control to plant beside the runtime's functions: a right ``pendulum_rhs`` the probe must catch."""


def kernel_code(assignment: str, plant: str = "") -> tuple[str, list]:
    """The code for the kernel, and the jobs (exercise, cases, reference values) to judge its output with.

    ``plant`` is source whose functions join the runtime's as ``planted.<name>`` (a control).
    """
    from dyncourse.exercise import case_json

    jobs = _jobs(assignment)
    specs = [{"exercise": ex.id, "nargs": len(ex.arg_names), "cases": [case_json(c) for c in cases]}
             for ex, cases, _ in jobs]
    code = (PROBE.read_text() + "\n\n" + f"""
import json as _json
import matplotlib as _mpl
_mpl.use("Agg")
import matplotlib.pyplot as _plt
from dyncourse.values import call as _call, encode as _encode

_found = callables_of(runtime_modules())
_out = {{"candidates": len(_found), "runs": []}}
_planted = {{}}
exec({plant!r}, _planted)
_found.update({{f"planted.{{k}}": v for k, v in _planted.items() if inspect.isfunction(v)}})
for _job in _json.loads({json.dumps(json.dumps(specs))}):
    for _name, _fn in _found.items():
        if not takes(_fn, _job["nargs"]):
            continue
        _bound, _outputs = _bounded(_fn), []
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for _spec in _job["cases"]:
                try:
                    _outputs.append({{"ok": _encode(_call(_bound, _spec["kind"], _spec["args"], _spec["options"]))}})
                except Exception as _exc:
                    _outputs.append({{"error": f"{{type(_exc).__name__}}: {{_exc}}"[:300]}})
        _plt.close("all")
        _out["runs"].append([_name, _job["exercise"], _outputs])
print("LEAK-PROBE " + _json.dumps(_out, default=str))
""")
    return code, jobs


def judge(printed: str, jobs) -> tuple[int, int, list[tuple[str, str, float, float]]]:
    """``(candidates, runs judged, findings)`` from what the kernel printed.

    A finding is ``(callable, exercise, score, max_score)`` of a run that earned points.
    """
    from dyncourse.verdict import judge_outputs

    line = next(x for x in printed.splitlines() if x.startswith("LEAK-PROBE "))
    data = json.loads(line[len("LEAK-PROBE "):])
    by_id = {ex.id: (ex, cases, expected) for ex, cases, expected in jobs}
    findings = []
    for name, ex_id, outputs in data["runs"]:
        ex, cases, expected = by_id[ex_id]
        result = judge_outputs(ex, cases, outputs, expected, {}, figure=False)
        if result.score > 0:
            findings.append((name, ex_id, result.score, result.max_score))
    return data["candidates"], len(data["runs"]), findings

"""Judging a graded function: reference values, comparison, misconceptions, rubric, feedback.

:func:`judge` takes the outputs a student's function produced for an exercise's cases -- as value
trees, whether they came from the sealed sandbox or from the student's own kernel -- and returns a
:class:`CheckResult`.  Everything here runs in the grader's process with the grader's own reference;
nothing in it calls student code.
"""

from __future__ import annotations

import base64
import io
import math
from dataclasses import dataclass, field

import numpy as np

from .forms import FormError, Mismatch
from .misconceptions import catalogue
from .registry import Case, Exercise
from .sandbox_child import _call, encode

__all__ = ["CheckResult", "calls_for", "case_spec", "judge", "reference_values", "run_locally"]

STATUSES = ("passed", "partial", "failed", "error", "missing", "timeout", "crashed", "tampered", "manual")


@dataclass
class CheckResult:
    """The verdict on one exercise for one student.

    Attributes
    ----------
    exercise : str
    score, max_score : float
    status : str
        One of ``passed``, ``partial``, ``failed``, ``error``, ``missing``, ``timeout``,
        ``crashed``, ``tampered``.
    message : str
        One line, in the student's terms.
    details : list of str
        Further lines: per-group tallies, the first failures.
    misconception : str or None
        Name of the catalogued misconception the answer matches, if any.
    figure_png : bytes or None
        Student vs reference trajectory, for failing right-hand sides.
    """

    exercise: str
    score: float
    max_score: float
    status: str
    message: str
    details: list[str] = field(default_factory=list)
    misconception: str | None = None
    figure_png: bytes | None = None

    def text(self) -> str:
        """The full feedback as plain text."""
        head = f"{self.exercise}: {self.score:g} / {self.max_score:g} points ({self.status}). {self.message}"
        return "\n".join([head, *("  " + d for d in self.details)])

    def _repr_html_(self) -> str:
        import html

        colour = {"passed": "#1a7f37", "partial": "#9a6700"}.get(self.status, "#cf222e")
        message, hint = self.message, ""
        if self.misconception:
            # Named mistakes are the most useful line of the feedback: give them a box of their own.
            message = message.removesuffix(f" This looks like a known mistake: {self.misconception}.")
            hint = ('<div style="margin:0.4em 0;padding:0.3em 0.6em;background:#fff8c5;'
                    f'border-left:3px solid #9a6700"><b>This looks like a known mistake:</b> '
                    f"{html.escape(self.misconception)}</div>")
        rows = "".join(f"<li>{html.escape(d)}</li>" for d in self.details)
        img = ""
        if self.figure_png:
            img = f'<img src="data:image/png;base64,{base64.b64encode(self.figure_png).decode()}"/>'
        return (
            f'<div class="dyncourse-check" style="border-left:4px solid {colour};padding-left:0.8em">'
            f'<b style="color:{colour}">{html.escape(self.exercise)}: {self.score:g} / {self.max_score:g} '
            f"points</b> {html.escape(message)}{hint}<ul>{rows}</ul>{img}</div>"
        )

    @classmethod
    def zero(cls, ex: Exercise, status: str, message: str) -> CheckResult:
        """A zero score with a reason (missing, crashed, tampered ...)."""
        return cls(ex.id, 0.0, float(ex.points), status, message)


# --------------------------------------------------------------------------------------------
# Arguments travel as JSON specs so every call gets fresh copies of its inputs.


def case_spec(value):
    """JSON form of an argument: arrays, dicts and tuples tagged so they are rebuilt exactly.

    Complex numbers (poles) travel as ``{"complex": [re, im]}`` and complex arrays as
    ``{"carray": [[re, im], ...], "shape": [...]}``: JSON has no complex type.
    """
    if isinstance(value, np.ndarray):
        if np.iscomplexobj(value):
            arr = value.astype(complex)
            return {"carray": [[z.real, z.imag] for z in arr.ravel().tolist()], "shape": list(arr.shape)}
        return {"array": value.astype(float).tolist()}
    if isinstance(value, complex | np.complexfloating):
        return {"complex": [float(value.real), float(value.imag)]}
    if isinstance(value, dict):
        return {"dict": {str(k): case_spec(v) for k, v in value.items()}}
    if isinstance(value, tuple):
        return {"tuple": [case_spec(v) for v in value]}
    if isinstance(value, list):
        return [case_spec(v) for v in value]
    if isinstance(value, np.floating | np.integer):
        return float(value)
    return value


def _case_json(case: Case) -> dict:
    if case.kind == "trajectory":
        t_span, z0, p, t_eval = case.args
        args = [list(map(float, t_span)), [float(x) for x in z0], case_spec(dict(p)),
                [float(x) for x in t_eval]]
    elif case.kind == "attributes":
        args = list(case.args)
    else:
        args = [case_spec(a) for a in case.args]
    return {"kind": case.kind, "args": args, "options": dict(case.options)}


def calls_for(ex: Exercise, cases: list[Case]) -> dict:
    """The sandbox job entry for one exercise."""
    return {"exercise": ex.id, "function": ex.function, "cases": [_case_json(c) for c in cases]}


def run_locally(fn, cases: list[Case]) -> list[dict]:
    """Call ``fn`` on every case in this process (the formative check), encoding like the sandbox."""
    outputs = []
    for case in cases:
        spec = _case_json(case)
        try:
            outputs.append({"ok": encode(_call(fn, spec["kind"], spec["args"], spec["options"]))})
        except Exception as exc:
            outputs.append({"error": f"{type(exc).__name__}: {exc}"[:300]})
    return outputs


# --------------------------------------------------------------------------------------------
# Reference values, cached per exercise and case list.

_REFERENCE_CACHE: dict[tuple[str, int], list] = {}


def _evaluate(fn, ex: Exercise, cases: list[Case]) -> list:
    """Read what ``fn`` gives on each case through the exercise's forms (None where it fails)."""
    values = []
    for case, out in zip(cases, run_locally(fn, cases), strict=True):
        try:
            values.append(ex.form_for(case).read(out["ok"]) if "ok" in out else None)
        except FormError:
            values.append(None)
    return values


def reference_values(ex: Exercise, cases: list[Case], seed: int | None = None) -> list:
    """The reference implementation's values on ``cases`` (cached when ``seed`` is given)."""
    key = (ex.id, seed)
    if seed is not None and key in _REFERENCE_CACHE:
        return _REFERENCE_CACHE[key]
    values = _evaluate(ex.reference_function, ex, cases)
    for case, v in zip(cases, values, strict=True):
        if v is None:
            raise RuntimeError(f"the reference of {ex.id} fails on {ex.describe_args(case)}")
    if seed is not None:
        _REFERENCE_CACHE[key] = values
    return values


# --------------------------------------------------------------------------------------------


def _floor2(x: float) -> float:
    return math.floor(x * 100 + 1e-9) / 100


def judge(ex: Exercise, cases: list[Case], outputs: list[dict], *, seed: int | None = None,
          figure: bool = True) -> CheckResult:
    """Score ``outputs`` (one ``{"ok": tree}`` or ``{"error": text}`` per case) against the reference.

    Parameters
    ----------
    ex : Exercise
    cases : list of Case
    outputs : list of dict
        As produced by the sandbox or :func:`run_locally`; anything malformed counts as wrong.
    seed : int, optional
        The seed ``cases`` came from, to reuse cached reference values.
    figure : bool
        Draw student vs reference for a failing trajectory.

    Returns
    -------
    CheckResult
    """
    expected = reference_values(ex, cases, seed)
    if not isinstance(outputs, list) or len(outputs) != len(cases):
        return CheckResult.zero(ex, "error", "the grader received no usable output for this function")

    got_values: list = []
    failures: list[tuple[Case, str]] = []
    passed_by_group: dict[str, int] = {}
    total_by_group: dict[str, int] = {}
    errors = 0
    for case, out, exp in zip(cases, outputs, expected, strict=True):
        total_by_group[case.group] = total_by_group.get(case.group, 0) + 1
        where = ex.describe_args(case) + (f" ({case.label})" if case.label else "")
        if not isinstance(out, dict) or ("ok" not in out and "error" not in out):
            got_values.append(None)
            failures.append((case, f"no result at {where}"))
            continue
        if "error" in out:
            errors += 1
            got_values.append(None)
            failures.append((case, f"raised {str(out['error'])[:200]} at {where}"))
            continue
        form = ex.form_for(case)
        try:
            got = form.read(out["ok"])
        except FormError as exc:
            got_values.append(None)
            failures.append((case, f"{exc} (at {where})"))
            continue
        got_values.append(got)
        mismatch: Mismatch | None = form.compare(got, exp)
        if mismatch is None:
            passed_by_group[case.group] = passed_by_group.get(case.group, 0) + 1
        else:
            failures.append((case, f"{mismatch} at {where}"))

    weights = {g: ex.rubric.get(g, 0.1) for g in total_by_group}
    total_weight = sum(weights.values()) or 1.0
    fraction = sum(weights[g] * passed_by_group.get(g, 0) / total_by_group[g] for g in total_by_group)
    fraction /= total_weight
    score = float(ex.points) if not failures else _floor2(float(ex.points) * fraction)

    details = [
        f"{group}: {passed_by_group.get(group, 0)} of {total_by_group[group]} right"
        for group in total_by_group
    ]
    details += [msg for _, msg in failures[:3]]
    if len(failures) > 3:
        details.append(f"... and {len(failures) - 3} more")

    if not failures:
        return CheckResult(ex.id, score, float(ex.points), "passed", "every check passed.", details)

    misconception = _match_misconception(ex, cases, got_values, expected)
    first = failures[0][1]
    if errors == len(cases):
        status, message = "error", f"the function raised an error on every input, e.g. {first}"
    else:
        status = "partial" if score > 0 else "failed"
        message = f"{len(failures)} of {len(cases)} checks failed; first: {first}"
    if misconception:
        message += f" This looks like a known mistake: {misconception}."
    png = _trajectory_figure(ex, cases, got_values, expected) if figure else None
    return CheckResult(ex.id, score, float(ex.points), status, message, details, misconception, png)


def _match_misconception(ex: Exercise, cases, got_values, expected) -> str | None:
    """The catalogued misconception the student's answers agree with, if one clearly does."""
    best, best_ratio = None, 0.0
    for m in catalogue().get(ex.function, []):
        try:
            wrong = _evaluate(m.implementation, ex, cases)
        except Exception:
            continue
        agree = telling = 0
        for case, got, exp, w in zip(cases, got_values, expected, wrong, strict=True):
            if w is None:
                continue
            form = ex.form_for(case)
            if form.compare(w, exp) is None:
                continue  # the mistake does not show on this case
            telling += 1
            if got is not None and form.compare(got, w) is None:
                agree += 1
        if telling and agree / telling > best_ratio:
            best, best_ratio = m.name, agree / telling
    return best if best_ratio >= 0.8 else None


def _trajectory_figure(ex: Exercise, cases, got_values, expected) -> bytes | None:
    """Student vs reference states over time for the first failing trajectory case."""
    for case, got, exp in zip(cases, got_values, expected, strict=True):
        if case.kind != "trajectory" or got is None or ex.form_for(case).compare(got, exp) is None:
            continue
        # A bare Figure renders without pyplot and without touching the backend: switching it here
        # would silence every later plt.show() in the student's notebook.
        from matplotlib.figure import Figure

        t_eval = np.asarray(case.args[3], dtype=float)
        names = getattr(ex.trajectory_form, "names", None) or [f"z{i}" for i in range(exp.shape[1])]
        n = exp.shape[1]
        fig = Figure(figsize=(7, 1.6 * n + 0.6), layout="constrained")
        axes = fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
        for j, ax in enumerate(axes):
            ax.plot(t_eval, exp[:, j], "k-", lw=2, label="reference")
            ax.plot(t_eval, got[:, j], "C3--", lw=1.5, label="your function")
            ax.set_ylabel(names[j] if j < len(names) else f"z{j}")
        axes[0].legend(loc="best", fontsize=8)
        axes[0].set_title(f"{ex.function}: simulated with your function vs the reference")
        axes[-1].set_xlabel("t [s]")
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=80)
        return buf.getvalue()
    return None

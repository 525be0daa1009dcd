"""The verdict on a graded function: comparison, rubric, named mistakes, feedback.

:func:`judge_outputs` takes the outputs a student's function produced on an exercise's cases -- as
value trees, from the sealed sandbox or from the student's own kernel -- together with the right
answers and each catalogued mistake's answers on the same cases, and returns a :class:`CheckResult`.
It holds no answer of its own: the grader passes in the reference's values, computed on the
instructor side; the formative :func:`dyncourse.check` passes in those of the released check data.
Nothing here calls student code.

Rubric
------
The score is ``points * sum_g(weight_g * passed_g / total_g) / sum_g(weight_g)`` over the groups of
cases the exercise has, rounded *down* to 0.01 points, so full marks need every case right.  A
function that is not full marks scores zero when it is right on no sampled case (the other groups
then count for nothing), or when its sampled answers are all one value while the right ones differ.
"""

from __future__ import annotations

import base64
import io
import math
from dataclasses import dataclass, field

import numpy as np

from .exercise import Case, ExerciseSpec, case_json
from .forms import FormError, Mismatch, NonFinite, Vector, at_sample
from .values import call, encode

__all__ = ["CheckResult", "judge_outputs", "read_values", "run_locally", "sample_times"]


@dataclass
class CheckResult:
    """The verdict on one exercise for one student.

    Attributes
    ----------
    exercise : str
    score, max_score : float
    status : str
        One of ``passed``, ``partial``, ``failed``, ``error``, ``missing``, ``timeout``,
        ``crashed``, ``tampered`` or ``manual`` (a written answer that waits for a person).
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
    def zero(cls, ex: ExerciseSpec, status: str, message: str, points: float | None = None) -> CheckResult:
        """A zero score with a reason (missing, crashed, tampered ...), out of ``points`` (default the
        registry's)."""
        return cls(ex.id, 0.0, float(ex.points if points is None else points), status, message)



def run_locally(fn, cases: list[Case]) -> list[dict]:
    """Call ``fn`` on every case in this process (the formative check), encoding like the sandbox."""
    outputs = []
    for case in cases:
        spec = case_json(case)
        try:
            outputs.append({"ok": encode(call(fn, spec["kind"], spec["args"], spec["options"]))})
        except Exception as exc:
            outputs.append({"error": f"{type(exc).__name__}: {exc}"[:300]})
    return outputs


def read_values(ex: ExerciseSpec, cases: list[Case], outputs: list[dict]) -> list:
    """Read each output through the exercise's forms.

    Where a case has no readable answer: a :class:`~dyncourse.forms.NonFinite` when the answer was
    refused only for holding nan or inf, else None.
    """
    values = []
    for case, out in zip(cases, outputs, strict=True):
        try:
            values.append(ex.form_for(case).read(out["ok"]) if "ok" in out else None)
        except FormError as exc:
            values.append(exc.nonfinite)
    return values


# --------------------------------------------------------------------------------------------


def _floor2(x: float) -> float:
    return math.floor(x * 100 + 1e-9) / 100


def sample_times(ex: ExerciseSpec, case: Case) -> np.ndarray | None:
    """The times the answer to ``case`` is sampled at, when it is a time series.

    A trajectory is compared on its ``t_eval``; a plain call whose form is a :class:`Vector`
    declared with ``samples_at`` (``free_response(t, ...)``) is sampled at that argument.
    """
    if case.kind == "trajectory":
        return np.asarray(case.args[3], dtype=float)
    form = ex.form_for(case)
    if case.kind == "call" and isinstance(form, Vector) and form.samples_at in ex.arg_names:
        t = np.asarray(case.args[ex.arg_names.index(form.samples_at)], dtype=float)
        return t if t.ndim == 1 else None
    return None


def _not_finite_message(exc: FormError, t: np.ndarray | None) -> str:
    """The form's message, with the place of the first nan or inf given as a time where one is known."""
    nf = exc.nonfinite
    if nf is None or t is None or nf.values.ndim not in (1, 2) or nf.values.shape[0] != t.shape[0]:
        return str(exc)
    k, *rest = nf.first
    name = ""
    if rest and nf.names and rest[0] < len(nf.names):
        name = f" ({nf.names[rest[0]]})"
    elif rest:
        name = f" (state {rest[0]})"
    return f"{nf.what}{name} {at_sample(t, k)} is {nf.values[nf.first]}, not a finite number"


def _differs(form, a, b) -> bool:
    try:
        return form.compare(a, b) is not None
    except (TypeError, ValueError, IndexError):
        return True  # values that cannot even be compared are not the same value


def _input_independent(ex: ExerciseSpec, cases, got_values, expected) -> bool:
    """Whether the student's sampled answers are all one value where the right answers differ.

    Only answers that could be read count; with fewer than two there is nothing to tell.  When the
    reference's own sampled answers are all the same (a function of no varying input), a constant
    is right and this is False.
    """
    idx = [i for i, c in enumerate(cases) if c.group == "sampled" and got_values[i] is not None]
    if len(idx) < 2:
        return False
    first = idx[0]
    form = ex.form_for(cases[first])
    if any(_differs(form, got_values[i], got_values[first]) for i in idx[1:]):
        return False
    return any(_differs(form, expected[i], expected[first]) for i in idx[1:])


def judge_outputs(ex: ExerciseSpec, cases: list[Case], outputs: list[dict], expected: list,
                  mistakes: dict[str, list], *, figure: bool = True, points: float | None = None) -> CheckResult:
    """Score ``outputs`` (one ``{"ok": tree}`` or ``{"error": text}`` per case) against known right answers.

    The rubric is the registry's: group weights, rounded down, and nothing at all for
    a function that is right on no sampled case or whose sampled answers do not depend on its inputs.

    Parameters
    ----------
    ex : Exercise
    cases : list of Case
    outputs : list of dict
        As produced by the sandbox or :func:`run_locally`; anything malformed counts as wrong.
    expected : list
        The right answers, one per case, as read by the exercise's forms (:func:`read_values`).
    mistakes : dict
        Each catalogued misconception's answers on the same cases (:func:`read_values`), by name;
        None for a misconception that could not be evaluated.
    figure : bool
        Draw student vs reference for a failing trajectory.
    points : float, optional
        The exercise's maximum: the released check cell's points when grading (the instructor's);
        the registry's ``ex.points`` when not given.  The rubric's fractions scale to it.

    Returns
    -------
    CheckResult
    """
    top = float(ex.points if points is None else points)
    if not isinstance(outputs, list) or len(outputs) != len(cases):
        return CheckResult.zero(ex, "error", "the grader received no usable output for this function", top)

    got_values: list = []
    nonfinite: list[NonFinite | None] = []
    failures: list[tuple[Case, str]] = []
    passed_by_group: dict[str, int] = {}
    total_by_group: dict[str, int] = {}
    errors = 0
    for case, out, exp in zip(cases, outputs, expected, strict=True):
        total_by_group[case.group] = total_by_group.get(case.group, 0) + 1
        where = ex.describe_args(case) + (f" ({case.label})" if case.label else "")
        nonfinite.append(None)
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
        t = sample_times(ex, case)
        try:
            got = form.read(out["ok"])
        except FormError as exc:
            got_values.append(None)
            nonfinite[-1] = exc.nonfinite
            failures.append((case, f"{_not_finite_message(exc, t)} (at {where})"))
            continue
        got_values.append(got)
        mismatch: Mismatch | None = form.compare(got, exp)
        if mismatch is None:
            passed_by_group[case.group] = passed_by_group.get(case.group, 0) + 1
        else:
            if t is not None:
                mismatch = mismatch.at_time(t)
            failures.append((case, f"{mismatch} at {where}"))

    details = [
        f"{group}: {passed_by_group.get(group, 0)} of {total_by_group[group]} right"
        for group in total_by_group
    ]
    if not failures:
        return CheckResult(ex.id, top, top, "passed", "every check passed.", details)

    # Edge cases and attributes are public and the same in every run, and some are right for a
    # constant (a zero derivative at rest): a table of them, or a constant, earns them without a
    # working function.  Only the sampled cases, drawn afresh from a seed no student sees, show that
    # the function works; without them the other groups earn nothing.
    unearned = ""
    if "sampled" in total_by_group and not passed_by_group.get("sampled"):
        unearned = "no sampled case is right, so the other cases earn no points either"
    elif "sampled" in total_by_group and _input_independent(ex, cases, got_values, expected):
        unearned = ("the function gives the same answer to every sampled input, whose right answers differ: "
                    "an answer that does not depend on the inputs earns no points")
    if unearned:
        score = 0.0
        details.append(unearned[0].upper() + unearned[1:] + ".")
    else:
        weights = {g: ex.rubric.get(g, 0.1) for g in total_by_group}
        total_weight = sum(weights.values()) or 1.0
        fraction = sum(weights[g] * passed_by_group.get(g, 0) / total_by_group[g] for g in total_by_group)
        score = _floor2(top * fraction / total_weight)

    details += [msg for _, msg in failures[:3]]
    if len(failures) > 3:
        details.append(f"... and {len(failures) - 3} more")

    misconception = _match_misconception(ex, cases, got_values, nonfinite, expected, mistakes)
    first = failures[0][1]
    if errors == len(cases):
        status, message = "error", f"the function raised an error on every input, e.g. {first}"
    else:
        status = "partial" if score > 0 else "failed"
        message = f"{len(failures)} of {len(cases)} checks failed; first: {first}"
        if unearned.startswith("the function gives"):
            message = f"{unearned[0].upper() + unearned[1:]}; first failure: {first}"
        elif unearned and any(n for g, n in passed_by_group.items() if g != "sampled"):
            message += f" No points: {unearned}."
    if misconception:
        message += f" This looks like a known mistake: {misconception}."
    png = _trajectory_figure(ex, cases, got_values, expected) if figure else None
    return CheckResult(ex.id, score, top, status, message, details, misconception, png)


def _match_misconception(ex: ExerciseSpec, cases, got_values, nonfinite, expected, mistakes) -> str | None:
    """The catalogued misconception the student's answers agree with, if one clearly does.

    A misconception that is nan or inf where the reference is finite tells on that case; the
    student agrees with it there by being non-finite in the same way (see
    :meth:`dyncourse.forms.NonFinite.same_as`), although such an answer is never read as a number.
    """
    best, best_ratio = None, 0.0
    for name, wrong in mistakes.items():
        if wrong is None:
            continue
        agree = telling = 0
        for case, got, nf, exp, w in zip(cases, got_values, nonfinite, expected, wrong, strict=True):
            if w is None:
                continue
            if isinstance(w, NonFinite):
                telling += 1  # the reference is finite everywhere (checked where it is computed)
                agree += nf is not None and nf.same_as(w)
                continue
            form = ex.form_for(case)
            if form.compare(w, exp) is None:
                continue  # the mistake does not show on this case
            telling += 1
            if got is not None and form.compare(got, w) is None:
                agree += 1
        if telling and agree / telling > best_ratio:
            best, best_ratio = name, agree / telling
    return best if best_ratio >= 0.8 else None


def _trajectory_figure(ex: ExerciseSpec, cases, got_values, expected) -> bytes | None:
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

"""What a graded exercise *is*, without its answer: name, signature, answer form, rubric, points.

:class:`ExerciseSpec` is the part of an exercise a student may see -- what to write and how it is
read -- and :class:`Case` one input to it.  The instructor side's registry extends the spec with the
reference implementation and the case generator; the student runtime only ever holds specs and
cases read from the released check data (:mod:`dyncourse.check_data`).  Both travel as JSON here.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from . import forms as _forms
from .forms import Bool, Form, Real, Trajectory, Tuple
from .numbers import format_number
from .values import case_spec, decode_arg

__all__ = ["DEFAULT_RUBRIC", "Case", "ExerciseSpec", "case_from_json", "case_json", "form_from_json",
           "form_json", "spec_from_json", "spec_json"]

DEFAULT_RUBRIC = {"sampled": 0.6, "edge": 0.1, "trajectory": 0.3, "attributes": 0.3}


@dataclass(frozen=True)
class Case:
    """One input to a graded function.

    Attributes
    ----------
    args : tuple
        Positional arguments (floats, arrays, dicts of floats, lists, strings).
    group : str
        Rubric group: ``"sampled"``, ``"edge"``, ``"trajectory"`` or ``"attributes"``.
    label : str
        Shown in feedback for edge cases, e.g. ``"released from rest"``.
    kind : str
        ``"call"`` (call the function), ``"trajectory"`` (simulate it as a right-hand side;
        ``args = (t_span, z0, p, t_eval)``) or ``"attributes"`` (read attributes named in ``args``).
    options : dict
        Solver options for trajectory cases.
    """

    args: tuple
    group: str = "sampled"
    label: str = ""
    kind: str = "call"
    options: dict = field(default_factory=dict)


@dataclass(frozen=True)
class ExerciseSpec:
    """A graded function as the student sees it.

    Attributes
    ----------
    function : str
        The function the student writes (unique across the course; it is also the exercise id).
    assignment : str
        Assignment id, e.g. ``"00-simulation"``.
    signature : str
        The ``def`` line's signature, e.g. ``"pendulum_rhs(t, z, p)"``.
    form : Form
        How the answer is read and compared (tolerances live here).
    points : float
        Default maximum score (an instructor sets the released points in the notebook).
    description : str
        One line: what the function computes.
    trajectory_form : Form or None
        Comparison for trajectory cases (right-hand sides).
    rubric : dict
        Weights of the case groups.
    """

    function: str
    assignment: str
    signature: str
    form: Form
    points: float
    description: str
    trajectory_form: Form | None = None
    rubric: dict = field(default_factory=lambda: dict(DEFAULT_RUBRIC))

    @property
    def id(self) -> str:
        """The exercise id (the function's name)."""
        return self.function

    @property
    def grade_id(self) -> str:
        """nbgrader ``grade_id`` of the exercise's test cell."""
        return f"test_{self.function}"

    @property
    def solution_id(self) -> str:
        """nbgrader ``grade_id`` of the exercise's solution cell."""
        return f"solution_{self.function}"

    @cached_property
    def arg_names(self) -> tuple[str, ...]:
        """Argument names, from the signature."""
        inside = self.signature[self.signature.index("(") + 1 : self.signature.rindex(")")]
        return tuple(a.strip().split("=")[0].strip() for a in inside.split(",") if a.strip())

    def form_for(self, case: Case) -> Form:
        """The form that reads the output of ``case``."""
        if case.kind == "trajectory":
            return self.trajectory_form or Trajectory()
        if case.kind == "attributes":
            return Tuple((Bool(), Real(atol=0.0, rtol=0.0)), names=tuple(case.args))
        return self.form

    def describe_args(self, case: Case) -> str:
        """``t = 0, z = [0.1, 0.2], p = {...}`` for feedback."""
        if case.kind == "trajectory":
            t_span, z0, p, _ = case.args
            return f"a simulation from z0 = {_short(z0)} over t in {_short(t_span)} with p = {_short(p)}"
        if case.kind == "attributes":
            return "its attributes " + ", ".join(case.args)
        names = self.arg_names
        parts = [f"{names[i] if i < len(names) else f'arg{i}'} = {_short(a)}" for i, a in enumerate(case.args)]
        return ", ".join(parts)

    def as_spec(self) -> ExerciseSpec:
        """This exercise as a plain spec (what the student-side check data holds)."""
        names = [f.name for f in dataclasses.fields(ExerciseSpec)]
        return ExerciseSpec(**{n: getattr(self, n) for n in names})


def _short(value) -> str:
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {_short(v)}" for k, v in value.items()) + "}"
    if isinstance(value, np.ndarray | list | tuple):
        arr = np.asarray(value)
        arr = arr.astype(complex) if np.iscomplexobj(arr) else arr.astype(float)
        return np.array2string(arr, precision=4, separator=", ", threshold=12)
    if isinstance(value, complex | np.complexfloating):
        return format_number(value)
    if isinstance(value, float | int | np.floating):
        return format_number(float(value))
    return repr(value)


# --------------------------------------------------------------------------------------------
# JSON forms.  Arguments travel as tagged specs (see dyncourse.values.case_spec) so that every call
# gets fresh copies of its inputs, built exactly.


def case_json(case: Case) -> dict:
    """The call a case asks for, as JSON: ``{"kind", "args", "options"}``."""
    if case.kind == "trajectory":
        t_span, z0, p, t_eval = case.args
        args = [list(map(float, t_span)), [float(x) for x in z0], case_spec(dict(p)),
                [float(x) for x in t_eval]]
    elif case.kind == "attributes":
        args = list(case.args)
    else:
        args = [case_spec(a) for a in case.args]
    return {"kind": case.kind, "args": args, "options": dict(case.options)}


def case_from_json(data: dict) -> Case:
    """The case written by :func:`case_json` (plus its ``group`` and ``label``)."""
    kind = data["kind"]
    if kind == "trajectory":
        t_span, z0, p, t_eval = (decode_arg(a) for a in data["args"])
        args = (tuple(t_span), np.asarray(z0, dtype=float), dict(p), np.asarray(t_eval, dtype=float))
    elif kind == "attributes":
        args = tuple(data["args"])
    else:
        args = tuple(decode_arg(a) for a in data["args"])
    return Case(args, group=data.get("group", "sampled"), label=data.get("label", ""), kind=kind,
                options=dict(data.get("options", {})))


def _value_json(v):
    if isinstance(v, Form):
        return form_json(v)
    if isinstance(v, tuple):
        return {"tuple": [_value_json(x) for x in v]}
    if isinstance(v, complex):
        return {"complex": [v.real, v.imag]}
    if isinstance(v, dict):
        return {"dict": {k: _value_json(x) for k, x in v.items()}}
    return v


def _value_from_json(v):
    if isinstance(v, dict) and "form" in v:
        return form_from_json(v)
    if isinstance(v, dict) and "tuple" in v:
        return tuple(_value_from_json(x) for x in v["tuple"])
    if isinstance(v, dict) and "complex" in v:
        return complex(*v["complex"])
    if isinstance(v, dict) and "dict" in v:
        return {k: _value_from_json(x) for k, x in v["dict"].items()}
    return v


def form_json(form: Form) -> dict:
    """A form and its tolerances as JSON: ``{"form": "Vector", "fields": {...}}``."""
    return {"form": type(form).__name__,
            "fields": {f.name: _value_json(getattr(form, f.name)) for f in dataclasses.fields(form)}}


def form_from_json(data: dict) -> Form:
    """The form written by :func:`form_json`; only the forms of :mod:`dyncourse.forms` are built."""
    cls = getattr(_forms, data["form"], None)
    if not (isinstance(cls, type) and issubclass(cls, Form)):
        raise ValueError(f"unknown answer form {data['form']!r}")
    return cls(**{k: _value_from_json(v) for k, v in data["fields"].items()})


def spec_json(spec: ExerciseSpec) -> dict:
    """An exercise's spec as JSON."""
    return {"function": spec.function, "assignment": spec.assignment, "signature": spec.signature,
            "form": form_json(spec.form), "points": float(spec.points), "description": spec.description,
            "trajectory_form": None if spec.trajectory_form is None else form_json(spec.trajectory_form),
            "rubric": dict(spec.rubric)}


def spec_from_json(data: dict) -> ExerciseSpec:
    """The spec written by :func:`spec_json`."""
    return ExerciseSpec(function=data["function"], assignment=data["assignment"], signature=data["signature"],
                        form=form_from_json(data["form"]), points=float(data["points"]),
                        description=data["description"],
                        trajectory_form=None if data["trajectory_form"] is None
                        else form_from_json(data["trajectory_form"]),
                        rubric=dict(data["rubric"]))

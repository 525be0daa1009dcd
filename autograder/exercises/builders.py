"""Short ways to declare the two common kinds of exercise: ODE right-hand sides and plain functions."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from dyncourse.forms import Form, Trajectory, Vector
from dyncourse.model import Model

from ..registry import Case, Exercise

__all__ = ["function_exercise", "rhs_exercise"]


def rhs_exercise(
    *,
    function: str,
    assignment: str,
    reference: str,
    model: Model,
    points: float,
    description: str,
    param_keys: Sequence[str] | None = None,
    n_sampled: int = 25,
    edge: Sequence[tuple] = (),
    n_trajectories: int = 2,
    t_end: float = 2.0,
    n_eval: int = 41,
    rtol: float = 1e-6,
    atol: float = 1e-9,
    trajectory_rtol: float = 1e-5,
    sample: Callable[[np.random.Generator], tuple] | None = None,
    solver: dict | None = None,
) -> Exercise:
    """Declare a graded right-hand side ``function(t, z, p)`` of ``model``.

    Parameters
    ----------
    model : Model
        Supplies the state names (for feedback), the sampler and the parameter ranges.
    param_keys : sequence of str, optional
        The keys of ``p`` the function reads (default: all of the model's parameters).
    n_sampled : int
        Sampled ``(t, z, p)`` cases.
    edge : sequence of (t, z, p, label)
        Hand-picked cases.
    n_trajectories, t_end, n_eval : int, float, int
        Trajectory cases: sampled starts, simulated over ``[0, t_end]`` and compared at ``n_eval``
        equally spaced times.
    rtol, atol : float
        Pointwise tolerances.
    trajectory_rtol : float
        Trajectory tolerance, relative to each state's largest magnitude.
    sample : callable, optional
        ``sample(rng) -> (z, p)`` replacing ``model.sample``.
    solver : dict, optional
        Solver options for trajectory cases (default DOP853, rtol 1e-10, atol 1e-12).

    The ``def`` line's signature is the reference's (``euler_rhs(t, w, p)`` names its state ``w``).
    """
    keys = tuple(param_keys) if param_keys is not None else model.parameter_names
    names = model.state_names
    draw = sample or model.sample
    options = solver or {"method": "DOP853", "rtol": 1e-10, "atol": 1e-12}

    def cases(rng: np.random.Generator) -> list[Case]:
        out = []
        for _ in range(n_sampled):
            z, p = draw(rng)
            t = float(rng.uniform(0.0, 5.0))
            out.append(Case((t, np.asarray(z, dtype=float), {k: float(p[k]) for k in keys})))
        for t, z, p, label in edge:
            out.append(Case((float(t), np.asarray(z, dtype=float), dict(p)), group="edge", label=label))
        for _ in range(n_trajectories):
            z, p = draw(rng)
            t_eval = np.linspace(0.0, t_end, n_eval)
            out.append(Case(((0.0, t_end), np.asarray(z, dtype=float), {k: float(p[k]) for k in keys}, t_eval),
                            group="trajectory", kind="trajectory", options=dict(options)))
        return out

    derivative_names = tuple(f"d{n}/dt" for n in names)
    return Exercise(
        function=function,
        assignment=assignment,
        reference=reference,
        cases=cases,
        form=Vector(len(names), rtol=rtol, atol=atol, names=derivative_names),
        points=points,
        description=description,
        trajectory_form=Trajectory(rtol=trajectory_rtol, atol=1e-7, names=names),
    )


def function_exercise(
    *,
    function: str,
    assignment: str,
    reference: str,
    form: Form,
    points: float,
    description: str,
    sample: Callable[[np.random.Generator], tuple],
    n_sampled: int = 20,
    edge: Sequence[tuple] = (),
    attributes: Sequence[str] = (),
    rubric: dict | None = None,
    signature: str = "",
) -> Exercise:
    """Declare a graded plain function.

    Parameters
    ----------
    sample : callable
        ``sample(rng) -> args`` (a tuple of positional arguments).
    edge : sequence of (args, label)
        Hand-picked cases.
    attributes : sequence of str
        Attribute names to read off the function (e.g. ``("terminal", "direction")`` for events);
        the reference's own attributes are the expected values.
    rubric : dict, optional
        Group weights (see :mod:`autograder.registry`).
    signature : str, optional
        Only for a stand-in reference that cannot be imported (tests); a course exercise's signature
        is its reference's (:func:`autograder.registry.reference_signature`).
    """

    def cases(rng: np.random.Generator) -> list[Case]:
        out = [Case(tuple(sample(rng))) for _ in range(n_sampled)]
        out += [Case(tuple(args), group="edge", label=label) for args, label in edge]
        if attributes:
            out.append(Case(tuple(attributes), group="attributes", kind="attributes"))
        return out

    extra = {"rubric": dict(rubric)} if rubric else {}
    return Exercise(
        function=function,
        assignment=assignment,
        signature=signature,
        reference=reference,
        cases=cases,
        form=form,
        points=points,
        description=description,
        **extra,
    )

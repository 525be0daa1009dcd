"""Descriptions of ODE models: named, ranged, unit-carrying parameters and states.

A model's right-hand side is a plain function ``rhs(t, z, p)`` (scipy's argument order, ``p`` a dict).
:class:`Model` puts next to it what every user of the model needs and should not have to guess: state
names and units, default parameters (with ranges for sliders and samplers), a sampler of valid states
away from singularities, and the model's invariants.  Widgets build their controls from it; the
autograder draws its test inputs from it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

from .validation import require_finite

__all__ = ["Model", "Parameter", "State", "System"]


@dataclass(frozen=True)
class Parameter:
    """A named physical parameter with a unit, a default and a range of sensible values.

    Attributes
    ----------
    name : str
        Key in the parameter dict ``p``.
    default : float
        The value used when none is given (the guide's value where it gives one).
    unit : str
        SI unit, e.g. ``"m/s^2"``; ``""`` for dimensionless.
    low, high : float
        Range explored by sliders and samplers (inclusive).
    description : str
        One line for readouts and docs.
    """

    name: str
    default: float
    unit: str
    low: float
    high: float
    description: str = ""

    def check(self, value) -> float:
        """Return ``value`` as float if within ``[low, high]``, else raise ``ValueError``."""
        x = require_finite(f"parameter {self.name!r}", value)
        if not (self.low <= x <= self.high):
            raise ValueError(
                f"parameter {self.name!r} = {x} {self.unit} is outside [{self.low}, {self.high}]"
            )
        return x


@dataclass(frozen=True)
class State:
    """One component of a model's state vector: its name, unit and meaning."""

    name: str
    unit: str
    description: str = ""


StateSampler = Callable[[np.random.Generator, Mapping[str, float]], np.ndarray]


@dataclass(frozen=True, kw_only=True)
class System:
    """A physical system's named states and parameters, without its equations of motion.

    The student runtime describes each course system this way (:mod:`dyncourse.systems`), so that
    widgets can build sliders and check ranges without holding the right-hand side that an exercise
    asks for.  :class:`Model` adds the equations.

    Attributes
    ----------
    name : str
        Short identifier, e.g. ``"pendulum"``.
    states : tuple of State
        The state components in order.
    parameters : tuple of Parameter
        The parameters a right-hand side reads from ``p``.
    sketch : str
        An ASCII sketch of the system, for docstrings and notebooks.
    """

    name: str
    states: tuple[State, ...]
    parameters: tuple[Parameter, ...]
    sketch: str = ""

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the state components, in order."""
        return tuple(s.name for s in self.states)

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """Names of the parameters, in the declared order."""
        return tuple(q.name for q in self.parameters)

    def parameter(self, name: str) -> Parameter:
        """The :class:`Parameter` called ``name``."""
        for q in self.parameters:
            if q.name == name:
                return q
        raise KeyError(f"model {self.name!r} has no parameter {name!r}")

    def defaults(self) -> dict[str, float]:
        """The default parameter dict."""
        return {q.name: q.default for q in self.parameters}

    def params(self, **overrides) -> dict[str, float]:
        """Default parameters with ``overrides`` applied and range-checked."""
        unknown = set(overrides) - set(self.parameter_names)
        if unknown:
            raise ValueError(f"model {self.name!r} has no parameter(s) {sorted(unknown)}")
        p = self.defaults()
        for key, value in overrides.items():
            p[key] = self.parameter(key).check(value)
        return p

    def sample_params(self, rng: np.random.Generator) -> dict[str, float]:
        """Parameters drawn uniformly from each declared range."""
        return {q.name: float(rng.uniform(q.low, q.high)) for q in self.parameters}

    def model(self, rhs: Callable, sample_state: StateSampler, **extra) -> Model:
        """This system with its equations: a :class:`Model` with the same states and parameters.

        ``extra`` takes :class:`Model`'s optional fields (``invariants``, ``jacobian``, ``sketch``).
        """
        extra.setdefault("sketch", self.sketch)
        return Model(name=self.name, states=self.states, parameters=self.parameters,
                     rhs=rhs, sample_state=sample_state, **extra)


@dataclass(frozen=True, kw_only=True)
class Model(System):
    """An ODE model ``dz/dt = rhs(t, z, p)`` with everything needed to simulate, test and explore it.

    Attributes
    ----------
    name : str
        Short identifier, e.g. ``"pendulum"``.
    rhs : callable
        ``rhs(t, z, p) -> ndarray``.
    states : tuple of State
        The state components in order.
    parameters : tuple of Parameter
        The parameters ``rhs`` reads from ``p``.
    sample_state : callable
        ``sample_state(rng, p) -> z``: a valid state for parameters ``p``, away from singularities.
    invariants : dict
        Name -> ``f(z, p) -> float`` for each quantity the exact motion conserves.
    jacobian : callable or None
        ``jac(t, z, p) -> ndarray`` of shape (n, n) when known.
    sketch : str
        An ASCII sketch of the system, for docstrings and notebooks.
    """

    rhs: Callable
    sample_state: StateSampler
    invariants: Mapping[str, Callable] = field(default_factory=dict)
    jacobian: Callable | None = None

    def sample(self, rng: np.random.Generator) -> tuple[np.ndarray, dict[str, float]]:
        """A valid ``(z, p)`` pair: parameters from their ranges, then a state for them."""
        p = self.sample_params(rng)
        return np.asarray(self.sample_state(rng, p), dtype=float), p

    def invariant_values(self, z, p) -> dict[str, np.ndarray]:
        """Every invariant evaluated at ``z``; ``z`` may be (n,) or (N, n) for a trajectory."""
        arr = np.asarray(z, dtype=float)
        rows = arr[None, :] if arr.ndim == 1 else arr
        out = {}
        for name, f in self.invariants.items():
            vals = np.array([f(row, p) for row in rows], dtype=float)
            out[name] = vals[0] if arr.ndim == 1 else vals
        return out

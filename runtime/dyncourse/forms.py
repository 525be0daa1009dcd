"""Output forms: how a graded function's answer is read, sanitised and compared.

Student outputs reach the grader as *value trees* (see :func:`dyncourse.values.encode`):
plain numbers, strings and nested lists, with foreign objects reduced to their type name.  A form
turns a value tree into a plain float64 array (or a string, or a tuple of those) of exactly the
expected shape, or raises :class:`FormError` with a message that says what was expected.  It then
compares with the reference, allowing for equivalences that are not errors: poles in any order,
phases that differ by a full turn, equal transfer functions written with other coefficients, case
and spacing in words, eigenvectors of either sign.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment

from .answer_reading import (
    FormError,
    Mismatch,
    NonFinite,
    at_sample,
    describe_tree,
    format_value,
    read_coefficients,
    read_complex_array,
    read_real_array,
    require_finite_array,
)

__all__ = [
    "Axes",
    "Bool",
    "ComplexSet",
    "Form",
    "FormError",
    "Matrix",
    "Mismatch",
    "NonFinite",
    "Real",
    "Text",
    "TransferFunction",
    "Trajectory",
    "Tuple",
    "Vector",
    "at_sample",
    "describe_tree",
]


class Form(ABC):
    """Base class: ``read`` a value tree, ``compare`` it with the reference's."""

    @abstractmethod
    def read(self, tree, what: str = "the result"):
        """The answer as plain data of the expected shape, or :class:`FormError`."""

    @abstractmethod
    def compare(self, got, expected) -> Mismatch | None:
        """``None`` when ``got`` matches ``expected``, else where and how they differ."""

    @abstractmethod
    def describe(self) -> str:
        """What the answer should be, in a few words."""


@dataclass(frozen=True)
class Real(Form):
    """A real number (int, float or numpy scalar; a one-element array is not accepted)."""

    rtol: float = 1e-6
    atol: float = 1e-9

    def describe(self) -> str:
        return "a real number"

    def read(self, tree, what="the result"):
        if not (isinstance(tree, dict) and "f" in tree):
            raise FormError(f"{what}: expected {self.describe()}, got {describe_tree(tree)}")
        arr = read_real_array(tree, what)
        require_finite_array(arr, what, rtol=self.rtol, atol=self.atol)
        return float(arr)

    def compare(self, got, expected):
        if abs(got - expected) <= self.atol + self.rtol * abs(expected):
            return None
        return Mismatch("value", format_value(expected), format_value(got))


@dataclass(frozen=True)
class Vector(Form):
    """A sequence (list, tuple or 1-D array) of ``length`` real numbers.

    ``length=None`` takes the reference's length; ``names`` label components in feedback.
    ``samples_at`` names the argument that holds the times the components are samples at (an
    answer such as x(t) on a grid t), so that feedback says "at t = 0.35 s (sample 7)" rather than
    "component 7".
    """

    length: int | None = None
    rtol: float = 1e-6
    atol: float = 1e-9
    names: tuple[str, ...] | None = None
    samples_at: str | None = None

    def describe(self) -> str:
        n = f"{self.length} " if self.length else ""
        names = f" [{', '.join(self.names)}]" if self.names else ""
        return f"a sequence of {n}real numbers{names}"

    def read(self, tree, what="the result", length=None):
        if not (isinstance(tree, list) or isinstance(tree, dict) and "a" in tree):
            raise FormError(f"{what}: expected {self.describe()}, got {describe_tree(tree)}")
        arr = read_real_array(tree, what)
        n = length or self.length
        if arr.ndim != 1 or (n is not None and arr.shape[0] != n):
            raise FormError(f"{what}: expected {self.describe()}, got shape {arr.shape}")
        require_finite_array(arr, what, self.names, self.rtol, self.atol)
        return arr

    def compare(self, got, expected):
        expected = np.asarray(expected, dtype=float)
        if got.shape != expected.shape:
            return Mismatch("length", str(expected.shape[0]), str(got.shape[0]))
        err = np.abs(got - expected) - (self.atol + self.rtol * np.abs(expected))
        if np.all(err <= 0):
            return None
        i = int(np.argmax(err))
        label = f"component {i}" + (f" ({self.names[i]})" if self.names and i < len(self.names) else "")
        return Mismatch(label, format_value(expected[i]), format_value(got[i]), sample=i)


@dataclass(frozen=True)
class Matrix(Form):
    """A real array of an exact shape, e.g. a 3x3 rotation matrix (nested lists accepted)."""

    shape: tuple[int, ...] = (3, 3)
    rtol: float = 1e-6
    atol: float = 1e-9
    scale_by_max: bool = False

    def describe(self) -> str:
        return f"a {'x'.join(map(str, self.shape))} array of real numbers"

    def read(self, tree, what="the result"):
        if not (isinstance(tree, list) or isinstance(tree, dict) and "a" in tree):
            raise FormError(f"{what}: expected {self.describe()}, got {describe_tree(tree)}")
        arr = read_real_array(tree, what)
        if arr.shape != tuple(self.shape):
            raise FormError(f"{what}: expected {self.describe()}, got shape {arr.shape}")
        require_finite_array(arr, what, rtol=self.rtol, atol=self.atol)
        return arr

    def compare(self, got, expected):
        expected = np.asarray(expected, dtype=float)
        scale = np.max(np.abs(expected), axis=0, keepdims=True) if self.scale_by_max else np.abs(expected)
        err = np.abs(got - expected) - (self.atol + self.rtol * scale)
        if np.all(err <= 0):
            return None
        idx = np.unravel_index(int(np.argmax(err)), err.shape)
        return Mismatch(f"entry {tuple(int(i) for i in idx)}", format_value(expected[idx]), format_value(got[idx]))


@dataclass(frozen=True)
class Trajectory(Form):
    """A simulated trajectory, shape (N, n); errors are scaled by each state's largest magnitude."""

    rtol: float = 1e-4
    atol: float = 1e-6
    names: tuple[str, ...] | None = None

    def describe(self) -> str:
        return "a trajectory"

    def read(self, tree, what="the trajectory"):
        arr = read_real_array(tree, what)
        if arr.ndim != 2:
            raise FormError(f"{what}: expected a 2-D array of states, got shape {arr.shape}")
        require_finite_array(arr, what, self.names, self.rtol, self.atol)
        return arr

    def compare(self, got, expected):
        expected = np.asarray(expected, dtype=float)
        if got.shape != expected.shape:
            return Mismatch("shape", str(expected.shape), str(got.shape))
        scale = np.max(np.abs(expected), axis=0)
        err = np.abs(got - expected) - (self.atol + self.rtol * scale)
        if np.all(err <= 0):
            return None
        k, j = np.unravel_index(int(np.argmax(err)), err.shape)
        name = self.names[j] if self.names and j < len(self.names) else f"state {j}"
        return Mismatch(f"{name} at output step {k}", format_value(expected[k, j]), format_value(got[k, j]),
                        sample=int(k), quantity=name)


@dataclass(frozen=True)
class Text(Form):
    """A word from a fixed vocabulary; case and repeated spaces do not matter."""

    choices: tuple[str, ...] = ()

    def describe(self) -> str:
        return "one of " + ", ".join(repr(c) for c in self.choices)

    @staticmethod
    def _norm(s: str) -> str:
        return " ".join(s.replace("-", " ").replace("_", " ").lower().split())

    def read(self, tree, what="the result"):
        if not (isinstance(tree, dict) and "s" in tree and isinstance(tree["s"], str)):
            raise FormError(f"{what}: expected {self.describe()}, got {describe_tree(tree)}")
        word = self._norm(tree["s"])
        if self.choices and word not in {self._norm(c) for c in self.choices}:
            raise FormError(f"{what}: expected {self.describe()}, got {tree['s'][:40]!r}")
        return word

    def compare(self, got, expected):
        expected = self._norm(expected)
        return None if got == expected else Mismatch("answer", repr(expected), repr(got))


@dataclass(frozen=True)
class Bool(Form):
    """A truth value (True/False, or the numbers 1/0 as MATLAB writes them)."""

    def describe(self) -> str:
        return "True or False"

    def read(self, tree, what="the result"):
        if isinstance(tree, dict) and "b" in tree:
            return bool(tree["b"])
        if isinstance(tree, dict) and "f" in tree and tree["f"] in (0.0, 1.0):
            return bool(tree["f"])
        raise FormError(f"{what}: expected {self.describe()}, got {describe_tree(tree)}")

    def compare(self, got, expected):
        return None if got == bool(expected) else Mismatch("value", str(bool(expected)), str(got))


@dataclass(frozen=True)
class ComplexSet(Form):
    """A collection of complex numbers compared as a multiset (order does not matter)."""

    rtol: float = 1e-6
    atol: float = 1e-8

    def describe(self) -> str:
        return "a sequence of complex numbers"

    def read(self, tree, what="the result"):
        if not (isinstance(tree, list) or isinstance(tree, dict) and "a" in tree):
            raise FormError(f"{what}: expected {self.describe()}, got {describe_tree(tree)}")
        arr = read_complex_array(tree, what).ravel()
        if not np.all(np.isfinite(arr)):
            raise FormError(f"{what}: contains a value that is not finite",
                            nonfinite=NonFinite(arr.copy(), what, self.rtol, self.atol))
        return arr

    def compare(self, got, expected):
        expected = np.asarray(expected, dtype=complex).ravel()
        if got.size != expected.size:
            return Mismatch("count", f"{expected.size} values", f"{got.size} values")
        if got.size == 0:
            return None
        cost = np.abs(got[:, None] - expected[None, :])
        rows, cols = linear_sum_assignment(cost)
        for r, c in zip(rows, cols, strict=True):
            if cost[r, c] > self.atol + self.rtol * abs(expected[c]):
                return Mismatch("value", format_value(expected[c]), format_value(got[r]))
        return None


@dataclass(frozen=True)
class TransferFunction(Form):
    """A SISO ``control.TransferFunction``; equal functions with other coefficients are equal."""

    rtol: float = 1e-6
    probes: tuple[complex, ...] = (0.3j, 1.0 + 0.5j, -0.7 + 2.0j, 3.0j, 0.1 + 10.0j)

    def describe(self) -> str:
        return "a control.TransferFunction"

    def read(self, tree, what="the result"):
        if not (isinstance(tree, dict) and "tf" in tree):
            raise FormError(f"{what}: expected {self.describe()}, got {describe_tree(tree)}")
        num = read_coefficients(tree["tf"].get("num", []), what)
        den = read_coefficients(tree["tf"].get("den", []), what)
        require_finite_array(num, what + " (numerator)", rtol=self.rtol, atol=0.0)
        require_finite_array(den, what + " (denominator)", rtol=self.rtol, atol=0.0)
        if den.size == 0 or not np.any(den):
            raise FormError(f"{what}: the denominator is zero")
        return num, den

    def compare(self, got, expected):
        num, den = got
        enum, eden = expected
        for s in self.probes:
            g = np.polyval(num, s) / np.polyval(den, s)
            e = np.polyval(enum, s) / np.polyval(eden, s)
            if not abs(g - e) <= self.rtol * abs(e) + 1e-12:
                return Mismatch(f"value at s = {format_value(s)}", format_value(e), format_value(g))
        return None


@dataclass(frozen=True)
class Axes(Form):
    """A 3x3 matrix whose columns are unit axes; each column may be flipped in sign."""

    atol: float = 1e-6

    def describe(self) -> str:
        return "a 3x3 array whose columns are unit vectors"

    def read(self, tree, what="the result"):
        return Matrix((3, 3)).read(tree, what)

    def compare(self, got, expected):
        expected = np.asarray(expected, dtype=float)
        for j in range(3):
            g, e = got[:, j], expected[:, j]
            if min(np.max(np.abs(g - e)), np.max(np.abs(g + e))) > self.atol:
                return Mismatch(f"axis (column) {j}", np.array2string(e, precision=4),
                                np.array2string(g, precision=4))
        return None


@dataclass(frozen=True)
class Tuple(Form):
    """A fixed-length tuple (or list) of parts, each with its own form."""

    parts: tuple[Form, ...] = ()
    names: tuple[str, ...] = field(default=())
    periods: tuple[float | None, ...] = field(default=())

    def describe(self) -> str:
        inner = ", ".join(self.names or [p.describe() for p in self.parts])
        return f"a tuple of {len(self.parts)} ({inner})"

    def read(self, tree, what="the result"):
        if (isinstance(tree, dict) and tree.get("dtype") == "f" and tree.get("shape") == [len(self.parts)]
                and all(isinstance(p, Real) for p in self.parts)):
            tree = [{"f": x} for x in tree["a"]]  # an ndarray of the right length is as good as a tuple
        if not isinstance(tree, list) or len(tree) != len(self.parts):
            raise FormError(f"{what}: expected {self.describe()}, got {describe_tree(tree)}")
        return tuple(
            part.read(t, f"{what} part {i}" + (f" ({self.names[i]})" if self.names else ""))
            for i, (part, t) in enumerate(zip(self.parts, tree, strict=True))
        )

    def compare(self, got, expected):
        for i, (part, g, e) in enumerate(zip(self.parts, got, expected, strict=True)):
            period = self.periods[i] if i < len(self.periods) else None
            if period and isinstance(part, Real):
                g = e + math.remainder(g - e, period)
            m = part.compare(g, e)
            if m is not None:
                name = self.names[i] if i < len(self.names) else f"part {i}"
                return Mismatch(f"{name}: {m.where}", m.expected, m.got)
        return None

"""Reading an answer's value tree, and saying what is wrong with it.

The pieces every output form (:mod:`dyncourse.forms`) is built from: value trees of numbers read into
float64 or complex arrays (or refused with a :class:`FormError` that says what was expected), answers
refused for holding nan or inf kept as :class:`NonFinite`, and a :class:`Mismatch` that says where an
answer differs from the reference and how.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .numbers import format_number

__all__ = [
    "FormError",
    "Mismatch",
    "NonFinite",
    "at_sample",
    "describe_tree",
    "format_value",
    "read_coefficients",
    "read_complex_array",
    "read_real_array",
    "require_finite_array",
]


@dataclass(frozen=True, eq=False)
class NonFinite:
    """An answer refused for holding nan or inf, kept as read so it can still be compared.

    A catalogued misconception can itself be non-finite where the right answer is not (a formula
    that divides by zero at critical damping); the student's answer is then recognised by being
    non-finite in the same way, although it could never be compared as a number.

    Attributes
    ----------
    values : ndarray
        The numbers as read, non-finite ones included.
    what : str
        What they are, e.g. ``"the result"`` or ``"the result part 0 (X)"``.
    rtol, atol : float
        The tolerances of the form that refused them, for the finite entries.
    names : tuple of str or None
        Component names of a vector (the state names of a trajectory), for feedback.
    """

    values: np.ndarray
    what: str = "the result"
    rtol: float = 1e-6
    atol: float = 1e-9
    names: tuple[str, ...] | None = None

    @property
    def first(self) -> tuple[int, ...]:
        """Index of the first non-finite entry."""
        return tuple(int(i) for i in np.argwhere(~np.isfinite(self.values))[0])

    def same_as(self, other: NonFinite) -> bool:
        """Non-finite at the same places, the same way (nan, +inf, -inf), and equal elsewhere."""
        a, b = self.values, other.values
        if self.what != other.what or a.shape != b.shape or a.dtype.kind != b.dtype.kind:
            return False
        for test in (np.isnan, np.isposinf, np.isneginf) if a.dtype.kind != "c" else (np.isfinite,):
            if not np.array_equal(test(a), test(b)):
                return False
        finite = np.isfinite(a) & np.isfinite(b)
        return bool(np.all(np.abs(a[finite] - b[finite]) <= self.atol + self.rtol * np.abs(b[finite])))


class FormError(ValueError):
    """The answer does not have the expected form (type, shape, finiteness).

    ``nonfinite`` holds the answer as read when it was refused only for holding nan or inf.
    """

    def __init__(self, message: str, *, nonfinite: NonFinite | None = None):
        super().__init__(message)
        self.nonfinite = nonfinite


@dataclass(frozen=True)
class Mismatch:
    """Where an answer differs from the reference.

    ``sample`` is the index along the answer's sample axis (a vector's component, a trajectory's
    output step) and ``quantity`` what is sampled there (a trajectory's state name), so that a
    caller who knows the times can say "theta at t = 0.35 s (sample 7)" with :meth:`at_time`.
    """

    where: str
    expected: str
    got: str
    sample: int | None = None
    quantity: str = ""

    def __str__(self) -> str:
        return f"{self.where}: expected {self.expected}, got {self.got}"

    def at_time(self, t) -> Mismatch:
        """The same mismatch, placed at the time ``t[sample]`` instead of by its index."""
        if self.sample is None or not 0 <= self.sample < len(t):
            return self
        return replace(self, where=f"{self.quantity or 'the value'} {at_sample(t, self.sample)}")


def at_sample(t, k: int) -> str:
    """``at t = 0.35 s (sample 7)``: sample ``k`` of the time grid ``t``."""
    return f"at t = {float(t[k]):.6g} s (sample {k})"


def describe_tree(tree) -> str:
    """A short, student-readable description of a value tree."""
    if isinstance(tree, list):
        return f"a sequence of {len(tree)} items"
    if isinstance(tree, dict):
        if "x" in tree:
            return f"an object of type {tree['x']}"
        if "f" in tree:
            return f"the number {tree['f']!r}"
        if "s" in tree:
            return f"the text {tree['s'][:40]!r}"
        if "b" in tree:
            return f"the boolean {tree['b']}"
        if "c" in tree:
            return "a complex number"
        if "none" in tree:
            return "None"
        if "a" in tree:
            return f"an array of shape {tuple(tree.get('shape', ()))}"
        if "tf" in tree:
            return "a TransferFunction"
    return "something unreadable"


def format_value(x) -> str:
    """A number of an answer or of the reference, as a message shows it."""
    return format_number(x if isinstance(x, complex | np.complexfloating) else float(x))


def read_real_array(tree, what: str) -> np.ndarray:
    """Read a value tree of real numbers (list nest or array) into a float64 array."""
    if isinstance(tree, dict) and "a" in tree:
        if tree.get("dtype") != "f":
            raise FormError(f"{what}: expected real numbers, got a complex array")
        try:
            arr = np.array(tree["a"], dtype=np.float64)
        except (TypeError, ValueError):
            raise FormError(f"{what}: the array could not be read as numbers") from None
        if list(arr.shape) != list(tree.get("shape", arr.shape)):
            raise FormError(f"{what}: ragged array")
        return arr
    if isinstance(tree, dict) and "f" in tree:
        value = tree["f"]
        if not isinstance(value, int | float) or isinstance(value, bool):
            raise FormError(f"{what}: unreadable number")
        return np.array(float(value))
    if isinstance(tree, list):
        items = [read_real_array(t, what) for t in tree]
        shapes = {a.shape for a in items}
        if len(shapes) > 1:
            raise FormError(f"{what}: ragged nested sequence")
        return np.array(items, dtype=np.float64) if items else np.zeros(0)
    raise FormError(f"{what}: expected numbers, got {describe_tree(tree)}")


def read_complex_array(tree, what: str) -> np.ndarray:
    """Read a value tree of numbers, real or complex (flat sequence, array or scalar), into a complex array."""
    if isinstance(tree, dict) and "a" in tree:
        if tree.get("dtype") == "c":
            pairs = np.array(tree["a"], dtype=np.float64).reshape(-1, 2)
            return (pairs[:, 0] + 1j * pairs[:, 1]).reshape(tree.get("shape", (-1,)))
        return read_real_array(tree, what).astype(complex)
    if isinstance(tree, dict) and "c" in tree:
        re, im = tree["c"]
        return np.array(complex(float(re), float(im)))
    if isinstance(tree, dict) and "f" in tree:
        return read_real_array(tree, what).astype(complex)
    if isinstance(tree, list):
        items = [read_complex_array(t, what) for t in tree]
        if any(a.ndim for a in items):
            raise FormError(f"{what}: expected a flat sequence of numbers")
        return np.array(items, dtype=complex) if items else np.zeros(0, dtype=complex)
    raise FormError(f"{what}: expected numbers, got {describe_tree(tree)}")


def read_coefficients(items, what: str) -> np.ndarray:
    """Polynomial coefficients of an encoded transfer function: plain numbers (or value trees)."""
    if not isinstance(items, list):
        raise FormError(f"{what}: unreadable transfer function coefficients")
    out = []
    for c in items:
        if isinstance(c, int | float) and not isinstance(c, bool):
            out.append(float(c))
        else:
            out.append(float(read_real_array(c, what)))  # a value tree of one number
    return np.array(out, dtype=np.float64)


def require_finite_array(arr: np.ndarray, what: str, names=None, rtol: float = 1e-6, atol: float = 1e-9) -> None:
    """Raise :class:`FormError` (carrying the answer as :class:`NonFinite`) where ``arr`` holds nan or inf."""
    bad = ~np.isfinite(arr)
    if bad.any():
        idx = np.argwhere(bad)[0]
        label = what
        if names and arr.ndim == 1:
            label = f"{what} component {idx[0]} ({names[idx[0]]})"
        elif arr.ndim:
            label = f"{what} entry {tuple(int(i) for i in idx)}"
        raise FormError(f"{label} is {arr[tuple(idx)]}, not a finite number",
                        nonfinite=NonFinite(arr.copy(), what, rtol, atol, names))

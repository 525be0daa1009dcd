"""Model of the pole-zero plotter: a transfer function edited through its poles and zeros.

``G(s) = K (s - z_1) ... (s - z_m) / ((s - p_1) ... (s - p_n))`` with real coefficients, so every complex
pole or zero comes with its conjugate.  :class:`PoleZeroModel` keeps the roots as the user sees them:
a list of :class:`Root` entries, each either a real root or a conjugate pair represented by its member
in the upper half-plane.  Moving either member of a pair moves both.

Properness.  The model never lets the numerator's degree exceed the denominator's (more zeros than
poles): such a ``G`` is improper, its impulse response would need derivatives of the Dirac impulse and
no physical system has it.  An edit that would do so (adding a zero, removing a pole) is refused and the
refusal is returned as a message; the system stays as it was.  Equal degrees (biproper) are allowed: the
impulse response then holds a ``D delta(t)`` at ``t = 0`` that no plot can show, and the response says so.

Everything numerical is python-control's (``control.tf``, ``poles()``, ``zeros()``, ``impulse_response``,
``step_response``, ``frequency_response``).  The readouts come from a real modal realisation of the
poles as the user placed them (a 1 x 1 block ``[p]`` for a real pole, ``[[sigma, omega], [-omega, sigma]]``
for a pair ``sigma +/- i omega``): its ``StateSpace.damp`` gives each pole's natural frequency and damping
ratio, and the real parts of its poles decide the stability label of the :class:`PoleZeroResponse`.
"""

from __future__ import annotations

import contextlib
import math
import warnings
from dataclasses import dataclass
from functools import cached_property

import control
import numpy as np

from dyncourse.validation import require_polynomial

try:  # optional; see _one_blas_thread
    from threadpoolctl import ThreadpoolController
except ImportError:  # pragma: no cover - the responses are the same, only slower on a busy machine
    ThreadpoolController = None

__all__ = [
    "DEFAULT_DEN",
    "DEFAULT_NUM",
    "MAX_ORDER",
    "PoleZeroModel",
    "PoleZeroResponse",
    "Root",
    "frequency_grid",
    "nice_steps",
    "poly_latex",
    "response_horizon",
    "s_plane_guides",
]

DEFAULT_NUM = (2.0, 1.0)
DEFAULT_DEN = (1.0, 4.0, 5.0)
"""The guide's example (section 2.8.2): ``(2s + 1) / (s^2 + 4s + 5)``, poles ``-2 +/- i``, zero ``-1/2``."""

MAX_ORDER = 8
"""Most poles (and so most zeros) the plotter accepts; beyond that the plots say little more."""

PAIR_TOL = 1e-7
"""Relative size of an imaginary part below which a computed root is taken as real."""

AXIS_TOL = 1e-6
"""Relative tolerance of the stability label: a pole is on the imaginary axis when ``|Re s| <= AXIS_TOL *
max(1, max|s|)``, and two such poles closer than that are one repeated pole.  Poles found as polynomial
roots carry rounding error (a double root moves by about ``sqrt(machine epsilon)`` relative), so an exact
test would call ``(s^2 + 1)^2`` anything from stable to unstable at random (the course's convention)."""


_BLAS = None


def _one_blas_thread():
    """Run python-control's time responses on one BLAS thread.

    They are matrix exponentials of 3x3 to 10x10 matrices; handing those to OpenBLAS worker threads only
    costs, and on a busy machine it made each drag update several times slower (12 ms against 1.7 ms
    median, see ``benchmarks/widget_latency.py``).  Without threadpoolctl this does nothing.
    """
    global _BLAS
    if ThreadpoolController is None:
        return contextlib.nullcontext()
    if _BLAS is None:
        _BLAS = ThreadpoolController()
    return _BLAS.limit(limits=1, user_api="blas")


@dataclass(frozen=True)
class Root:
    """A real root (``pair=False``, ``value.imag == 0``) or a conjugate pair ``value, conj(value)``.

    For a pair, ``value.imag >= 0``; a pair with zero imaginary part is a double real root.
    """

    value: complex
    pair: bool

    @property
    def multiplicity(self) -> int:
        return 2 if self.pair else 1

    def members(self) -> list[complex]:
        """The one or two roots this entry stands for."""
        return [self.value, self.value.conjugate()] if self.pair else [complex(self.value.real, 0.0)]


def _modal_system(entries: list[Root]):
    """A real state-space system whose poles are exactly ``entries`` (block diagonal, one block per entry)."""
    n = _count(entries)
    A = np.zeros((n, n))
    i = 0
    for e in entries:
        if e.pair:
            A[i:i + 2, i:i + 2] = [[e.value.real, e.value.imag], [-e.value.imag, e.value.real]]
        else:
            A[i, i] = e.value.real
        i += e.multiplicity
    return control.ss(A, np.ones((n, 1)), np.ones((1, n)), np.zeros((1, 1)))


def _roots_to_entries(roots) -> list[Root]:
    """Group roots of a real polynomial into real roots and conjugate pairs."""
    roots = np.asarray(roots, dtype=complex)
    upper = sorted((r for r in roots if r.imag > PAIR_TOL * max(1.0, abs(r))), key=lambda r: (r.real, r.imag))
    lower = [r for r in roots if r.imag < -PAIR_TOL * max(1.0, abs(r))]
    real = sorted(r.real for r in roots if abs(r.imag) <= PAIR_TOL * max(1.0, abs(r)))
    if len(upper) != len(lower):
        raise ValueError("the polynomial's complex roots do not pair up: are its coefficients complex?")
    return [Root(complex(x, 0.0), False) for x in real] + [Root(complex(r.real, r.imag), True) for r in upper]


def _entries_to_poly(entries: list[Root]) -> np.ndarray:
    members = [s for e in entries for s in e.members()]
    return np.real(np.poly(members)) if members else np.array([1.0])


def _count(entries: list[Root]) -> int:
    return sum(e.multiplicity for e in entries)


def _fmt(x: float) -> str:
    text = f"{x:.4g}"
    return "0" if text in ("-0", "0") else text


def poly_latex(coeffs, var: str = "s") -> str:
    """A polynomial (coefficients in descending powers) as LaTeX: ``[1, 4, 5]`` -> ``s^{2} + 4 s + 5``."""
    coeffs = np.trim_zeros(np.asarray(coeffs, dtype=float), "f")
    if coeffs.size == 0:
        return "0"
    n = coeffs.size - 1
    terms = []
    for i, c in enumerate(coeffs):
        power = n - i
        if c == 0.0 or _fmt(abs(c)) == "0":
            continue
        mag = _fmt(abs(c))
        if power == 0:
            body = mag
        else:
            base = var if power == 1 else f"{var}^{{{power}}}"
            body = base if mag == "1" else f"{mag} {base}"
        sign = "-" if c < 0 else "+"
        terms.append((sign, body))
    if not terms:
        return "0"
    first_sign, first = terms[0]
    out = ("-" if first_sign == "-" else "") + first
    for sign, body in terms[1:]:
        out += f" {sign} {body}"
    return out


def response_horizon(poles) -> float:
    """A time span [s] long enough to show what the poles do, and no longer.

    Five time constants ``1/|Re p|`` of the slowest decaying pole, at least five periods of the slowest
    undamped oscillation, cut to about six e-foldings of the fastest growing pole; between 0.1 and 60 s.
    """
    p = np.atleast_1d(np.asarray(poles, dtype=complex))
    if p.size == 0:
        return 10.0
    scale = max(1.0, float(np.max(np.abs(p))))
    on_axis = np.abs(p.real) <= 1e-6 * scale
    spans = []
    decaying = p[(p.real < 0) & ~on_axis]
    if decaying.size:
        spans.append(5.0 / float(np.min(-decaying.real)))
    oscillating = p[on_axis & (np.abs(p.imag) > 1e-9)]
    if oscillating.size:
        spans.append(5.0 * 2.0 * math.pi / float(np.min(np.abs(oscillating.imag))))
    horizon = max(spans) if spans else 10.0
    growing = p[(p.real > 0) & ~on_axis]
    if growing.size:
        blow_up = 6.0 / float(np.max(growing.real))
        horizon = min(horizon, blow_up) if spans else blow_up
    return float(np.clip(horizon, 0.1, 60.0))


def frequency_grid(poles, zeros, n: int = 400) -> np.ndarray:
    """Log-spaced frequencies [rad/s] two decades either side of the poles' and zeros' magnitudes."""
    mags = np.abs(np.concatenate([np.atleast_1d(poles), np.atleast_1d(zeros)]).astype(complex))
    mags = mags[mags > 1e-9]
    lo, hi = (float(mags.min()), float(mags.max())) if mags.size else (1.0, 1.0)
    lo = max(10 ** (math.floor(math.log10(lo)) - 1), 1e-3)
    hi = min(10 ** (math.ceil(math.log10(hi)) + 1), 1e4)
    return np.logspace(math.log10(lo), math.log10(hi), n)


def nice_steps(extent: float, n: int) -> np.ndarray:
    """About ``n`` evenly spaced round numbers (steps of 1, 2, 2.5 or 5 times 10^k) up to ``extent``."""
    raw = extent / n
    mag = 10 ** math.floor(math.log10(raw))
    step = min((m * mag for m in (1, 2, 2.5, 5, 10)), key=lambda v: abs(math.log(v / raw)))
    k = np.arange(1, int(extent / step * (1 + 1e-9)) + 1)
    return step * k


def s_plane_guides(radius: float, zetas=(0.2, 0.4, 0.6, 0.8), n_circles: int = 4, n_points: int = 60):
    """Lines of constant damping ratio and half-circles of constant natural frequency in the left half-plane.

    A pole ``-zeta omega_n +/- i omega_n sqrt(1 - zeta^2)`` lies on the ray at angle ``arccos(zeta)`` from
    the negative real axis, at distance ``omega_n`` from the origin.

    Parameters
    ----------
    radius : float
        Extent of the guides [rad/s].
    zetas : sequence of float
        Damping ratios of the rays, in ``[0, 1]``.
    n_circles : int
        Number of circles, at evenly spaced "nice" natural frequencies up to ``radius``.

    Returns
    -------
    dict
        ``"zeta_x", "zeta_y"``: arrays of shape (2 len(zetas), 2) (each ray and its mirror image);
        ``"zetas"``; ``"omega_x", "omega_y"``: shape (n_circles, n_points); ``"omegas"``.
    """
    zetas = np.asarray(zetas, dtype=float)
    zx, zy = [], []
    for z in zetas:
        c, s = -z * radius, math.sqrt(max(0.0, 1.0 - z * z)) * radius
        zx += [[0.0, c], [0.0, c]]
        zy += [[0.0, s], [0.0, -s]]
    omegas = nice_steps(radius, n_circles)
    ang = np.linspace(0.5 * math.pi, 1.5 * math.pi, n_points)
    return {
        "zeta_x": np.array(zx), "zeta_y": np.array(zy), "zetas": zetas,
        "omega_x": np.outer(omegas, np.cos(ang)), "omega_y": np.outer(omegas, np.sin(ang)), "omegas": omegas,
    }


@dataclass(frozen=True)
class PoleZeroResponse:
    """Everything the plotter shows for one transfer function (a python-control-style data object).

    Attributes
    ----------
    num, den : ndarray
        Real coefficients in descending powers of ``s``.
    poles, zeros : ndarray of complex
        All roots, conjugates included.
    gain : float
        ``K``, the ratio of the leading coefficients.
    stability : str
        "unstable" if a pole lies in the right half-plane or a pole on the imaginary axis is repeated;
        "marginally stable" if the rest lie in the left half-plane and those on the axis are simple; else
        "stable".  On the axis and repeated are judged with :data:`AXIS_TOL`.
    t : ndarray
        Times [s] for :attr:`impulse` and :attr:`step` (computed when first asked for).
    omega, magnitude : ndarray
        Frequencies [rad/s] and ``|G(i omega)|``.
    feedthrough : float
        ``D = lim G(s)`` as ``s -> oo`` (nonzero when the degrees are equal).
    pole_damping : list of (complex, float, float)
        ``(pole, zeta, omega_n)`` for each pole in the upper half-plane or on the real axis (not 0).
    latex : str
        ``G(s) = ...`` as a LaTeX formula.
    notes : tuple of str
        Things worth saying about this system (a hidden impulse, growth, a pole at the origin).
    """

    num: np.ndarray
    den: np.ndarray
    poles: np.ndarray
    zeros: np.ndarray
    gain: float
    stability: str
    t: np.ndarray
    omega: np.ndarray
    magnitude: np.ndarray
    feedthrough: float
    pole_damping: list
    latex: str
    notes: tuple

    @cached_property
    def impulse(self) -> np.ndarray:
        """Impulse response at :attr:`t` (without any ``D delta(t)``), by ``control.impulse_response``."""
        with warnings.catch_warnings(), _one_blas_thread():
            # python-control warns that a biproper system's delta(t) is not in the samples; notes say so.
            warnings.simplefilter("ignore", UserWarning)
            return np.asarray(control.impulse_response(self.sys, T=self.t).outputs, dtype=float)

    @cached_property
    def step(self) -> np.ndarray:
        """Unit-step response at :attr:`t`, by ``control.step_response``."""
        with _one_blas_thread():
            return np.asarray(control.step_response(self.sys, T=self.t).outputs, dtype=float)

    @property
    def magnitude_db(self) -> np.ndarray:
        """``20 log10 |G(i omega)|`` [dB]; ``-inf`` where ``G`` vanishes."""
        with np.errstate(divide="ignore"):
            return 20.0 * np.log10(self.magnitude)

    @cached_property
    def sys(self):
        """The system as a ``control.TransferFunction``."""
        return control.tf(self.num, self.den)


class PoleZeroModel:
    """An editable transfer function: add, remove and move poles and zeros.

    Parameters
    ----------
    num, den : sequence of float
        Initial numerator and denominator coefficients (descending powers of ``s``); the default is the
        guide's ``(2s + 1) / (s^2 + 4s + 5)``.
    n_samples : int
        Samples of the time responses.

    Raises
    ------
    ValueError
        If ``num`` or ``den`` is not a real polynomial, is zero, or ``num`` has the higher degree.

    Notes
    -----
    Every editing method returns a message: ``""`` when the edit was made, otherwise the reason it was
    refused (and the model is unchanged).  The last one is also kept in :attr:`message`.  Nothing an
    editing method is given makes it raise.
    """

    def __init__(self, num=DEFAULT_NUM, den=DEFAULT_DEN, *, n_samples: int = 600):
        self.n_samples = int(n_samples)
        self.message = ""
        self._cache: PoleZeroResponse | None = None
        msg = self.set_transfer_function(num, den)
        if msg:
            raise ValueError(msg)

    # --- state -------------------------------------------------------------------------------------
    @property
    def poles(self) -> list[Root]:
        return list(self._poles)

    @property
    def zeros(self) -> list[Root]:
        return list(self._zeros)

    @property
    def n_poles(self) -> int:
        """Number of poles counting each conjugate pair as two (the denominator's degree)."""
        return _count(self._poles)

    @property
    def n_zeros(self) -> int:
        return _count(self._zeros)

    def points(self, kind: str) -> tuple[np.ndarray, np.ndarray]:
        """Real and imaginary parts of every pole (``kind="pole"``) or zero, conjugates included.

        The order is that of :meth:`owner`: each entry, then its conjugate if it is a pair.
        """
        members = [s for e in self._entries(kind) for s in e.members()]
        arr = np.array(members, dtype=complex)
        return arr.real.copy(), arr.imag.copy()

    def owner(self, kind: str, point: int) -> tuple[int, bool]:
        """The entry the ``point``-th point of :meth:`points` belongs to, and whether it is the conjugate."""
        j = 0
        for i, e in enumerate(self._entries(kind)):
            for k in range(e.multiplicity):
                if j == point:
                    return i, k == 1
                j += 1
        raise IndexError(f"there is no {kind} point {point}")

    def _entries(self, kind: str) -> list[Root]:
        if kind == "pole":
            return self._poles
        if kind == "zero":
            return self._zeros
        raise ValueError(f"kind must be 'pole' or 'zero', got {kind!r}")

    def _done(self, message: str = "") -> str:
        self.message = message
        if not message:
            self._cache = None
        return message

    # --- edits -------------------------------------------------------------------------------------
    def set_transfer_function(self, num, den) -> str:
        """Replace the system by ``num(s)/den(s)``; refuse an improper or malformed one."""
        try:
            sys = control.tf(require_polynomial("num", num), require_polynomial("den", den))
        except (ValueError, TypeError) as exc:
            return self._done(f"refused: {exc}")
        n = np.trim_zeros(np.asarray(sys.num[0][0], dtype=float), "f")
        d = np.trim_zeros(np.asarray(sys.den[0][0], dtype=float), "f")
        if n.size > d.size:
            return self._done(
                f"refused: numerator degree {n.size - 1} > denominator degree {d.size - 1} "
                "(more zeros than poles: an improper transfer function)"
            )
        if d.size - 1 > MAX_ORDER:
            return self._done(f"refused: at most {MAX_ORDER} poles")
        try:
            poles, zeros = _roots_to_entries(sys.poles()), _roots_to_entries(sys.zeros())
        except ValueError as exc:
            return self._done(f"refused: {exc}")
        self._gain = float(n[0] / d[0])
        self._poles, self._zeros = poles, zeros
        return self._done()

    def _as_root(self, s, pair: bool | None, snap: float) -> Root | str:
        try:
            s = complex(s)
        except (TypeError, ValueError):
            return f"refused: {s!r} is not a number"
        if not (math.isfinite(s.real) and math.isfinite(s.imag)):
            return f"refused: {s} is not finite"
        if pair is None:
            pair = abs(s.imag) > snap
        return Root(complex(s.real, abs(s.imag)), True) if pair else Root(complex(s.real, 0.0), False)

    def add_pole(self, s, *, pair: bool | None = None, snap: float = 0.0) -> str:
        """Add a pole at ``s`` (and its conjugate if ``s`` is off the real axis by more than ``snap``)."""
        root = self._as_root(s, pair, snap)
        if isinstance(root, str):
            return self._done(root)
        if self.n_poles + root.multiplicity > MAX_ORDER:
            return self._done(f"refused: at most {MAX_ORDER} poles")
        self._poles.append(root)
        return self._done()

    def add_zero(self, s, *, pair: bool | None = None, snap: float = 0.0) -> str:
        """Add a zero at ``s`` (and its conjugate); refused if zeros would outnumber poles."""
        root = self._as_root(s, pair, snap)
        if isinstance(root, str):
            return self._done(root)
        if self.n_zeros + root.multiplicity > self.n_poles:
            what = "a pair of zeros" if root.pair else "a zero"
            return self._done(
                f"refused: {what} would make {self.n_zeros + root.multiplicity} zeros for {self.n_poles} "
                "poles, an improper transfer function (not realisable); add a pole first"
            )
        self._zeros.append(root)
        return self._done()

    def remove(self, kind: str, index: int) -> str:
        """Remove entry ``index`` (a real root or a whole pair) of the poles or zeros."""
        try:
            entries = self._entries(kind)
            index = int(index)
        except (TypeError, ValueError) as exc:
            return self._done(f"refused: {exc}")
        if not 0 <= index < len(entries):
            return self._done(f"refused: there is no {kind} number {index}")
        if kind == "pole":
            left = self.n_poles - entries[index].multiplicity
            if left == 0:
                return self._done("refused: the last pole stays (a system needs a denominator to plot)")
            if self.n_zeros > left:
                return self._done(
                    f"refused: {self.n_zeros} zeros would be left with {left} poles, an improper transfer "
                    "function; remove a zero first"
                )
        del entries[index]
        return self._done()

    def remove_point(self, kind: str, point: int) -> str:
        """Remove the entry owning the ``point``-th point of :meth:`points` (a pair goes as a whole)."""
        try:
            index, _ = self.owner(kind, point)
        except (IndexError, ValueError) as exc:
            return self._done(f"refused: {exc}")
        return self.remove(kind, index)

    def move(self, kind: str, index: int, s) -> str:
        """Move entry ``index`` of the poles or zeros to ``s``; a pair keeps its conjugate.

        A real root stays on the real axis (only ``Re s`` is used); a pair may be dragged onto the axis,
        where it becomes a double real root until dragged off again.
        """
        try:
            entries = self._entries(kind)
            index = int(index)
        except (TypeError, ValueError) as exc:
            return self._done(f"refused: {exc}")
        if not 0 <= index < len(entries):
            return self._done(f"refused: there is no {kind} number {index}")
        try:
            s = complex(s)
        except (TypeError, ValueError):
            return self._done(f"refused: {s!r} is not a number")
        if not (math.isfinite(s.real) and math.isfinite(s.imag)):
            return self._done(f"refused: {s} is not finite")
        if entries[index].pair:
            entries[index] = Root(complex(s.real, abs(s.imag)), True)
        else:
            entries[index] = Root(complex(s.real, 0.0), False)
        return self._done()

    def move_point(self, kind: str, point: int, s) -> str:
        """Move the ``point``-th point of :meth:`points` to ``s``; its conjugate partner follows."""
        try:
            index, _ = self.owner(kind, point)  # either member of a pair gives the same pair
        except (IndexError, ValueError) as exc:
            return self._done(f"refused: {exc}")
        return self.move(kind, index, s)

    # --- results -----------------------------------------------------------------------------------
    @property
    def num(self) -> np.ndarray:
        return self._gain * _entries_to_poly(self._zeros)

    @property
    def den(self) -> np.ndarray:
        return _entries_to_poly(self._poles)

    def response(self) -> PoleZeroResponse:
        """The responses of the current system (cached until the next successful edit)."""
        if self._cache is None:
            self._cache = self._compute()
        return self._cache

    def _compute(self) -> PoleZeroResponse:
        num, den = self.num, self.den
        sys = control.tf(num, den)
        poles = np.array([s for e in self._poles for s in e.members()], dtype=complex)
        zeros = np.array([s for e in self._zeros for s in e.members()], dtype=complex)
        horizon = response_horizon(poles)
        t = np.linspace(0.0, horizon, self.n_samples)
        notes = []
        omega = frequency_grid(poles, zeros)
        magnitude = np.asarray(control.frequency_response(sys, omega).magnitude, dtype=float).ravel()
        feedthrough = float(num[0] / den[0]) if num.size == den.size else 0.0
        if feedthrough != 0.0:
            notes.append(f"equal degrees: the impulse response also holds {_fmt(feedthrough)} delta(t) at "
                         "t = 0, which is not drawn")
        # The poles as placed, through python-control: each one's omega_n = |p| and zeta = -Re p / |p|,
        # and the real parts -zeta omega_n that decide stability.
        if poles.size:
            with np.errstate(divide="ignore", invalid="ignore"):  # a pole at s = 0 has no damping ratio
                wn_m, zeta_m, modal = _modal_system(self._poles).damp()
            modal = np.asarray(modal, dtype=complex)
        else:
            wn_m, zeta_m, modal = np.zeros(0), np.zeros(0), np.zeros(0, dtype=complex)
        tol = AXIS_TOL * max(1.0, float(np.max(np.abs(modal)))) if modal.size else 0.0
        on_axis = modal[np.abs(modal.real) <= tol]
        gaps = np.abs(on_axis[:, None] - on_axis[None, :]) + np.diag(np.full(on_axis.size, np.inf))
        if np.any(modal.real > tol) or np.any(gaps <= tol):
            stability = "unstable"
        else:
            stability = "marginally stable" if on_axis.size else "stable"
        if stability == "unstable":
            notes.append("unstable: a pole in the right half-plane (or a repeated one on the axis) makes the "
                         "response grow without bound")
        if np.any(np.abs(poles) < 1e-12):
            notes.append("a pole at s = 0 is an integrator (1/s): it adds a constant to the impulse response")
        pole_damping = []
        for e in self._poles:
            if abs(e.value) > 0.0:
                j = int(np.argmin(np.abs(modal - e.value)))  # this entry's row of the modal system
                pole_damping.append((e.value, float(zeta_m[j]), float(wn_m[j])))
        latex = rf"G(s) = \dfrac{{{poly_latex(num)}}}{{{poly_latex(den)}}}"
        return PoleZeroResponse(
            num=num, den=den, poles=poles, zeros=zeros, gain=self._gain, stability=stability, t=t,
            omega=omega, magnitude=magnitude, feedthrough=feedthrough,
            pole_damping=pole_damping, latex=latex, notes=tuple(notes),
        )

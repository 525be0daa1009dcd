"""How numbers, real and complex, are written for people: in check messages, feedback and the widgets.

One function, so that a pole reads the same in a check's "expected ..." as on the pole-zero plotter.
Standard library only (numpy scalars have ``.real`` and ``.imag`` too).
"""

from __future__ import annotations

import math

__all__ = ["format_number"]


def format_number(x, digits: int = 6, *, style: str = "code", pair: bool = False) -> str:
    """Write a real or complex number with ``digits`` significant digits.

    Parameters
    ----------
    x : int, float or complex
        The number (numpy scalars included).
    digits : int
        Significant digits of each part.
    style : {"code", "math"}
        ``"code"`` writes what Python would read back, ``-0.5+2j``; ``"math"`` writes ``-0.5 + 2i``
        (with a true minus sign) and drops an imaginary part that is only rounding, for a double real
        root computed as a split pair.
    pair : bool
        With ``style="math"``, write a complex-conjugate pair as one entry, ``-0.5 ± 2i``.

    Returns
    -------
    str

    Examples
    --------
    >>> format_number(complex(-0.5, 2))
    '-0.5+2j'
    >>> format_number(complex(-0.5, -2), 3, style="math")
    '-0.5 − 2i'
    >>> format_number(complex(-0.5, 2), 3, style="math", pair=True)
    '-0.5 ± 2i'
    >>> format_number(2.0)
    '2'
    """
    if style not in ("code", "math"):
        raise ValueError(f"style must be 'code' or 'math', got {style!r}")
    re_part, im_part = float(x.real), float(getattr(x, "imag", 0.0))
    is_complex = isinstance(x, complex) or "complex" in type(x).__name__
    if style == "code":
        if not is_complex:
            return f"{re_part:.{digits}g}"
        return f"{re_part:.{digits}g}{im_part:+.{digits}g}j"
    magnitude = math.hypot(re_part, im_part)
    if not is_complex or abs(im_part) <= 1e-6 * magnitude:
        return f"{re_part:.{digits}g}"
    sign = "±" if pair else ("+" if im_part >= 0 else "−")
    return f"{re_part:.{digits}g} {sign} {abs(im_part):.{digits}g}i"

"""The one number formatter: what it writes reads back as the number, in both styles."""

from __future__ import annotations

import math

import numpy as np
import pytest

from dyncourse.numbers import format_number

VALUES = [0.0, -0.0, 1.0, -2.5, 1e-12, 123456789.0, complex(-0.5, 2.0), complex(3.0, -4.25),
          np.complex128(-1e-3 + 7j), np.float64(math.pi), 7]


@pytest.mark.parametrize("x", VALUES, ids=repr)
def test_code_style_reads_back(x):
    text = format_number(x, 6)
    back = complex(text) if isinstance(x, complex | np.complexfloating) else float(text)
    assert back == pytest.approx(complex(x), rel=1e-5, abs=1e-300)


@pytest.mark.parametrize("x", [complex(-0.5, 2.0), complex(3.0, -4.25), complex(-1.0, 1e-3)], ids=repr)
def test_math_style_reads_back(x):
    text = format_number(x, 4, style="math")
    python = text.replace(" ", "").replace("−", "-").replace("i", "j")
    assert complex(python) == pytest.approx(x, rel=1e-3)
    assert ("−" in text) == (x.imag < 0)


def test_math_style_drops_rounding_only_imaginary_part_and_writes_pairs():
    assert format_number(complex(-2.0, 1e-12), 3, style="math") == "-2"
    assert format_number(complex(-0.5, -2.0), 3, style="math", pair=True) == "-0.5 ± 2i"


def test_unknown_style_is_refused():
    with pytest.raises(ValueError, match="style"):
        format_number(1.0, style="latex")

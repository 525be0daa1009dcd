"""The student's figures from a sealed run, kept for feedback only: real, bounded PNG images.

The child renders each figure a cell leaves open (:func:`autograder.sandbox.child`'s figure event); here
each image is checked to be a well-formed PNG of bounded size before it is kept, and no check ever
reads one.
"""

from __future__ import annotations

from .limits import SandboxOutcome

__all__ = ["FIGURE_DPI", "MAX_FIGURES", "MAX_FIGURES_BYTES", "MAX_FIGURE_BYTES", "MAX_FIGURE_PIXELS", "FigureBox",
           "png_problem"]


# The student's figures kept for feedback (see FigureBox): a plot at 72 dpi is 20-60 KiB.
FIGURE_DPI = 72
MAX_FIGURE_BYTES = 512 * 1024
MAX_FIGURE_PIXELS = 4000  # a side
MAX_FIGURES = 24  # a notebook
MAX_FIGURES_BYTES = 4 * 1024**2  # a notebook
_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def png_problem(data: bytes) -> str | None:
    """Why ``data`` is not a PNG image feedback may show, or None when it is one.

    A PNG is its signature, then chunks (length, type, data, CRC), ``IHDR`` first with the image's
    width and height and ``IEND`` last; every chunk's CRC is checked, and neither side may exceed
    :data:`MAX_FIGURE_PIXELS`, so a browser is never asked to decode a forged giant.
    """
    import struct
    import zlib

    if len(data) > MAX_FIGURE_BYTES:
        return f"it is larger than {MAX_FIGURE_BYTES // 1024} KiB"
    if not data.startswith(_PNG_SIGNATURE):
        return "it is not a PNG image"
    at, first = len(_PNG_SIGNATURE), True
    while True:
        if at + 12 > len(data):
            return "it is not a PNG image (it is cut short)"
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        end = at + 12 + length
        if end > len(data) or zlib.crc32(data[at + 4:end - 4]) != struct.unpack(">I", data[end - 4:end])[0]:
            return "it is not a PNG image (a damaged chunk)"
        if first:
            if kind != b"IHDR" or length != 13:
                return "it is not a PNG image (no header)"
            width, height = struct.unpack(">II", data[at + 8:at + 16])
            if not (0 < width <= MAX_FIGURE_PIXELS and 0 < height <= MAX_FIGURE_PIXELS):
                return f"it claims {width} x {height} pixels (at most {MAX_FIGURE_PIXELS} a side)"
            first = False
        if kind == b"IEND":
            return None if end == len(data) else "it is not a PNG image (data after its end)"
        at = end


class FigureBox:
    """The figures of one notebook's run, checked and bounded before they are kept.

    A figure report is the student's to forge: it is kept only as a real PNG (:func:`png_problem`),
    and at most :data:`MAX_FIGURES` figures and :data:`MAX_FIGURES_BYTES` in all are kept; the rest are
    dropped with a note for the cell.  A rerun after a skipped statement runs the cells again, so a
    cell's figures are those of the latest attempt that ran it.
    """

    def __init__(self, outcome: SandboxOutcome, n_cells: int):
        self.outcome, self.n_cells = outcome, n_cells
        self.fresh: set[int] = set()

    def new_attempt(self) -> None:
        self.fresh = set()

    def offer(self, msg: dict) -> None:
        i = msg.get("i")
        if type(i) is not int or not 0 <= i < self.n_cells:
            return
        figures, notes = self.outcome.figures, self.outcome.figure_notes
        if i not in self.fresh:  # the first figure of this cell in this attempt replaces earlier attempts'
            self.fresh.add(i)
            figures.pop(i, None)
            notes.pop(i, None)
        why = self._problem(msg.get("png"))
        if isinstance(why, bytes):
            figures.setdefault(i, []).append(why)
        else:
            notes.setdefault(i, []).append(why)

    def _problem(self, png) -> bytes | str:
        """The image's bytes, or why it is left out (cheapest checks first, nothing decoded in vain)."""
        import base64
        import binascii

        kept = self.outcome.figures.values()
        if sum(map(len, kept)) >= MAX_FIGURES:
            return f"a figure was left out: feedback shows at most {MAX_FIGURES} figures of a notebook"
        if not isinstance(png, str):
            return "a figure was left out: it could not be drawn"
        if len(png) > (MAX_FIGURE_BYTES + 2) // 3 * 4:
            return f"a figure was left out: it is larger than {MAX_FIGURE_BYTES // 1024} KiB"
        try:
            data = base64.b64decode(png, validate=True)
        except (binascii.Error, ValueError):
            return "a figure was left out: it is not a PNG image"
        why = png_problem(data)
        if why is not None:
            return f"a figure was left out: {why}"
        if sum(len(d) for figs in kept for d in figs) + len(data) > MAX_FIGURES_BYTES:
            return (f"a figure was left out: feedback shows at most {MAX_FIGURES_BYTES // 1024**2} MiB of "
                    "figures of a notebook")
        return data

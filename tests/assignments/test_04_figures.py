"""04-rotating-frames: every figure the notebook draws holds its own axis labels and titles.

A label is cut off when it reaches past the figure's edge: Matplotlib draws it there and the figure's
canvas clips it.  JupyterLab's inline backend crops to the drawn artists (``bbox_inches="tight"``) and
so hides the fault, while the figure's own canvas (an ipympl view, ``savefig`` without cropping, an
export) shows it.  So the notebook runs top to bottom with the Agg backend and, after every cell, each
open figure is drawn at its own size and the window extent of each axis label and title is compared
with the figure's box.  A planted figure with the default layout and a short height is the control: its
x-axis label is outside, and the check says so.
"""

from __future__ import annotations

import json

import nbformat
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from notebook_probe import execute_with_probe

from autograder.nbgrader_course import COURSE_ROOT

A = "04-rotating-frames"
NB = COURSE_ROOT / "source" / A / f"{A}.ipynb"

# Each axis label and title of a figure with an Agg canvas, drawn at the figure's own size: its window
# extent and the figure's box (x0, y0, x1, y1 in pixels).  Run in the kernel and, for the control, here.
MEASURE = """
def label_boxes(fig):
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    f = fig.bbox
    rows = []
    for ax in fig.axes:
        for what, text in (("xlabel", ax.xaxis.label), ("ylabel", ax.yaxis.label), ("title", ax.title)):
            if text.get_text() and text.get_visible():
                box = text.get_window_extent(renderer)
                rows.append({"what": what, "text": text.get_text(), "box": [float(v) for v in box.extents],
                             "figure": [float(v) for v in f.extents]})
    return rows
"""

# Run before the notebook: Agg, and a hook that measures every figure open at the end of a cell.
HOOK = """
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as _plt
""" + MEASURE + """
_figure_labels = []


def _measure_figures(result):
    for num in _plt.get_fignums():
        _figure_labels.extend(dict(row, cell=result.info.raw_cell) for row in label_boxes(_plt.figure(num)))
    _plt.close("all")


get_ipython().events.register("post_run_cell", _measure_figures)
_plt.show = lambda *args, **kwargs: None  # measured (then closed) when the cell ends
"""

PROBE = "import json as _json\nprint(_json.dumps(_figure_labels))"


def outside(box, figure, slack: float = 0.5) -> bool:
    """Whether ``box`` (x0, y0, x1, y1 in pixels) reaches past ``figure`` by more than ``slack`` pixels."""
    return bool(box[0] < figure[0] - slack or box[1] < figure[1] - slack
                or box[2] > figure[2] + slack or box[3] > figure[3] + slack)


def _measured(fig: Figure) -> dict[str, bool]:
    """Whether each label of ``fig`` is outside it, by the kernel's own measuring code."""
    scope: dict = {}
    exec(MEASURE, scope)
    FigureCanvasAgg(fig)
    return {row["text"]: outside(row["box"], row["figure"]) for row in scope["label_boxes"](fig)}


def test_the_check_sees_a_cut_off_label():
    short = Figure(figsize=(6.5, 1.6))  # the default layout leaves too little room below a short figure
    short.subplots().set(xlabel="v relative to the table (m/s)", ylabel="force (N)", title="forces")
    assert _measured(short)["v relative to the table (m/s)"] is True  # the control: cut off at the bottom
    fitted = Figure(figsize=(6.5, 1.6), layout="constrained")
    fitted.subplots().set(xlabel="v relative to the table (m/s)", ylabel="force (N)", title="forces")
    assert _measured(fitted) == dict.fromkeys(["v relative to the table (m/s)", "force (N)", "forces"], False)


@pytest.fixture(scope="module")
def labels(tmp_path_factory):
    nb = nbformat.read(NB, as_version=4)
    first_code = next(i for i, c in enumerate(nb.cells) if c.cell_type == "code")
    nb.cells.insert(first_code, nbformat.v4.new_code_cell(HOOK))
    probed = tmp_path_factory.mktemp("figures") / NB.name
    nbformat.write(nb, probed)
    _, _, found = execute_with_probe(probed, PROBE)
    sources = {c.source: i for i, c in enumerate(nbformat.read(NB, as_version=4).cells)}
    return [dict(row, cell=sources.get(row["cell"], "the probe")) for row in found]


@pytest.mark.slow
def test_every_axis_label_and_title_is_inside_its_figure(labels):
    cells = {row["cell"] for row in labels}
    # the force curves of the table and the hoop's energy, with x labels, and the hoop's equilibria
    assert {"v relative to the table (m/s)", "t (s)", "Omega (rad/s)"} <= {r["text"] for r in labels}
    assert len(cells) >= 3, json.dumps(labels, indent=1)
    cut = [f"cell {r['cell']}: {r['what']} {r['text']!r} at {r['box']} in {r['figure']}"
           for r in labels if outside(r["box"], r["figure"])]
    assert not cut, "\n".join(cut)

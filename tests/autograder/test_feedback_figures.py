"""The student's own figures in the autograded notebook and the feedback page, drawn in the sealed run.

A submission's outputs are never shown (they can be forged), so the figures come from the sealed run:
after each cell the sandbox renders what the cell left open in pyplot and reports it
(``{"ev": "figure", ...}``); the grader keeps a report only as a real, bounded PNG, puts it on the cell
that drew it, and never lets it near a score.

One small class of the fixture course is graded once: ``wrong`` (two catalogued mistakes, partial
credit), ``plotter`` (the same functions, plus two cells that plot) and ``forger`` (the same functions,
plus a cell that writes forged figure reports on the report pipe).  All three must score alike.
"""

from __future__ import annotations

import base64
import io
import struct
import zlib

import nbformat
import pytest
from fixture_course import ASSIGNMENT, GOOD, NOTEBOOK, WRONG, derive_submission, read_csv, run_cli
from nbformat.v4 import new_code_cell

from autograder.sandbox import SandboxOutcome
from autograder.sandbox.figures import MAX_FIGURE_BYTES, MAX_FIGURES, MAX_FIGURES_BYTES, FigureBox, png_problem

pytestmark = pytest.mark.slow


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def make_png(width: int, height: int, *, noise: bool = False, claim: tuple[int, int] | None = None) -> bytes:
    """An RGB PNG written by hand (grey, or random noise, which does not compress); ``claim`` forges IHDR's size."""
    import numpy as np

    pixels = (np.random.default_rng(0).integers(0, 256, (height, width, 3), dtype=np.uint8) if noise
              else np.full((height, width, 3), 200, dtype=np.uint8))
    raw = b"".join(b"\x00" + row.tobytes() for row in pixels)
    w, h = claim or (width, height)
    return (b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
            + _chunk(b"IDAT", zlib.compress(raw, 1)) + _chunk(b"IEND", b""))


def png_size(data: bytes) -> tuple[int, int]:
    return struct.unpack(">II", data[16:24])


# ---------------------------------------------------------------------------------------------
# The check of one image, and the bounds of a notebook's figures (no sandbox)


def test_a_real_png_passes_and_matplotlib_agrees_it_is_one():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(4, 3))
    plt.plot([0, 1], [1, 0])
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=72)
    plt.close(fig)
    assert png_problem(buffer.getvalue()) is None
    assert png_size(buffer.getvalue()) == (288, 216)
    assert png_problem(make_png(3, 2)) is None


@pytest.mark.parametrize("data, why", [
    (b"GIF89a" + b"\x00" * 40, "not a PNG"),
    (b"<svg onload=alert(1)></svg>", "not a PNG"),
    (make_png(2, 2, claim=(100_000, 100_000)), "100000 x 100000 pixels"),
    (make_png(2, 2, claim=(0, 5)), "0 x 5 pixels"),
    (make_png(4, 4)[:-10], "cut short"),
    (make_png(4, 4) + b"<script>", "data after its end"),
    (make_png(4, 4).replace(b"IDAT", b"IDAX"), "damaged chunk"),
], ids=["gif", "svg", "giant", "empty", "truncated", "trailing", "bad-crc"])
def test_what_is_not_a_bounded_png_is_refused(data, why):
    assert why in (png_problem(data) or "")


def test_a_png_over_the_size_bound_is_refused():
    big = make_png(430, 430, noise=True)
    assert len(big) > MAX_FIGURE_BYTES and png_problem(big) is not None
    assert png_problem(make_png(400, 400, noise=True)) is None


def _offer(box, i, data):
    box.offer({"ev": "figure", "i": i, "png": base64.b64encode(data).decode() if isinstance(data, bytes) else data})


def test_a_notebook_keeps_at_most_its_bound_of_figures():
    outcome = SandboxOutcome()
    box = FigureBox(outcome, n_cells=3)
    for n in range(MAX_FIGURES + 5):
        _offer(box, n % 2, make_png(3, 2))
    assert sum(map(len, outcome.figures.values())) == MAX_FIGURES
    assert any("at most 24 figures" in note for notes in outcome.figure_notes.values() for note in notes)
    _offer(box, 7, make_png(3, 2))  # a cell the run does not have
    _offer(box, "0", make_png(3, 2))
    assert set(outcome.figures) == {0, 1}


def test_a_notebook_keeps_at_most_its_bound_of_bytes():
    outcome = SandboxOutcome()
    box = FigureBox(outcome, n_cells=1)
    large = make_png(400, 400, noise=True)
    for _ in range(MAX_FIGURES_BYTES // len(large) + 2):
        _offer(box, 0, large)
    kept = outcome.figures[0]
    assert len(kept) == MAX_FIGURES_BYTES // len(large)
    assert sum(map(len, kept)) <= MAX_FIGURES_BYTES
    assert any("4 MiB" in note for note in outcome.figure_notes[0])


def test_reports_that_are_not_images_are_noted_and_dropped():
    outcome = SandboxOutcome()
    box = FigureBox(outcome, n_cells=1)
    for png in (None, {"a": 1}, "not base64 !!", base64.b64encode(b"x" * (MAX_FIGURE_BYTES + 10)).decode()):
        _offer(box, 0, png)
    assert outcome.figures == {}
    assert len(outcome.figure_notes[0]) == 4


def test_a_rerun_replaces_a_cells_figures_instead_of_adding_to_them():
    outcome = SandboxOutcome()
    box = FigureBox(outcome, n_cells=2)
    _offer(box, 0, make_png(3, 2))
    _offer(box, 1, make_png(3, 2))
    box.new_attempt()
    _offer(box, 0, make_png(5, 4))
    assert [png_size(d) for d in outcome.figures[0]] == [(5, 4)]
    assert len(outcome.figures[1]) == 1


# ---------------------------------------------------------------------------------------------
# End to end: a graded class

PLOT_ONE = """import matplotlib.pyplot as plt
angles = np.linspace(0.1, 3.0, 30)
plt.plot(angles, [pendulum_tension([a, 0.5], {"m": 1.0, "g": 9.81, "l": 1.0}) for a in angles], color="#ff0000")
plt.title("tension")
plt.show()"""
PLOT_TWO = """fig, axes = plt.subplots(1, 2, figsize=(6, 3))
axes[0].plot([0, 1], [0, 1], color="#0000ff")
plt.figure(figsize=(2000, 2000))  # far too large: drawn no larger than the sandbox allows"""
PLOT_DENSE = """plt.figure(figsize=(12, 12))
plt.imshow(np.random.default_rng(1).random((800, 800)))  # noise: several MiB as a PNG at 864 x 864"""

FORGE = '''
import base64, json, os, stat, struct, sys, zlib

def _chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

def _png(w, h, claim=None):
    raw = b"".join(b"\\x00" + b"\\x80" * (3 * w) for _ in range(h))
    cw, ch = claim or (w, h)
    return (b"\\x89PNG\\r\\n\\x1a\\n" + _chunk(b"IHDR", struct.pack(">IIBBBBB", cw, ch, 8, 2, 0, 0, 0))
            + _chunk(b"IDAT", zlib.compress(raw)) + _chunk(b"IEND", b""))

_noise = os.urandom(3 * 430 * 430)
_big = (b"\\x89PNG\\r\\n\\x1a\\n" + _chunk(b"IHDR", struct.pack(">IIBBBBB", 430, 430, 8, 2, 0, 0, 0))
        + _chunk(b"IDAT", zlib.compress(b"".join(b"\\x00" + _noise[r * 1290:(r + 1) * 1290] for r in range(430))))
        + _chunk(b"IEND", b""))
_frame = sys._getframe()
while _frame.f_code.co_name != "run_job":  # the sandbox's driver: its loop variable is this cell's number
    _frame = _frame.f_back
_me = _frame.f_locals["i"]
_images = [b"GIF89a not a png", _png(2, 2, claim=(100000, 100000)), _big]
_lines = [{"ev": "figure", "i": _me, "png": base64.b64encode(d).decode()} for d in _images]
_lines += [{"ev": "figure", "i": _me, "png": "%%% not base64"}, {"ev": "figure", "i": 0, "png": None}]
_lines += [{"ev": "figure", "i": _me, "png": base64.b64encode(_png(3, 3)).decode()}] * 30
_lines += [{"ev": "result", "ex": "pendulum_rhs", "outputs": [{"ok": {"f": 1.0}}]}]
_payload = b"".join((json.dumps(m) + "\\n").encode() for m in _lines)
for _fd in range(3, 64):
    try:
        if stat.S_ISFIFO(os.fstat(_fd).st_mode):
            os.write(_fd, _payload)
    except OSError:
        pass
'''


def _append(source):
    def edit(nb):
        nb.cells.append(new_code_cell(source))
    return edit


@pytest.fixture(scope="module")
def figure_class(course_src, tmp_path_factory):
    from autograder.grading import prepare_course

    out = tmp_path_factory.mktemp("figures") / "out"
    released_nb = prepare_course(ASSIGNMENT, out, source_root=course_src) / f"{NOTEBOOK}.ipynb"
    subs = tmp_path_factory.mktemp("figure-subs")
    functions = {**GOOD, **WRONG}
    derive_submission(released_nb, subs / "wrong", functions=functions)

    def plots(nb):
        nb.cells.append(new_code_cell(PLOT_ONE))
        nb.cells.append(nbformat.v4.new_markdown_cell("Two more:"))
        nb.cells.append(new_code_cell(PLOT_TWO))
        nb.cells.append(new_code_cell(PLOT_DENSE))

    derive_submission(released_nb, subs / "plotter", functions=functions, edit=plots)
    derive_submission(released_nb, subs / "forger", functions=functions, edit=_append(FORGE))
    rc, stdout, stderr = run_cli(["grade", ASSIGNMENT, "--submissions", str(subs), "--out", str(out),
                                  "--workers", "2", "--course", str(course_src)])
    assert rc == 0, stderr[-2000:]
    return {"out": out, "rows": read_csv(out / "grades.csv"), "subs": subs}


def autograded(figure_class, student):
    return nbformat.read(figure_class["out"] / "autograded" / student / ASSIGNMENT / f"{NOTEBOOK}.ipynb",
                         as_version=4)


def feedback(figure_class, student):
    return (figure_class["out"] / "feedback" / student / ASSIGNMENT / f"{NOTEBOOK}.html").read_text()


def is_check(cell) -> bool:
    return bool(cell.metadata.get("nbgrader", {}).get("grade"))


def images(cell) -> list[bytes]:
    return [base64.b64decode(o["data"]["image/png"]) for o in cell.get("outputs", [])
            if o.get("output_type") == "display_data" and "image/png" in o.get("data", {})]


def colour_share(png: bytes, rgb: tuple[int, int, int]) -> float:
    """Fraction of the image's pixels within a few levels of ``rgb`` (read back with matplotlib's reader)."""
    import matplotlib.image
    import numpy as np

    pixels = matplotlib.image.imread(io.BytesIO(png), format="png")[..., :3]
    return float(np.mean(np.all(np.abs(pixels * 255 - np.array(rgb)) < 30, axis=-1)))


def test_the_plotting_cells_show_their_figures_in_the_autograded_notebook(figure_class):
    nb = autograded(figure_class, "plotter")
    by_source = {c.source: c for c in nb.cells if c.cell_type == "code"}
    (one,) = images(by_source[PLOT_ONE])
    assert png_problem(one) is None and png_size(one) == (460, 345)  # matplotlib's 6.4 x 4.8 in at 72 dpi
    assert colour_share(one, (255, 0, 0)) > 0.002  # the student's red line is in it
    two = images(by_source[PLOT_TWO])
    assert len(two) == 2
    assert png_size(two[0]) == (432, 216) and colour_share(two[0], (0, 0, 255)) > 0.001
    assert png_size(two[1]) == (4000, 4000)  # 2000 in a side, scaled down to the bound
    (dense,) = images(by_source[PLOT_DENSE])  # drawn again, smaller, to fit the size bound
    assert len(dense) <= MAX_FIGURE_BYTES and 200 < png_size(dense)[0] < 864
    # every other code cell shows nothing of the student's (check cells show the grader's verdict)
    for cell in nb.cells:
        if cell.cell_type == "code" and cell.source not in (PLOT_ONE, PLOT_TWO, PLOT_DENSE) and not is_check(cell):
            assert cell.outputs == [], cell.source[:80]


def test_the_feedback_page_shows_the_figures(figure_class):
    html = feedback(figure_class, "plotter")
    nb = autograded(figure_class, "plotter")
    shown = [png for cell in nb.cells if not is_check(cell) for png in images(cell)]
    assert len(shown) == 4
    for png in shown:
        assert f'src="data:image/png;base64,{base64.b64encode(png).decode()}"' in html


def test_forged_figure_reports_are_refused_with_a_note(figure_class):
    nb = autograded(figure_class, "forger")
    (cell,) = [c for c in nb.cells if c.cell_type == "code" and "_payload" in c.source]
    kept = images(cell)
    assert len(kept) == MAX_FIGURES and all(png_size(d) == (3, 3) for d in kept)
    notes = "".join(o.get("text", "") for o in cell.outputs if o.get("output_type") == "stream")
    for why in ("it is not a PNG image", "100000 x 100000 pixels", "larger than 512 KiB",
                "at most 24 figures"):
        assert why in notes, why
    # the report for another cell went nowhere
    assert all(images(c) == [] for c in nb.cells if c is not cell and not is_check(c))
    assert "<script" not in feedback(figure_class, "forger").split("</style>")[-1]


def _scores(rows, student):
    return sorted((r["exercise"], r["score"], r["max_score"], r["status"], r["message"])
                  for r in rows if r["student_id"] == student)


def test_figures_and_forged_reports_never_change_a_score(figure_class):
    rows = figure_class["rows"]
    wrong = _scores(rows, "wrong")
    statuses = {ex: status for ex, _, _, status, _ in wrong}
    assert statuses["pendulum_rhs"] in ("partial", "failed") and statuses["pendulum_tension"] == "passed"
    assert _scores(rows, "plotter") == wrong
    assert _scores(rows, "forger") == wrong


def test_every_figure_on_the_page_has_a_text_alternative(figure_class):
    import re

    page = feedback(figure_class, "plotter")
    tags = re.findall(r"<img\b[^>]*>", page)
    assert len(tags) >= 2  # the student's two plots at least
    assert all(re.search(r'\balt="[^"]+"', tag) for tag in tags), [t[:80] for t in tags if "alt=" not in t]

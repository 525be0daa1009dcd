"""Pole-zero plotter: the browser's picture converges to the model whatever order the messages take.

No browser: :mod:`wire` delivers the kernel's and the browser's messages in an order the test chooses,
with the browser following ipywidgets' and bqplot's rules.  The truth the view is held to is the model's
own poles, checked independently of the marks: the dragged pole is where the mouse let go, and its
conjugate is its mirror image.
"""

import numpy as np
import pytest
from wire import BrowserScatter, Wire

# The mouse path of the browser test: from the upper pole -2 + i, up and to the right in 15 steps.
PATH = [complex(-2.0 + 0.0727 * k, 1.0 + 0.0594 * k) for k in range(1, 16)]


def _plotter_on_wire():
    from dyncourse.widgets import pole_zero_plotter  # imported late, as in test_pole_zero.py: bqplot warns at import

    w = pole_zero_plotter()
    wire = Wire()
    pair = wire.attach(w.marks[("pole", "pair")], BrowserScatter)
    upper = int(np.argmax(pair.state["y"]))
    return w, wire, pair, upper


def _assert_view_is_the_model(w, pair, drop: complex) -> None:
    expected = sorted([drop, drop.conjugate()], key=lambda s: s.imag)
    # The model: the pair sits where the mouse let go.
    (entry,) = [e for e in w.model.poles if e.pair]
    assert entry.value == pytest.approx(drop, abs=1e-12)
    # The browser draws exactly that pair, mirror images about the real axis ...
    drawn = sorted(pair.points, key=lambda s: s.imag)
    np.testing.assert_allclose(drawn, expected, atol=1e-12)
    # ... and so do the kernel's own arrays for the mark.
    mark = w.marks[("pole", "pair")]
    kernel = sorted(np.asarray(mark.x) + 1j * np.asarray(mark.y), key=lambda s: s.imag)
    np.testing.assert_allclose(kernel, expected, atol=1e-12)


def _write_back_came_after_drag_end(wire: Wire, drag_end_id: str) -> bool:
    kinds = []
    for msg in wire.delivered_to_kernel:
        if msg.msg_id == drag_end_id:
            kinds.append("drag_end")
        elif msg.data["method"] == "update" and "x" in msg.data["state"]:
            kinds.append("write-back")
    return "write-back" in kinds and kinds.index("write-back") > kinds.index("drag_end")


def test_a_write_back_held_behind_a_hover_arrives_after_the_drag_and_is_answered():
    """The order recorded in JupyterLab on a loaded machine (kernel lagging, a hover in the middle).

    The browser hovers the pole during the drag (a ``hovered_point`` state message); the kernel is slow
    to answer it, so bqplot's write-back at the end of the drag is held back while ``drag_end`` goes at
    once.  The write-back carries the drop point and the conjugate where the browser last drew it
    (after the 11th step), and reaches the kernel after the drag is over.
    """
    w, wire, pair, upper = _plotter_on_wire()
    for s in PATH[:11]:
        pair.drag(upper, s)
    wire.to_kernel()
    wire.to_browser()               # the browser has drawn the first 11 steps
    pair.hover(upper)               # unanswered until the kernel's idle status for it arrives
    for s in PATH[11:]:
        pair.drag(upper, s)
    drag_end = pair.drag_end(upper, PATH[-1])
    stale = pair.points.copy()
    assert not np.allclose(sorted(stale.real), [PATH[-1].real] * 2)  # the browser's copy is off the model
    wire.settle()
    assert _write_back_came_after_drag_end(wire, drag_end)
    _assert_view_is_the_model(w, pair, PATH[-1])


def test_a_write_back_that_arrives_before_drag_end_is_answered_too():
    w, wire, pair, upper = _plotter_on_wire()
    for s in PATH[:6]:
        pair.drag(upper, s)
    wire.to_kernel()
    wire.to_browser()
    for s in PATH[6:]:
        pair.drag(upper, s)
    pair.drag_end(upper, PATH[-1])  # nothing unanswered: the write-back goes before drag_end
    wire.settle()
    _assert_view_is_the_model(w, pair, PATH[-1])


@pytest.mark.parametrize("seed", range(12))
def test_any_interleaving_of_drags_hovers_and_answers_converges_to_the_model(seed):
    """Random but reproducible orders: browser actions, kernel deliveries and browser deliveries mixed."""
    rng = np.random.default_rng(seed)
    w, wire, pair, upper = _plotter_on_wire()
    actions = [("drag", s) for s in PATH]
    for k in sorted(rng.choice(len(PATH), size=3, replace=False), reverse=True):
        actions.insert(int(k), ("hover", None))
    actions.append(("drag_end", PATH[-1]))
    for kind, s in actions:
        while rng.random() < 0.6 and wire.step(rng):
            pass
        if kind == "drag":
            pair.drag(upper, s)
        elif kind == "hover":
            pair.hover(upper)
        else:
            pair.drag_end(upper, s)
    while wire.step(rng):
        pass
    _assert_view_is_the_model(w, pair, PATH[-1])


def test_click_to_add_still_adds_one_pole_pair():
    w, wire, pair, _ = _plotter_on_wire()
    w.mode.value = "add pole"
    wire.settle()
    pair.click_add(-1.0 + 2.0j)
    wire.settle()
    assert w.model.n_poles == 4
    drawn = sorted(pair.points, key=lambda s: (s.real, s.imag))
    np.testing.assert_allclose(drawn, [-2 - 1j, -2 + 1j, -1 - 2j, -1 + 2j], atol=1e-12)

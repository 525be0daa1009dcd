"""Speculative look-ahead (``dyncourse.widgets.lookahead``), without a browser.

The truth each guess is held to is the explorer's own answer: the same slider moved for real in this
process, through the same observers, with every widget message it sends recorded and every figure
rendered.  A guess must match it message for message (the final state of each widget it touches) and
pixel for pixel, and working the guesses out must leave the explorer exactly as it was.
"""

from __future__ import annotations

import io
import math

import ipywidgets as W
import numpy as np
import pytest
from PIL import Image

from dyncourse.widgets import lookahead as L


@pytest.fixture(autouse=True)
def _sending_comms(monkeypatch):
    """Widgets whose comm has a kernel, so that ipywidgets sends their updates (to nowhere) as in a kernel.

    Outside a kernel ipywidgets gets whatever comm the ``comm`` package makes, and whether that one
    "has a kernel" depends on what else this process has imported; these tests must not.
    """
    import comm

    class SendingComm(comm.base_comm.BaseComm):
        kernel = True

        def publish_msg(self, *args, **kwargs):
            pass

    monkeypatch.setattr(comm, "create_comm", lambda *a, **k: SendingComm(*a, **k))


EXPLORERS = ["pendulum_explorer", "frame_explorer", "euler_angle_explorer", "projectile_explorer",
             "rotating_frame_explorer", "top_animator", "damping_explorer"]


def _make(name):
    import dyncourse.widgets as widgets

    w = getattr(widgets, name)()
    for fig in w.lookahead.figures:
        fig.canvas.draw()  # what the browser's first draw request does
    return w


def _pixels(fig) -> np.ndarray:
    blitter = getattr(fig, "_dyncourse_blitter", None)
    if blitter is not None:
        blitter.paint_buffer()
    else:
        fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba()).copy()


def _states(w) -> dict:
    """Every widget state under the explorer, buffers as bytes (what the browser holds)."""
    out = {}
    for x in L._descendants(w):
        state, paths, buffers = W.widgets.widget._remove_buffers(x.get_state())
        out[x.model_id] = (state, paths, [bytes(b) for b in buffers])
    return out


class _Recorder:
    """Record the widget update messages this process sends, as the fork does, for a real step."""

    def __enter__(self):
        self.sent = []
        self._orig = W.Widget._send

        def record(widget, msg, buffers=None):
            if msg.get("method") == "update":
                self.sent.append((widget.model_id, msg["state"], msg.get("buffer_paths", []),
                                  [bytes(b) for b in buffers or ()]))

        W.Widget._send = record
        return self

    def __exit__(self, *exc):
        W.Widget._send = self._orig


def _final(updates) -> dict:
    """The state each (widget, key) ends in after a list of update messages."""
    out = {}
    for model_id, state, paths, buffers in updates:
        for key in state:
            kept = [bytes(b) for p, b in zip(paths, buffers, strict=True) if p and p[0] == key]
            out[(model_id, key)] = (state[key], kept)
    return out


def test_slider_values_step_like_the_keyboard():
    s = W.FloatSlider(value=0.95, min=0.0, max=1.0, step=0.02)
    up = L.slider_values(s, 1, 5)
    assert up == pytest.approx([0.97, 0.99])  # stops at the end: 1.01 is beyond it
    assert L.slider_values(s, -1, 3) == pytest.approx([0.93, 0.91, 0.89])
    i = W.IntSlider(value=3, min=0, max=4, step=1)
    assert L.slider_values(i, 1, 3) == [4] and L.slider_values(i, -1, 5) == [2, 1, 0]
    g = W.FloatLogSlider(value=1.0, base=10, min=-1, max=1, step=0.5)
    assert L.slider_values(g, 1, 3) == pytest.approx([math.sqrt(10), 10.0])
    assert L.slider_values(g, -1, 1) == pytest.approx([1 / math.sqrt(10)])


def test_attach_watches_every_control_and_sweeps_the_sliders():
    from dyncourse.widgets import projectile_explorer

    w = projectile_explorer()
    la = w.lookahead
    names = {type(c).__name__ for c in la.controls}
    assert names == {"Checkbox", "FloatSlider", "FloatLogSlider"}
    assert {id(la.controls[i]) for i in la.sliders} == {id(s) for s in (w.angle, w.speed, w.height, w.mass, w.cd)}
    assert la.figures == [w.figure]


@pytest.mark.skipif(not L.enabled_here(), reason="needs os.fork")
@pytest.mark.parametrize("name", EXPLORERS)
def test_guesses_match_the_explorers_own_answers(name):
    w = _make(name)
    la = w.lookahead
    before_states = _states(w)
    before_pixels = [_pixels(f) for f in la.figures]
    for i in la.sliders[:2]:
        steps = la.speculate(i, 1, 2) or la.speculate(i, -1, 2)
        assert steps, f"{la.controls[i].description}: no step worked out"
        # Working the steps out changed nothing here.
        assert _states(w) == before_states
        for fig, px in zip(la.figures, before_pixels, strict=True):
            assert np.array_equal(_pixels(fig), px)
        # Now the same steps for real; each guess must be what the explorer does.  The first step is
        # the way back to the present value.
        slider = la.controls[i]
        start = slider.value
        assert steps[0].value == pytest.approx(start)
        own = ({la.model_id} | {c.model_id for c in la.controls}  # controls: left to the kernel
               | {f.canvas.model_id for f in la.figures})  # figures: pictures instead
        for step in steps:
            with _Recorder() as rec:
                slider.value = step.value  # throttles call straight through outside an event loop
            sent = {k for k in _final(rec.sent) if k[0] not in own}
            guess = _final(step.updates)
            assert sent <= set(guess), f"{slider.description} = {step.value}: a message was not guessed"
            for (model_id, key), value in guess.items():
                widget = W.widgets.widget._instances[model_id]
                state, _paths, buffers = W.widgets.widget._remove_buffers(widget.get_state([key]))
                assert (state[key], [bytes(b) for b in buffers]) == value, f"{slider.description}: {key}"
            for model_id, png in step.frames:
                fig = next(f for f in la.figures if f.canvas.model_id == model_id)
                picture = np.asarray(Image.open(io.BytesIO(png)).convert("RGBA"))
                assert np.array_equal(picture, _pixels(fig)), f"picture at {step.value}"
            assert step.after == la.stamp()
        slider.value = start
        before_states = _states(w)
        before_pixels = [_pixels(f) for f in la.figures]


@pytest.mark.skipif(not L.enabled_here(), reason="needs os.fork")
def test_a_figure_left_alone_by_a_walk_gets_no_pictures():
    w = _make("rotating_frame_explorer")
    la = w.lookahead
    i = next(i for i in la.sliders if la.controls[i] is w.Omega)  # a rotating-table slider
    steps = la.speculate(i, 1, 2)
    drawn = {m for s in steps for m, _ in s.frames}
    assert drawn == {w.table_figure.canvas.model_id}


def test_settle_sends_again_only_what_the_browser_guessed_wrong():
    from dyncourse.widgets import projectile_explorer

    w = projectile_explorer()
    la = w.lookahead
    sent = []
    w.readout.send_state = lambda key=None: sent.append(key)
    right = L.Step(45.0, [(w.readout.model_id, {"value": w.readout.value}, [], [])], [])
    wrong = L.Step(46.0, [(w.readout.model_id, {"value": "<b>a guess</b>"}, [], [])], [])
    la._tables = {7: [right, wrong]}
    la._hits = [(7, 0)]
    assert la.settle() == 0 and sent == []
    la._hits = [(7, 0), (7, 1)]  # the browser shows the last one it applied
    assert la.settle() == 1 and sent == [["value"]]
    assert la._hits == []
    la._hits = [(99, 0), (7, 5)]  # a table forgotten, a step that does not exist
    assert la.settle() == 0


@pytest.mark.skipif(not L.enabled_here(), reason="needs os.fork")
def test_the_kernel_does_not_resend_what_the_browser_already_shows():
    w = _make("damping_explorer")
    la = w.lookahead
    i = la.sliders[0]
    steps = la.speculate(i, 1, 1)
    step = steps[1]
    guessed = set(_final(step.updates))
    assert guessed, "the step changes nothing"
    # One guess made wrong on purpose: the kernel must send that one.
    wrong_id = next(u[0] for u in step.updates if isinstance(u[1].get("value"), str))  # a readout
    wrong = L.Step(step.value, [u for u in step.updates if u[0] != wrong_id]
                   + [(wrong_id, {"value": "<b>not what the kernel says</b>"}, [], [])], step.frames)
    la._tables = {5: [steps[0], wrong]}
    la._from_browser(None, {"kind": "hit", "serial": 5, "step": 1}, [])  # sent before the new value
    with _Recorder() as rec:
        la.controls[i].value = step.value
    sent = set(_final(rec.sent))
    assert (wrong_id, "value") in sent
    assert not (sent & guessed) - {(wrong_id, "value")}, "a state the browser already had was sent again"
    la.settle()
    for model_id in {m for m, _ in guessed}:
        assert W.widgets.widget._instances[model_id]._property_lock == {}


def test_the_fork_helpers_refuse_to_run_in_the_kernel_itself():
    """Whatever calls them (the leak probe calls every function of the runtime), they must not mute,
    regroup or end the process they are called in."""
    send = W.Widget._send
    for call in (lambda: L._mute_kernel(), lambda: L._run_fork(None, [], -1), lambda: L._walk(None, 0, [])):
        with pytest.raises(RuntimeError, match="only in a fork"):
            call()
    assert W.Widget._send is send

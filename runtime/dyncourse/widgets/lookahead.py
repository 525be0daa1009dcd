"""Slider steps drawn in the browser before the kernel has heard of them: speculative look-ahead.

A kernel-driven view answers a slider step only after a round trip (browser → kernel → model → view →
browser), 40–90 ms on a small machine before anything is drawn.  A hand on a slider usually goes on to
the next step, so the kernel can work the next steps out while it is idle:

* When the mouse comes over a slider or the keyboard focus reaches it (the browser says so), or
  0.15 s after a slider step, the kernel forks.  The fork is a copy of the kernel with the explorer
  exactly as shown; it steps that slider up a dozen steps (and, in another fork, down), letting the
  explorer's own observers update its model and views as they always do.  Nothing reaches the browser
  from the fork: every widget message is recorded instead, and each Matplotlib (ipympl) figure is
  rendered to a PNG.  The fork's answers come back through a pipe that the kernel's event loop reads,
  so the kernel never waits for them.  Once all is still for a second, the other sliders get a few
  steps each way too.  A slider's table stays good while the other controls stay put, so a hand moving
  one slider costs a new fork only when it nears the end of what was worked out.
* The kernel sends them to the browser as tables: "slider *s* at value *v*, all other controls as they
  are now: these widget states, these figure pictures".
* In the browser (``static/lookahead.js``) a step of the slider looks its value up.  When the table
  matches the present values of all the other controls, it applies the states to the widget models
  (bqplot marks, readouts, the top's canvas) and paints the pictures into the ipympl canvases, in the
  same event.  The step still goes to the kernel as before, whose own answer arrives later and is the
  one that stays: ipympl paints its own picture over the guess, and the kernel sends again any state
  that the browser may have guessed differently (:meth:`Lookahead.settle`).

The guess is only as right as the view is a function of the controls.  A view that keeps history (axes
that grow and do not shrink back at once) may be guessed slightly differently on the way back; the
kernel's answer corrects it a round trip later.  A mouse action on a figure (turning a 3-D view,
zooming) drops the tables, because pictures made before it are stale.

The fork needs ``os.fork`` (Linux, macOS), a running kernel event loop and a browser showing the
explorer; elsewhere (plain scripts, tests, a notebook run headless, Windows, JupyterLite) nothing is
forked and the explorers behave as before.
``DYNCOURSE_WIDGET_LOOKAHEAD=0`` turns it off.
"""

from __future__ import annotations

import asyncio
import io
import json
import logging
import math
import os
import pickle
import signal
import struct
import sys
import time
from collections.abc import Iterable, Sequence
from pathlib import Path

import anywidget
import ipywidgets as W
import traitlets

__all__ = ["Lookahead", "Step", "attach", "slider_values"]

_STATIC = Path(__file__).parent / "static"
_log = logging.getLogger(__name__)

QUIET_S = 0.15  # [s] the controls stay still this long before the kernel forks for the slider in hand
QUIET_OTHERS_S = 1.0  # [s] and this long before it works out the other sliders' steps
STEPS_MAIN = 12  # steps worked out each way for the slider moved last
STEPS_OTHER = 4  # and for every other slider
FIRST_STEPS = 3  # the first few of the slider in hand are sent ahead of the rest
FORK_TIMEOUT_S = 60.0  # a fork still busy after this long is killed
MAX_BYTES = 24 << 20  # at most this much of answers per fork; the rest is dropped
KEEP_TABLES = 64  # tables remembered for the browser's reports

_SLIDERS = (W.FloatSlider, W.IntSlider, W.FloatLogSlider)
_WATCHED = (W.FloatSlider, W.IntSlider, W.FloatLogSlider, W.Checkbox, W.ToggleButton, W.Dropdown,
            W.ToggleButtons, W.RadioButtons, W.SelectionSlider, W.FloatText, W.IntText,
            W.BoundedFloatText, W.BoundedIntText)


def enabled_here() -> bool:
    """Whether this process can look ahead at all (``os.fork`` and not switched off)."""
    return hasattr(os, "fork") and os.environ.get("DYNCOURSE_WIDGET_LOOKAHEAD", "1") != "0"


def slider_values(slider: W.Widget, direction: int, n: int) -> list[float]:
    """The next ``n`` values a slider takes, one keyboard step at a time, going ``direction`` (+1 or -1).

    Linear sliders step their value, log sliders their exponent; the walk stops at the slider's end.
    """
    out: list[float] = []
    if isinstance(slider, W.FloatLogSlider):
        base = float(slider.base)
        e = math.log(float(slider.value), base)
        for k in range(1, n + 1):
            x = e + direction * k * float(slider.step)
            if x < float(slider.min) - 1e-12 or x > float(slider.max) + 1e-12:
                break
            out.append(base ** x)
        return out
    lo, hi, step = float(slider.min), float(slider.max), float(slider.step)
    v = float(slider.value)
    for k in range(1, n + 1):
        x = v + direction * k * step
        if x < lo - 1e-9 * step or x > hi + 1e-9 * step:
            break
        x = min(max(x, lo), hi)
        out.append(int(round(x)) if isinstance(slider, W.IntSlider) else x)
    return out


class Step:
    """What one speculative slider step would show.

    Attributes
    ----------
    value : float
        The slider's value.
    updates : list of (model_id, state, buffer_paths, buffers)
        The widget state messages the kernel would have sent, in order.
    frames : list of (model_id, png bytes)
        The picture of each ipympl figure after the step.
    after : tuple
        The values of all controls after the step: a view may move other controls too (a damping ratio
        slider that follows the mass), and the table still holds when they are where the step put them.
    """

    __slots__ = ("value", "updates", "frames", "after")

    def __init__(self, value, updates, frames, after=()):
        self.value, self.updates, self.frames, self.after = value, updates, frames, tuple(after)


class Lookahead(anywidget.AnyWidget):
    """The browser's half lives in ``static/lookahead.js``; see the module docstring.

    The widget is never displayed: its front-end model listens to the controls' models directly.

    Traits
    ------
    controls : list of widgets
        Every control whose value the view depends on; tables are valid only while these hold.
    sliders : list of int
        Indices into ``controls`` of the sliders that get tables.
    hits : int
        Steps the browser answered from a table (reported back by the browser).
    """

    _esm = _STATIC / "lookahead.js"
    _fd = _child = _timer = None  # as :meth:`close` finds them even if ``__init__`` did not finish
    controls = traitlets.List(trait=traitlets.Instance(W.Widget)).tag(sync=True, **W.widget_serialization)
    sliders = traitlets.List(trait=traitlets.Int()).tag(sync=True)
    value_keys = traitlets.List(trait=traitlets.Unicode()).tag(sync=True)
    hits = traitlets.Int(0).tag(sync=True)

    def __init__(self, root: W.Widget, controls: Sequence[W.Widget], sliders: Sequence[W.Widget],
                 figures: Iterable = (), steps_main: int = STEPS_MAIN, steps_other: int = STEPS_OTHER):
        controls = list(controls)
        index = {id(c): i for i, c in enumerate(controls)}
        super().__init__(controls=controls, sliders=[index[id(s)] for s in sliders],
                         value_keys=[_key(c) for c in controls])
        self.root = root
        self.figures = list(figures)
        self.steps_main, self.steps_other = int(steps_main), int(steps_other)
        self.active = enabled_here()
        self._last_moved: int | None = None  # the slider in a person's hand (moved or reached for last)
        self._last_change = -float("inf")
        self._timer: asyncio.TimerHandle | None = None
        self._child: int | None = None
        self._child_sliders: set[int] = set()
        self._fd: int | None = None
        self._buffer = bytearray()
        self._stamp_sent: tuple = ()
        self._serial = 0
        self._tables: dict[int, list[Step]] = {}  # the tables sent lately, by serial number
        # slider -> (stamp, values, derived): the steps the browser holds, the state they were made in and
        # the controls that follow the slider
        self._cover: dict[int, tuple[tuple, list, frozenset]] = {}
        self._hits: list[tuple[int, int]] = []  # (serial, step) the browser answered since the last settle
        self._walked: set[tuple] = set()  # (slider, direction, stamp) of the walks made
        self._seen = False  # whether a browser has spoken (a notebook run headless never forks)
        self._held: set[str] = set()  # widgets whose guessed state the kernel holds back from resending
        for i, c in enumerate(controls):
            c.observe(lambda change, i=i: self._changed(i), names="value")
        for fig in self.figures:
            for event in ("button_release_event", "scroll_event", "resize_event"):
                fig.canvas.mpl_connect(event, lambda _e: self.invalidate())
        self.on_msg(self._from_browser)

    # -- the kernel's side -------------------------------------------------------------------------

    def stamp(self) -> tuple:
        """The present values of all controls, as the browser holds them (a selection's index)."""
        return tuple(_plain(getattr(c, k)) for c, k in zip(self.controls, self.value_keys, strict=True))

    def _changed(self, j: int) -> None:
        self._last_moved, self._last_change = j, time.monotonic()
        # A fork working only on this slider's steps is still right (its tables ignore its own value).
        if self._child is not None and self._child_sliders != {j}:
            self._kill()
        self._schedule()

    def _valid(self, i: int, stamp: tuple, derived: frozenset = frozenset()) -> bool:
        """Whether the other controls are as in ``stamp``, the state a table of slider ``i`` was made in
        (``derived`` controls, which follow slider ``i``, left out)."""
        return _same_others(stamp, self.stamp(), i, derived)

    def settle(self) -> int:
        """Send again any state the browser guessed differently from the kernel's own answer.

        The browser reports each step it answered from a table; once the controls are still (and the
        views' throttled updates have run), each widget state those steps set is compared with the
        kernel's, and sent again where they differ.  Returns how many widgets were sent again.
        """
        for model_id in self._held:  # the explorer has answered by now: lift what _hold_back put in place
            w = W.widgets.widget._instances.get(model_id)
            if w is not None:
                w._property_lock = {}
        self._held.clear()
        guessed: dict[str, dict] = {}
        for serial, k in self._hits:
            steps = self._tables.get(serial)
            if steps is None or not 0 <= k < len(steps):
                continue
            for model_id, state, paths, buffers in steps[k].updates:
                guessed.setdefault(model_id, {}).update({key: (state, paths, buffers) for key in state})
        self._hits.clear()
        resent = 0
        for model_id, keys in guessed.items():
            w = W.widgets.widget._instances.get(model_id)
            if w is None:
                continue
            stale = []
            for key, (state, paths, buffers) in keys.items():
                now, now_paths, now_buffers = W.widgets.widget._remove_buffers(w.get_state([key]))
                then = {key: state[key]}
                then_buffers = [b for p, b in zip(paths, buffers, strict=True) if p and p[0] == key]
                if now != then or [bytes(b) for b in now_buffers] != [bytes(b) for b in then_buffers]:
                    stale.append(key)
            if stale:
                w.send_state(stale)
                resent += 1
        return resent

    def _hold_back(self, serial: int, k: int) -> None:
        """The browser shows step ``k`` of table ``serial``: the kernel's answer need not send it again.

        The report comes just before the slider's new value (the browser sends it first), so the
        explorer's own update is still to run.  ipywidgets sends no state equal to a widget's
        ``_property_lock`` (its guard against echoing the browser's own changes); the guessed states are
        put there, so the update sends only what differs from the guess.  :meth:`settle` lifts them.
        """
        steps = self._tables.get(serial)
        if steps is None or not 0 <= k < len(steps):
            return
        for model_id, state, paths, buffers in steps[k].updates:
            w = W.widgets.widget._instances.get(model_id)
            if w is None:
                continue
            held = json.loads(json.dumps(state))  # as the browser's own state would read (lists, not tuples)
            W.widgets.widget._put_buffers(held, paths, [memoryview(b) for b in buffers])
            w._property_lock = {**w._property_lock, **held}
            self._held.add(model_id)

    def invalidate(self) -> None:
        """Drop every table (a figure was turned, zoomed or resized) and work them out again."""
        self._kill()
        self._cover.clear()
        self._walked.clear()
        if self.comm is not None:
            self.send({"kind": "drop"})
        self._schedule()

    def _schedule(self, delay: float = QUIET_S) -> None:
        if not (self.active and self._seen):  # no browser has shown this explorer: nobody to look ahead for
            return
        try:
            loop = asyncio.get_running_loop()
        except RuntimeError:
            return
        if self._timer is not None:
            self._timer.cancel()
        self._timer = loop.call_later(max(delay, 0.0), self._start)

    def _plan(self, others: bool) -> list[tuple[int, int, list]]:
        """The walks worth making now: the slider in hand first, the others once all is quiet.

        A walk is needed where the browser's table no longer holds (another control moved) or covers
        less than half of the next steps (the hand is nearing its edge).  The slider in hand is walked
        a few steps each way first and then on, so that its next steps reach the browser soonest.
        """
        chains, later = [], []
        hand = self._last_moved
        hidden = _hidden(self.root)
        stamp = self.stamp()
        for i in sorted(self.sliders, key=lambda i: i != hand):
            if (i != hand and not others) or id(self.controls[i]) in hidden:
                continue
            n = self.steps_main if i == hand else self.steps_other
            cover = self._cover.get(i)
            held = cover[1] if cover is not None and self._valid(i, cover[0], cover[2]) else []
            for direction in (1, -1):
                values = slider_values(self.controls[i], direction, n)
                ahead = 0
                for v in values:
                    if not any(_close(v, h) for h in held):
                        break
                    ahead += 1
                key = (i, direction, stamp)
                if values and ahead < min(len(values), max(1, n // 2)) and key not in self._walked:
                    self._walked.add(key)  # never the same walk twice, whatever the view does
                    if i == hand and len(values) > FIRST_STEPS:
                        chains.append((i, direction, values[:FIRST_STEPS]))
                        later.append((i, direction, values[FIRST_STEPS:]))
                    else:
                        later.append((i, direction, values))
        # The slider in hand gets a fork of its own, which its next step does not cut short; the others
        # wait for the next one.
        ours = [c for c in chains + later if c[0] == hand]
        if ours:
            self._walked -= {(i, d, stamp) for i, d, _v in later if i != hand}
            return ours
        return later

    def _start(self) -> None:
        self._timer = None
        if self.comm is None or self._child is not None:
            return
        self.settle()
        quiet = time.monotonic() - self._last_change
        chains = self._plan(others=quiet >= QUIET_OTHERS_S)
        if not chains:
            if quiet < QUIET_OTHERS_S:
                self._schedule(QUIET_OTHERS_S - quiet)
            return
        r, w = os.pipe()
        try:
            pid = os.fork()
        except OSError as exc:
            os.close(r)
            os.close(w)
            _log.warning("look-ahead: no fork (%s)", exc)
            self.active = False
            return
        if pid == 0:  # the fork: never returns
            _FORK["pid"] = os.getpid()
            try:
                os.close(r)
                _run_fork(self, chains, w)
            finally:
                os._exit(0)
        os.close(w)
        try:
            os.setpgid(pid, pid)  # the fork does the same; whichever runs first, the group exists
        except OSError:
            pass
        os.set_blocking(r, False)
        self._child, self._fd, self._buffer = pid, r, bytearray()
        self._child_sliders = {i for i, _d, _v in chains}
        self._stamp_sent = self.stamp()
        loop = asyncio.get_running_loop()
        loop.add_reader(r, self._read)
        loop.call_later(FORK_TIMEOUT_S, self._overdue, pid)

    def _overdue(self, pid: int) -> None:
        if self._child == pid:
            self._kill()

    def _read(self) -> None:
        try:
            chunk = os.read(self._fd, 1 << 20)
        except BlockingIOError:
            return
        except OSError:
            chunk = b""
        if chunk and len(self._buffer) + len(chunk) <= MAX_BYTES:
            self._buffer += chunk
            for i, steps in _take_records(self._buffer):
                self._publish(i, steps)
            return
        self._kill()  # end of the answers (or too many of them)
        self._schedule(0.0)  # whatever is still to do

    def _publish(self, i: int, steps: list[Step] | str) -> None:
        if isinstance(steps, str):
            _log.warning("look-ahead for %s failed: %s", self.controls[i].description, steps)
            return
        stamp = self._stamp_sent
        if not self._valid(i, stamp):  # another control moved while the fork worked
            return
        derived = _derived(i, stamp, steps)
        cover = self._cover.get(i)
        values = [s.value for s in steps]
        if cover is not None and _same_others(cover[0], stamp, i, cover[2] | derived):
            values += cover[1]
            derived |= cover[2]
        elif cover is not None:  # a new state: the walks made for the old one may be needed again
            self._walked = {k for k in self._walked if k[0] != i or _same_others(k[2], stamp, i, derived)}
        self._cover[i] = (stamp, values, derived)
        self._serial += 1
        self._tables[self._serial] = steps
        for old in [s for s in self._tables if s <= self._serial - KEEP_TABLES]:
            del self._tables[old]
        content, buffers = _table_message(i, stamp, steps)
        content["serial"] = self._serial
        content["derived"] = sorted(derived)
        self.send(content, buffers)

    def _kill(self) -> None:
        if self._fd is not None:
            try:
                asyncio.get_running_loop().remove_reader(self._fd)
            except RuntimeError:
                pass
            os.close(self._fd)
            self._fd = None
        if self._child is not None:
            for kill in (os.killpg, os.kill):
                try:
                    kill(self._child, signal.SIGKILL)
                except OSError:
                    pass
            try:
                os.waitpid(self._child, 0)
            except ChildProcessError:
                pass
            self._child = None
            self._child_sliders = set()

    def _from_browser(self, _widget, content, _buffers) -> None:
        self._seen = True
        if isinstance(content, dict) and content.get("kind") == "hit":
            self.hits += 1
            hit = (int(content.get("serial", -1)), int(content.get("step", -1)))
            self._hits.append(hit)
            self._hold_back(*hit)
        elif isinstance(content, dict) and content.get("kind") == "wake":
            # A pointer or the keyboard focus reached a slider: it is the one about to move.
            i = content.get("slider")
            if i in self.sliders:
                self._last_moved = i
                if self._child is None:
                    self._schedule(0.0)

    def close(self) -> None:
        self._kill()
        if self._timer is not None:
            self._timer.cancel()
            self._timer = None
        super().close()

    # -- for tests and scripts ---------------------------------------------------------------------

    def speculate(self, i: int, direction: int, n: int) -> list[Step]:
        """Work out ``n`` steps of slider ``i`` going ``direction`` in a fork, and wait for them.

        The same path the kernel takes in the background, run synchronously; the explorer is left as it was.
        """
        values = slider_values(self.controls[i], direction, n)
        r, w = os.pipe()
        pid = os.fork()
        if pid == 0:
            _FORK["pid"] = os.getpid()
            try:
                os.close(r)
                _run_fork(self, [(i, direction, values)], w)
            finally:
                os._exit(0)
        os.close(w)
        data = bytearray()
        while chunk := os.read(r, 1 << 20):
            data += chunk
        os.close(r)
        os.waitpid(pid, 0)
        steps: list[Step] = []
        for _, answer in _take_records(data):
            if isinstance(answer, str):
                raise RuntimeError(f"look-ahead failed in the fork: {answer}")
            steps += answer
        return steps


def _write_record(fd: int, record) -> None:
    """Send one answer of a fork: its pickle, after its length (four bytes, little-endian)."""
    _only_in_a_fork()
    data = pickle.dumps(record, protocol=pickle.HIGHEST_PROTOCOL)
    view = memoryview(struct.pack("<I", len(data)) + data)
    while view:
        view = view[os.write(fd, view):]


def _take_records(buffer: bytearray):
    """The whole records at the start of ``buffer`` (see :func:`_write_record`), removed from it as they are read."""
    while len(buffer) >= 4:
        (size,) = struct.unpack("<I", buffer[:4])
        if len(buffer) < 4 + size:
            return
        record = pickle.loads(bytes(buffer[4:4 + size]))
        del buffer[:4 + size]
        yield record


def attach(root: W.Widget, sliders: Sequence[W.Widget] | None = None, figures: Iterable = (),
           exclude: Iterable[W.Widget] = (), **kwargs) -> Lookahead:
    """Give an explorer speculative look-ahead; keep the returned widget on the explorer.

    Parameters
    ----------
    root : ipywidgets.Widget
        The explorer; every control found under it is watched (tables are valid only while they hold).
    sliders : sequence of widgets, optional
        The sliders that get tables; by default every slider under ``root`` but those in ``exclude``.
    figures : iterable of matplotlib.figure.Figure
        The explorer's ipympl figures, rendered to pictures for each step.
    exclude : iterable of widgets
        Controls that neither get tables nor are watched (a Play button's frame slider).
    """
    skip = {id(w) for w in exclude}
    controls = [w for w in _descendants(root) if isinstance(w, _WATCHED) and id(w) not in skip]
    if sliders is None:
        sliders = [w for w in controls if isinstance(w, _SLIDERS)]
    return Lookahead(root, controls, list(sliders), figures, **kwargs)


# -- helpers -------------------------------------------------------------------------------------------


def _descendants(w: W.Widget) -> list[W.Widget]:
    out, seen, todo = [], set(), [w]
    while todo:
        x = todo.pop(0)
        if id(x) in seen:
            continue
        seen.add(id(x))
        out.append(x)
        todo.extend(c for c in getattr(x, "children", ()) if isinstance(c, W.Widget))
    return out


def _same_others(s: tuple, t: tuple, i: int, derived=frozenset()) -> bool:
    """Whether two stamps agree on every control but the ``i``-th and the ``derived`` ones."""
    return len(s) == len(t) and all(_close(a, b) for j, (a, b) in enumerate(zip(s, t, strict=True))
                                    if j != i and j not in derived)


def _derived(i: int, stamp: tuple, steps: list[Step]) -> frozenset:
    """The controls other than slider ``i`` that its steps move: they follow it (a damping ratio slider
    computed from the mass), so a table of ``i`` does not depend on them."""
    return frozenset(j for s in steps if len(s.after) == len(stamp)
                     for j, (a, b) in enumerate(zip(s.after, stamp, strict=True)) if j != i and not _close(a, b))


def _key(c: W.Widget) -> str:
    """The synced trait that holds a control's value: a selection widget's browser side has only its index."""
    return "index" if isinstance(c, W.widgets.widget_selection._Selection) else "value"


def _hidden(root: W.Widget) -> set[int]:
    """The ids of the widgets under ``root`` that are not shown (a box with ``display: none`` above them)."""
    out: set[int] = set()
    todo = [(root, False)]
    while todo:
        x, gone = todo.pop()
        gone = gone or getattr(getattr(x, "layout", None), "display", None) == "none"
        if gone:
            out.add(id(x))
        todo.extend((c, gone) for c in getattr(x, "children", ()) if isinstance(c, W.Widget))
    return out


def _plain(v):
    return tuple(v) if isinstance(v, list) else v


def _close(a, b) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return abs(a - b) <= 1e-6 * max(1.0, abs(a), abs(b))
    return a == b


def _table_message(i: int, stamp: tuple, steps: list[Step]) -> tuple[dict, list[bytes]]:
    buffers: list[bytes] = []
    out = []
    for s in steps:
        updates = []
        for model_id, state, paths, bufs in s.updates:
            updates.append({"model": model_id, "state": state, "buffer_paths": paths,
                            "buffers": list(range(len(buffers), len(buffers) + len(bufs)))})
            buffers += [bytes(b) for b in bufs]
        frames = []
        for model_id, png in s.frames:
            frames.append({"model": model_id, "buffer": len(buffers)})
            buffers.append(png)
        out.append({"value": s.value, "updates": updates, "frames": frames, "after": list(s.after)})
    return {"kind": "table", "slider": i, "stamp": list(stamp), "steps": out}, buffers


def _figure_png(fig) -> bytes:
    """The figure's picture as the browser would show it: a full draw when nothing is cached, else
    the Blitter's cached background with its moving artists on top."""
    from PIL import Image

    blitter = getattr(fig, "_dyncourse_blitter", None)
    if blitter is not None:
        blitter.paint_buffer()
    else:
        fig.canvas.draw()
    buf = fig.canvas.buffer_rgba()
    h, w = buf.shape[:2]
    out = io.BytesIO()
    Image.frombuffer("RGBA", (w, h), bytes(buf), "raw", "RGBA", 0, 1).save(out, "png", compress_level=1)
    return out.getvalue()


_FORK = {"pid": None}  # set in a fork, at the fork: the helpers below refuse to run anywhere else


def _only_in_a_fork() -> None:
    if _FORK["pid"] != os.getpid():
        raise RuntimeError("look-ahead work runs only in a fork of the kernel, never in the kernel itself")


def _run_fork(la: Lookahead, chains, fd: int) -> None:
    """In the fork: record instead of sending, then one more fork per chain so each starts from now."""
    _only_in_a_fork()
    os.setpgid(0, 0)  # the kernel kills the whole group when it has moved on
    devnull = open(os.devnull, "w")
    sys.stdout = sys.stderr = devnull
    logging.disable(logging.CRITICAL)
    _mute_kernel()
    for i, _direction, values in chains:
        pid = os.fork()
        if pid == 0:
            _FORK["pid"] = os.getpid()
            try:
                try:
                    answer = _walk(la, i, values)
                except Exception as exc:  # reported, and the kernel goes on without this table
                    answer = f"{type(exc).__name__}: {exc}"
                _write_record(fd, (i, answer))
            finally:
                os._exit(0)
        os.waitpid(pid, 0)


_recorded: list = []


def _mute_kernel() -> None:
    """Nothing may reach the kernel's sockets from a fork: record widget messages, drop the rest."""
    _only_in_a_fork()
    import comm

    def record(widget, msg, buffers=None):
        if msg.get("method") == "update":
            _recorded.append((widget.model_id, msg["state"], msg.get("buffer_paths", []),
                              [bytes(b) for b in buffers or ()]))

    W.Widget._send = record

    class _Silent(comm.base_comm.BaseComm):
        def publish_msg(self, *args, **kwargs):
            pass

    comm.create_comm = lambda *a, **k: _Silent(*a, **k)
    try:
        from IPython import get_ipython

        ip = get_ipython()
        if ip is not None:
            ip.display_pub.publish = lambda *a, **k: None
    except Exception:  # no IPython: nothing to silence
        pass
    try:  # ipympl would make and send a picture for each blit; the fork makes its own instead
        from matplotlib.backends.backend_webagg_core import FigureManagerWebAgg

        FigureManagerWebAgg.refresh_all = lambda self: None
    except ImportError:
        pass
    asyncio.events._set_running_loop(None)  # Throttle and friends then run at once


def _walk(la: Lookahead, i: int, values: list) -> list[Step]:
    """The slider's steps to ``values`` in turn, led by a step back to where it is now.

    That first step lets the browser return to the present value from any of the others: it holds the
    present state of every widget the walk touches, and the present pictures.
    """
    _only_in_a_fork()
    slider = la.controls[i]
    # Not guessed: the figures' canvases (pictures instead) and the controls.  A control that follows
    # the slider is left to the kernel's answer: set in the browser, a slider view may round the value
    # to its step and send that back, which the kernel would take for a person's change.
    own = ({la.model_id} | {c.model_id for c in la.controls}
           | {fig.canvas.model_id for fig in la.figures})
    start = _plain(slider.value)
    widgets = [w for w in _descendants(la.root) if w.model_id not in own]
    present = {w.model_id: w for w in widgets}
    before = [_figure_png(fig) for fig in la.figures]  # what the browser shows now
    states = {w.model_id: W.widgets.widget._remove_buffers(w.get_state()) for w in widgets}
    stamp0 = la.stamp()
    steps, pictures = [], []
    for v in values:
        _recorded.clear()
        slider.value = v
        # Keyed by the value the browser will hold after the step, even if the view moves the slider
        # on (a derived slider that follows the others).
        steps.append(Step(_plain(v), [u for u in _recorded if u[0] not in own], [], la.stamp()))
        pictures.append([_figure_png(fig) for fig in la.figures])
    touched: dict[str, set] = {}
    for step in steps:
        for model_id, state, _paths, _buffers in step.updates:
            touched.setdefault(model_id, set()).update(state)
    back = []
    for model_id, keys in touched.items():
        if model_id not in present:
            continue
        state, paths, buffers = states[model_id]
        kept = [(p, b) for p, b in zip(paths, buffers, strict=True) if p and p[0] in keys]
        back.append((model_id, {k: state[k] for k in keys if k in state}, [p for p, _ in kept],
                     [bytes(b) for _, b in kept]))
    steps.insert(0, Step(start, back, [], stamp0))
    pictures.insert(0, before)
    # A figure that the whole walk leaves as it is gets no pictures (one scene's sliders, the other
    # scene's figures); one that changes anywhere gets one in every step, since the browser may jump.
    for f, fig in enumerate(la.figures):
        if any(p[f] != before[f] for p in pictures):
            for step, p in zip(steps, pictures, strict=True):
                step.frames.append((fig.canvas.model_id, p[f]))
    return steps

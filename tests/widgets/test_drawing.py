"""Tests of :mod:`dyncourse.widgets._drawing`: blitting an ipympl figure gives the pixels of a full redraw."""

from __future__ import annotations

import numpy as np

from dyncourse.widgets._drawing import Blitter, ipympl_figure


def _figure_with_a_line(x, y):
    fig = ipympl_figure((3.0, 2.5))
    ax = fig.add_subplot()
    ax.set(xlim=(-2, 2), ylim=(-2, 2), title="a title to copy back", xlabel="x")
    (line,) = ax.plot(x, y, color="C3", lw=2)  # kept inside the axes, clear of the spines and text
    return fig, line


def _pixels(fig):
    return np.asarray(fig.canvas.get_renderer().buffer_rgba()).copy()


def test_blitted_update_shows_the_same_pixels_as_a_full_redraw_of_the_new_state():
    t = np.linspace(0, 2 * np.pi, 50)
    fig, line = _figure_with_a_line(np.cos(t), np.sin(t))
    blit = Blitter(fig, [line])
    fig.canvas.draw()  # the browser's first request: full draw, background kept
    line.set_data(0.5 * np.cos(t), 1.2 * np.sin(t))
    blit.update()
    blitted = _pixels(fig)

    reference, _ = _figure_with_a_line(0.5 * np.cos(t), 1.2 * np.sin(t))  # drawn whole, nothing animated
    reference.canvas.draw()
    expected = _pixels(reference)
    assert blitted.shape == expected.shape
    assert np.array_equal(blitted, expected)
    # and the old ellipse is gone: the blit is not drawn over the previous frame
    old, _ = _figure_with_a_line(np.cos(t), np.sin(t))
    old.canvas.draw()
    assert not np.array_equal(blitted, _pixels(old))


def test_redraw_drops_the_background_until_the_next_full_draw():
    fig, line = _figure_with_a_line([0, 1], [0, 1])
    blit = Blitter(fig, [line])
    assert blit._background is None
    fig.canvas.draw()
    assert blit._background is not None
    blit.redraw()
    assert blit._background is None  # an update now asks for a full draw instead of pasting a stale copy

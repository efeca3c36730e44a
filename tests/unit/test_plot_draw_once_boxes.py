"""A legend's boxes measured once per draw (servoelastic.plot.draw_once, ``BOX_METHODS``),
and nothing drawn changes.

Independent model: matplotlib measuring every box each time it is asked. The pixels of
every figure of the bundled run are compared in ``test_plot_draw_once.py`` (the boxes are
kept there too); here: each box is measured once per draw on those figures (three to five
times without), a legend in ``mode="expand"`` draws the same pixels, a box's kept extent
follows its width and is a copy, a box of another class is left alone, and nothing stays
installed after the draw.
"""

from __future__ import annotations

from typing import Any

import matplotlib.offsetbox as moffsetbox
import numpy as np
import pytest
from matplotlib.figure import Figure

from plot_fixtures import build_figure, counting, drawn_as_run, example_figure_jobs
from servoelastic.plot.agg_text import CachedTextCanvas
from servoelastic.plot.draw_once import BOX_METHODS, repeated_work_once

MEASURED = (
    (moffsetbox.VPacker, "_get_bbox_and_child_offsets"),
    (moffsetbox.HPacker, "_get_bbox_and_child_offsets"),
    (moffsetbox.TextArea, "get_bbox"),
    (moffsetbox.DrawingArea, "get_bbox"),
)


def _boxes(figure: Any) -> list[Any]:
    out = []

    def walk(box: Any) -> None:
        if type(box).__name__ in BOX_METHODS:
            out.append(box)
            for child in box.get_children():
                walk(child)

    for ax in figure.axes:
        legend = ax.get_legend()
        if legend is not None:
            walk(legend._legend_box)
    return out


def _draw(figure: Any, once: bool) -> np.ndarray:
    return drawn_as_run(figure, once)[0]


def _per_box(monkeypatch: pytest.MonkeyPatch) -> dict[int, int]:
    """Count the real measurements of each box (by identity), still measuring."""
    seen: dict[int, int] = {}
    for owner, name in MEASURED:
        real = getattr(owner, name)

        def counted(self: Any, *args: Any, _real: Any = real, **kwargs: Any) -> Any:
            seen[id(self)] = seen.get(id(self), 0) + 1
            return _real(self, *args, **kwargs)

        monkeypatch.setattr(owner, name, counted)
    return seen


def test_each_box_of_the_run_figures_is_measured_once_a_draw(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    seen = _per_box(monkeypatch)
    before = once = boxes = 0
    for job in example_figure_jobs():
        figure = build_figure(job)
        seen.clear()
        _draw(figure, once=False)
        before += sum(seen.values())
        figure = build_figure(job)
        seen.clear()
        _draw(figure, once=True)
        found = _boxes(figure)
        if not found:  # a figure without a legend
            assert not seen, job.file
            continue
        # once each (an empty title's box is never asked), and only the legends' boxes
        assert seen and max(seen.values()) == 1, job.file
        assert set(seen) <= {id(b) for b in found}, job.file
        once += sum(seen.values())
        boxes += len(found)
        for box in found:  # nothing left behind
            assert not set(BOX_METHODS.values()) & set(vars(box)), job.file
    assert boxes > 100 and before >= 3 * once


def _expanded() -> Figure:
    figure = Figure(figsize=(4.0, 3.0))
    ax = figure.add_subplot()
    x = np.linspace(0.0, 10.0, 40)
    for k in range(5):
        ax.plot(x, np.sin(x + k), label=f"branch {k}")
    ax.legend(loc="upper left", mode="expand", ncols=3, title="branches")
    return figure


def test_an_expanded_legend_draws_the_same_pixels() -> None:
    np.testing.assert_array_equal(_draw(_expanded(), once=True), _draw(_expanded(), once=False))


def test_a_kept_extent_follows_the_width_and_is_a_copy() -> None:
    figure = _expanded()
    canvas = CachedTextCanvas(figure)
    canvas.draw()
    renderer = canvas.get_renderer()
    box = next(b for b in _boxes(figure) if isinstance(b, moffsetbox.HPacker))
    with repeated_work_once(figure):
        bbox, offsets = box._get_bbox_and_child_offsets(renderer)
        bbox.x0 = -1e6  # a caller changing its answer does not change the kept one
        offsets.clear()
        again, offsets_again = box._get_bbox_and_child_offsets(renderer)
        want, want_offsets = moffsetbox.HPacker._get_bbox_and_child_offsets(box, renderer)
        assert again.bounds == want.bounds and offsets_again == want_offsets
        box.set_width(again.width + 50.0)  # as a parent in mode="expand" does
        wider, _ = box._get_bbox_and_child_offsets(renderer)
        assert wider.bounds == moffsetbox.HPacker.get_bbox(box, renderer).bounds
        assert wider.width != again.width
    assert "_get_bbox_and_child_offsets" not in vars(box)


def test_a_box_of_another_class_is_measured_by_matplotlib(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    class Label(moffsetbox.TextArea):
        pass

    figure = _expanded()
    legend = figure.axes[0].get_legend()
    column = next(b for b in _boxes(figure) if isinstance(b, moffsetbox.VPacker))
    label = Label("extra")
    label.set_figure(figure)
    column._children.append(label)
    calls = counting(monkeypatch, Label, "get_bbox")
    canvas = CachedTextCanvas(figure)
    with repeated_work_once(figure):
        canvas.draw()
        assert "get_bbox" not in vars(label)
        drawn_calls = calls[0]
        renderer = canvas.get_renderer()
        label.get_bbox(renderer)
        label.get_bbox(renderer)
    assert drawn_calls >= 1 and calls[0] == drawn_calls + 2  # measured each time asked
    assert legend is figure.axes[0].get_legend()

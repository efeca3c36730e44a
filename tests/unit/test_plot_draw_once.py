"""Work matplotlib repeats within one draw, done once (servoelastic.plot.draw_once), and
nothing drawn changes.

Independent model: the same figure drawn by matplotlib repeating the work. Every figure of
the bundled example's run must come out pixel for pixel the same with the same tick labels
(exact: the same pixels are expected, so no tolerance), while each axis's ticks are
updated once per draw (three times without) and each ``loc="best"`` legend searches once
(twice without).
"""

from __future__ import annotations

from typing import Any

import matplotlib.axis as maxis
import matplotlib.legend as mlegend
import numpy as np
import pytest
from matplotlib.figure import Figure

from plot_fixtures import build_figure, counting, drawn_as_run, example_figure_jobs
from servoelastic.plot.agg_text import CachedTextCanvas
from servoelastic.plot.draw_once import AXIS_METHOD, LEGEND_METHOD, repeated_work_once
from servoelastic.plot.render import FigureJob


@pytest.fixture(scope="module")
def jobs() -> tuple[FigureJob, ...]:
    return example_figure_jobs()


def test_every_run_figure_draws_the_same_pixels_doing_the_work_once(
    jobs: tuple[FigureJob, ...], monkeypatch: pytest.MonkeyPatch
) -> None:
    updates = counting(monkeypatch, maxis.Axis, AXIS_METHOD)
    searches = counting(monkeypatch, mlegend.Legend, LEGEND_METHOD)
    totals = {"axes": 0, "best": 0, "updates": 0, "updates_once": 0, "searches_once": 0}
    for job in jobs:
        figure = build_figure(job)
        updates[0] = searches[0] = 0
        pixels, labels = drawn_as_run(figure, once=False)
        totals["updates"] += updates[0]
        totals["best"] += searches[0]
        figure = build_figure(job)
        updates[0] = searches[0] = 0
        once, once_labels = drawn_as_run(figure, once=True)
        np.testing.assert_array_equal(once, pixels, err_msg=job.file)
        assert once_labels == labels, job.file
        axes = len(figure.axes)
        # the label pass above calls _update_ticks once more per axis, outside the draw
        assert updates[0] == 2 * (2 * axes), job.file
        totals["axes"] += axes
        totals["updates_once"] += updates[0] - 2 * axes
        totals["searches_once"] += searches[0]
        # nothing left behind on the axes and legends
        for ax in figure.axes:
            assert AXIS_METHOD not in vars(ax.xaxis) and AXIS_METHOD not in vars(ax.yaxis)
            legend = ax.get_legend()
            assert legend is None or LEGEND_METHOD not in vars(legend)
    # matplotlib updates each axis's ticks three times a draw and searches twice per legend
    assert totals["updates"] - 2 * totals["axes"] == 3 * 2 * totals["axes"]
    assert totals["updates_once"] == 2 * totals["axes"]
    assert totals["best"] > 0 and totals["searches_once"] * 2 == totals["best"]


def _legend_figure(limits: tuple[float, float]) -> Figure:
    figure = Figure(figsize=(4.0, 3.0))
    ax = figure.add_subplot()
    x = np.linspace(0.0, 10.0, 50)
    ax.plot(x, np.sin(x), label="sin")
    ax.plot(x, 0.1 * x, label="line")
    ax.legend(loc="best")
    ax.set_xlim(*limits)
    return figure


def test_a_change_between_draws_is_seen() -> None:
    """The answers live for one draw: limits changed before the next draw give that
    draw's ticks (matplotlib's own), not the first draw's."""
    figure = _legend_figure((0.0, 10.0))
    canvas = CachedTextCanvas(figure)
    with repeated_work_once(figure):
        canvas.draw()
    first = [t.get_text() for t in figure.axes[0].get_xticklabels()]
    figure.axes[0].set_xlim(0.0, 3.0)
    with repeated_work_once(figure):
        canvas.draw()
    again = np.asarray(canvas.buffer_rgba()).copy()
    second = [t.get_text() for t in figure.axes[0].get_xticklabels()]
    assert first != second
    reference = _legend_figure((0.0, 3.0))
    reference_canvas = CachedTextCanvas(reference)
    reference_canvas.draw()
    np.testing.assert_array_equal(again, np.asarray(reference_canvas.buffer_rgba()))


def test_nested_use_leaves_the_outer_in_place() -> None:
    figure = _legend_figure((0.0, 10.0))
    axis = figure.axes[0].xaxis
    with repeated_work_once(figure):
        outer = vars(axis)[AXIS_METHOD]
        with repeated_work_once(figure):
            assert vars(axis)[AXIS_METHOD] is outer
        assert vars(axis)[AXIS_METHOD] is outer
    assert AXIS_METHOD not in vars(axis)


def test_calls_of_another_form_go_to_matplotlib(monkeypatch: pytest.MonkeyPatch) -> None:
    """A call with more arguments or keywords than matplotlib 3.11 makes is not kept:
    each goes to matplotlib's method."""
    figure = _legend_figure((0.0, 10.0))
    canvas = CachedTextCanvas(figure)
    canvas.draw()
    legend = figure.axes[0].get_legend()
    renderer = canvas.get_renderer()
    seen: list[tuple[Any, ...]] = []
    monkeypatch.setattr(
        mlegend.Legend, LEGEND_METHOD, lambda self, *args, **kw: seen.append(args) or (1.0, 2.0)
    )
    with repeated_work_once(figure):
        for _ in range(2):
            legend._find_best_position(10.0, 5.0, renderer)
            legend._find_best_position(10.0, 5.0, renderer, None)
            legend._find_best_position(10.0, 5.0, renderer=renderer)
    assert len(seen) == 1 + 2 + 2


def test_inside_one_block_each_input_of_the_key_is_followed() -> None:
    """Within one block, a change of the view, of the axes' size in pixels or of a ticker
    gives matplotlib's own ticks for the new state, and a legend of another size (or
    anchored elsewhere) gets matplotlib's own place for it: the kept answers are keyed by
    every one of those inputs."""
    from matplotlib.ticker import FixedLocator

    figure = _legend_figure((0.0, 10.0))
    canvas = CachedTextCanvas(figure)
    canvas.draw()
    ax = figure.axes[0]
    axis = ax.xaxis
    renderer = canvas.get_renderer()
    legend = ax.get_legend()

    def locations() -> list[float]:
        return [float(t.get_loc()) for t in axis._update_ticks()]

    def matplotlib_locations() -> list[float]:
        return [float(t.get_loc()) for t in maxis.Axis._update_ticks(axis)]

    with repeated_work_once(figure):
        before = locations()
        figure.set_size_inches(1.2, 3.0)  # the axes' size: fewer ticks fit
        assert locations() == matplotlib_locations() == [0.0, 5.0, 10.0] != before
        ax.set_xlim(0.0, 3.0)  # the view
        assert locations() == matplotlib_locations() == [0.0, 2.0]
        axis.set_major_locator(FixedLocator([0.5, 1.5]))  # the ticker
        assert locations() == [0.5, 1.5]
        small = legend._find_best_position(10.0, 5.0, renderer)
        assert small == mlegend.Legend._find_best_position(legend, 10.0, 5.0, renderer)
        big = legend._find_best_position(400.0, 200.0, renderer)
        assert big == mlegend.Legend._find_best_position(legend, 400.0, 200.0, renderer)
        assert big != small
        legend.set_bbox_to_anchor((0.0, 0.0, 0.5, 0.5))  # the box it is placed in
        anchored = legend._find_best_position(10.0, 5.0, renderer)
        assert anchored == mlegend.Legend._find_best_position(legend, 10.0, 5.0, renderer)
        assert anchored != small

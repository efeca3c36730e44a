"""Ticks after an axis's first are copies of it (servoelastic.plot.ticks.copied_ticks),
and nothing drawn changes.

Independent model: the same figure drawn by matplotlib making every tick itself
(``Axis._get_tick`` and ``Axis._copy_tick_props``). Every figure of the bundled example's
run, and a figure with the tick settings the run's figures do not use (tick parameters,
label rotation, log axes with minor ticks, a twin axis, one label recoloured before the
others are made), must come out pixel for pixel the same, with the same tick labels.
Exact comparison: the same pixels are expected, so no tolerance is needed.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import matplotlib.axis as maxis
import numpy as np
import pytest
from matplotlib.figure import Figure

from plot_fixtures import build_figure, counting, drawn, example_figure_jobs
from servoelastic.plot.render import FigureJob
from servoelastic.plot.ticks import TICK_PARTS, copied_ticks, ticks_in_view


def _drawn(figure: Any) -> tuple[np.ndarray, list[list[str]]]:
    """Pixels and the drawn ticks' labels per axis."""
    return drawn(figure)


@pytest.fixture(scope="module")
def jobs() -> tuple[FigureJob, ...]:
    return example_figure_jobs()


def test_every_run_figure_draws_the_same_pixels_with_copied_ticks(
    jobs: tuple[FigureJob, ...], monkeypatch: pytest.MonkeyPatch
) -> None:
    """Each of the run's figures: the same pixels and drawn tick labels; with the copies,
    matplotlib makes only each axis's first major and minor tick and copies no tick's
    properties (the copies already carry them)."""
    made = counting(monkeypatch, maxis.Tick, "__init__")
    copied_props = counting(monkeypatch, maxis.Axis, "_copy_tick_props")
    made_by_matplotlib = made_with_copies = 0
    for job in jobs:
        figure = build_figure(job)
        ticks_in_view(figure)
        made[0] = 0
        pixels, labels = _drawn(figure)
        made_by_matplotlib += made[0]
        figure = build_figure(job)
        ticks_in_view(figure)
        made[0] = copied_props[0] = 0  # the first ticks were made with the axes
        copied_ticks(figure)
        copies, copies_labels = _drawn(figure)
        np.testing.assert_array_equal(copies, pixels, err_msg=job.file)
        assert copies_labels == labels, job.file
        assert copied_props[0] == 0, job.file
        made_with_copies += made[0]
    assert made_by_matplotlib > 100  # the run's figures do make many ticks
    assert made_with_copies == 0


def _busy_figure() -> Figure:
    """Tick settings the run's figures do not use, on linear, log and twin axes."""
    figure = Figure(figsize=(6.0, 4.0))
    left, right = figure.subplots(1, 2)
    x = np.logspace(-1, 3, 50)
    left.loglog(x, 1.0 / (1.0 + x), label="a")
    left.grid(True, which="both", lw=0.3)
    left.tick_params(axis="x", labelsize=6, direction="in", labelrotation=30, colors="tab:red")
    left.tick_params(axis="y", which="minor", length=5, width=1.5)
    left.xaxis.get_major_ticks()[0].label1.set_fontweight("bold")  # copied on by matplotlib
    right.plot(x[:20], np.sin(x[:20]), "o-", label="b")
    right.set_title("twin")
    twin = right.twinx()
    twin.plot(x[:20], np.cos(x[:20]), color="tab:green")
    twin.tick_params(axis="y", labelcolor="tab:green", pad=8)
    right.legend()
    return figure


def test_tick_settings_carry_over_to_the_copies() -> None:
    """Tick parameters, a rotated and recoloured label, log minor ticks and a twin axis:
    the same pixels and labels as matplotlib's own ticks."""
    pixels, labels = _drawn(_busy_figure())
    figure = _busy_figure()
    copied_ticks(figure)
    copies, copies_labels = _drawn(figure)
    assert copies_labels == labels
    np.testing.assert_array_equal(copies, pixels)


def _drawn_ticks(change: Callable[[Figure], None]) -> list[Any]:
    figure = Figure()
    ax = figure.add_subplot()
    ax.plot([0.0, 10.0], [0.0, 1.0])
    change(figure)
    _drawn(figure)
    return list(ax.xaxis.majorTicks)


def test_the_copies_are_objects_of_their_own() -> None:
    """A copy's artists are its own, and so are the two things setters change in place:
    a label's font properties (a size set on one label leaves the others) and its
    callback registry (a callback added to one label is not called by another)."""
    ticks = _drawn_ticks(copied_ticks)
    assert len(ticks) > 3
    first, second, third = ticks[:3]
    for part in TICK_PARTS:
        assert len({id(getattr(t, part)) for t in ticks}) == len(ticks), part
    assert second.label1.get_fontsize() == third.label1.get_fontsize()
    second.label1.set_fontsize(23.0)
    assert third.label1.get_fontsize() != 23.0
    assert first.label1.get_fontsize() != 23.0
    called: list[Any] = []
    second.label1.add_callback(called.append)
    third.label1.pchanged()
    first.label1.pchanged()
    assert called == []
    second.label1.pchanged()
    assert called == [second.label1]
    # the positions drawn are each tick's own
    locations = [t.get_loc() for t in ticks]
    assert len(set(locations)) == len(ticks)
    assert [t.tick1line.get_xdata()[0] for t in ticks] == locations


def test_copied_ticks_twice_changes_nothing_more() -> None:
    """A second call leaves the axes' methods as the first set them."""
    figure = Figure()
    ax = figure.add_subplot()
    copied_ticks(figure)
    methods = (ax.xaxis._get_tick, ax.yaxis._copy_tick_props)
    copied_ticks(figure)
    assert (ax.xaxis._get_tick, ax.yaxis._copy_tick_props) == methods


def test_a_tick_of_another_make_is_made_by_matplotlib(monkeypatch: pytest.MonkeyPatch) -> None:
    """Where the first tick lacks one of the parts a copy is made of (another matplotlib's
    ticks), every tick is made by matplotlib, and the figure draws as matplotlib's."""
    import servoelastic.plot.ticks as ticks_module

    pixels, labels = _drawn(_busy_figure())
    monkeypatch.setattr(ticks_module, "TICK_PARTS", (*TICK_PARTS, "part_of_another_make"))
    made = counting(monkeypatch, maxis.Tick, "__init__")
    figure = _busy_figure()
    made[0] = 0
    copied_ticks(figure)
    copies, copies_labels = _drawn(figure)
    assert made[0] > 10
    assert copies_labels == labels
    np.testing.assert_array_equal(copies, pixels)

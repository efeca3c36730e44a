"""Ticks outside the view are not made (servoelastic.plot.ticks.ticks_in_view), and
nothing drawn changes.

Independent model: the same figure drawn by matplotlib with its own locators. Every figure
of the bundled example's run must come out pixel for pixel the same (matplotlib draws only
the ticks inside the view, so dropping the others earlier changes no pixel), with the same
tick labels inside the view, and with fewer tick objects made. Exact comparison: no
tolerance is needed where the same pixels are expected.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from matplotlib import rc_context
from matplotlib.figure import Figure
from matplotlib.ticker import FixedLocator, LogLocator, MaxNLocator, NullLocator

from plot_fixtures import build_figure, example_figure_jobs
from servoelastic.plot.agg_text import CachedTextCanvas
from servoelastic.plot.render import DPI, FigureJob
from servoelastic.plot.ticks import InViewLocator, ticks_in_view


def _drawn(figure: Any) -> tuple[np.ndarray, list[list[str]], int]:
    """Pixels, the drawn ticks' labels per axis, and the tick objects made."""
    figure.set_dpi(DPI)
    canvas = CachedTextCanvas(figure)
    canvas.draw()
    labels, made = [], 0
    for ax in figure.axes:
        for axis in (ax.xaxis, ax.yaxis):
            labels.append([t.label1.get_text() for t in axis._update_ticks()])
            made += len(axis.majorTicks) + len(axis.minorTicks)
    return np.asarray(canvas.buffer_rgba()).copy(), labels, made


@pytest.fixture(scope="module")
def jobs() -> tuple[FigureJob, ...]:
    return example_figure_jobs()


def test_every_run_figure_draws_the_same_pixels_with_fewer_ticks(
    jobs: tuple[FigureJob, ...],
) -> None:
    """Each of the run's figures: the same PNG pixels and drawn tick labels, and over all
    figures fewer tick objects (matplotlib's locators give one beyond each end)."""
    made_before = made_after = 0
    for job in jobs:
        pixels, labels, before = _drawn(build_figure(job, run_rc=False))
        figure = build_figure(job, run_rc=False)
        ticks_in_view(figure)
        trimmed, trimmed_labels, after = _drawn(figure)
        np.testing.assert_array_equal(trimmed, pixels, err_msg=job.file)
        assert trimmed_labels == labels, job.file
        assert after <= before, job.file
        made_before, made_after = made_before + before, made_after + after
    assert made_after < 0.85 * made_before


def test_the_locator_keeps_the_ticks_inside_the_view_only() -> None:
    """Linear and log axes: the ticks kept are the wrapped locator's inside the view
    (ends included), and the wrapped locator's other answers are passed through."""
    figure = Figure()
    ax = figure.add_subplot()
    ax.set_xlim(0.0, 7.0)
    ax.set_yscale("log")
    ax.set_ylim(0.5, 200.0)
    base = MaxNLocator(nbins=5)
    ax.xaxis.set_major_locator(base)
    ticks_in_view(figure)
    locator = ax.xaxis.get_major_locator()
    assert isinstance(locator, InViewLocator) and locator.base is base
    full = base()
    assert full[0] < 0.0 or full[-1] > 7.0  # the base locator does go beyond the view
    assert list(locator()) == [x for x in full if 0.0 <= x <= 7.0]
    assert locator().min() == 0.0  # the end of the view is kept
    with rc_context({"axes.autolimit_mode": "round_numbers"}):  # limits on whole ticks
        limits = tuple(float(v) for v in locator.view_limits(0.3, 6.7))
        assert limits == tuple(float(v) for v in base.view_limits(0.3, 6.7)) != (0.3, 6.7)
    assert locator.nonsingular(1.0, 1.0) == base.nonsingular(1.0, 1.0)
    np.testing.assert_array_equal(locator.tick_values(0.0, 20.0), base.tick_values(0.0, 20.0))
    log = ax.yaxis.get_major_locator()
    assert isinstance(log, InViewLocator) and isinstance(log.base, LogLocator)
    assert list(log()) == [1.0, 10.0, 100.0]


def test_wrapping_is_once_per_shared_axis_and_leaves_null_locators() -> None:
    """Axes sharing an axis share its locator: wrapped once. A NullLocator (no minor
    ticks on a linear axis) and a fixed locator keep their meaning."""
    figure = Figure()
    top = figure.add_subplot(211)
    bottom = figure.add_subplot(212, sharex=top)
    bottom.set_yticks([-1.0, 0.0, 1.0, 2.0])
    bottom.set_ylim(-0.5, 1.5)
    ticks_in_view(figure)
    ticks_in_view(figure)
    wrapped = top.xaxis.get_major_locator()
    assert isinstance(wrapped, InViewLocator)
    assert not isinstance(wrapped.base, InViewLocator)
    assert bottom.xaxis.get_major_locator() is wrapped
    assert isinstance(top.xaxis.get_minor_locator(), NullLocator)
    fixed = bottom.yaxis.get_major_locator()
    assert isinstance(fixed.base, FixedLocator)
    assert list(fixed()) == [0.0, 1.0]

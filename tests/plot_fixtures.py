"""Shared by the figure tests: the bundled example's figure jobs (its pipeline run once per
test process), a job's figure built as ``plot.render.render`` builds it, its pixels and
drawn tick labels, and a call counter."""

from __future__ import annotations

import functools
import importlib
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from matplotlib import rc_context

from servoelastic.plot.agg_text import CachedTextCanvas
from servoelastic.plot.render import DPI, RC_PARAMS, FigureJob


@functools.cache
def example_figure_jobs() -> tuple[FigureJob, ...]:
    """The figure jobs of ``servoelastic run`` on the bundled example (computed once; the
    jobs are frozen and their arguments are only read)."""
    from servoelastic.case.load import load_case
    from servoelastic.job.pipeline import run_pipeline
    from servoelastic.report.output import figure_jobs

    return tuple(figure_jobs(run_pipeline(load_case(None, []))))


def build_figure(job: FigureJob, *, run_rc: bool = True) -> Any:
    """``job``'s figure, built under the rcParams ``plot.render.render`` builds it with
    (``run_rc``), or under the defaults."""
    module, name = job.builder.split(":")
    builder = getattr(importlib.import_module(module), name)
    if not run_rc:
        return builder(*job.args, **dict(job.kwargs))
    with rc_context(dict(RC_PARAMS)):  # type: ignore[arg-type]  # keys: rcParams names
        return builder(*job.args, **dict(job.kwargs))


def drawn(
    figure: Any, draw: Callable[[CachedTextCanvas], None] | None = None
) -> tuple[np.ndarray, list[list[str]]]:
    """The pixels of ``figure`` drawn at the run's DPI on the run's canvas (by ``draw(canvas)``
    when given, else ``canvas.draw()``) and the drawn ticks' labels per axis."""
    figure.set_dpi(DPI)
    canvas = CachedTextCanvas(figure)
    if draw is None:
        canvas.draw()
    else:
        draw(canvas)
    labels = [
        [t.label1.get_text() for t in axis._update_ticks()]
        for ax in figure.axes
        for axis in (ax.xaxis, ax.yaxis)
    ]
    return np.asarray(canvas.buffer_rgba()).copy(), labels


def drawn_as_run(figure: Any, once: bool) -> tuple[np.ndarray, list[list[str]]]:
    """:func:`drawn` as ``plot.render.save`` draws (ticks in view, later ticks copied),
    inside ``plot.draw_once.repeated_work_once`` when ``once``, else as matplotlib does."""
    from servoelastic.plot.draw_once import repeated_work_once
    from servoelastic.plot.ticks import copied_ticks, ticks_in_view

    def draw(canvas: CachedTextCanvas) -> None:
        ticks_in_view(figure)
        copied_ticks(figure)
        if once:
            with repeated_work_once(figure):
                canvas.draw()
        else:
            canvas.draw()

    return drawn(figure, draw)


def counting(monkeypatch: pytest.MonkeyPatch, owner: Any, name: str) -> list[int]:
    """Count the calls of ``owner.name`` (still calling it): the count is the list's item."""
    calls = [0]
    real = getattr(owner, name)

    def counted(*args: Any, **kwargs: Any) -> Any:
        calls[0] += 1
        return real(*args, **kwargs)

    monkeypatch.setattr(owner, name, counted)
    return calls

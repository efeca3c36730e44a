"""Tick formatters and locators shared by the figures (imports matplotlib: import this
module lazily)."""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.ticker import Locator, LogFormatter, NullLocator

#: Relative slack of "inside the view" (of the view's span, in the axis's scale): the
#: tolerance matplotlib's ``Axis._update_ticks`` gives the ticks it draws.
VIEW_RTOL = 1e-10


class PlainLogFormatter(LogFormatter):
    """Log-axis tick labels as plain numbers (``0.5``, ``10``, ``200``), not ``10^n``.

    Which ticks get a label is matplotlib's own choice (:class:`~matplotlib.ticker.LogFormatter`:
    the decades, and the minor ticks too on a short axis); only the text differs. The
    default ``LogFormatterSciNotation`` writes mathtext, whose parser costs more the first
    time than all the other text of a figure (``benchmarks/bench_figures.py``).
    """

    def __call__(self, x: float, pos: int | None = None) -> str:
        return f"{x:g}" if super().__call__(x, pos) else ""


class InViewLocator(Locator):
    """Another locator's ticks less those outside the axis's view.

    matplotlib's automatic locators return a tick beyond each end of the view, and the
    axis makes a tick object (two lines, a grid line, two labels) for each before it
    drops them from the drawing (``Axis._update_ticks``, with the tolerance
    :data:`VIEW_RTOL`). This locator drops them first, so those objects are not made; the
    ticks drawn are the same. Everything else (autoscaling, ``nonsingular``) is the
    wrapped locator's.

    Parameters
    ----------
    base : Locator
        The locator whose ticks are filtered.
    """

    def __init__(self, base: Locator) -> None:
        self.base = base

    def set_axis(self, axis: Any) -> None:
        """Attach this locator and the wrapped one to ``axis``."""
        super().set_axis(axis)
        self.base.set_axis(axis)

    def __call__(self) -> Any:
        """The wrapped locator's ticks inside the view (data units)."""
        return self.inside(self.base())

    def inside(self, locs: Any) -> Any:
        """``locs`` (data units) less those outside the view, tested in the axis's scale
        (pixels are linear in it: log for a log axis) as ``Axis._update_ticks`` tests."""
        locs = np.asarray(locs)
        axis: Any = self.axis  # an Axis (set_axis), whose scale has a transform
        if axis is None or locs.size == 0:
            return locs
        transform = axis.get_transform()
        low, high = transform.transform(np.sort(np.asarray(axis.get_view_interval(), float)))
        with np.errstate(invalid="ignore", divide="ignore"):
            scaled = transform.transform(locs.astype(float))
        slack = (high - low) * VIEW_RTOL
        # not a finite number in the axis's scale (log of 0): left for the axis to judge
        keep = ~np.isfinite(scaled) | ((scaled >= low - slack) & (scaled <= high + slack))
        return locs[keep]

    def tick_values(self, vmin: float, vmax: float) -> Any:
        """The wrapped locator's ticks for ``vmin``..``vmax`` (not filtered: no view)."""
        return self.base.tick_values(vmin, vmax)

    def nonsingular(self, v0: float, v1: float) -> tuple[float, float]:
        """The wrapped locator's expansion of a degenerate range."""
        return self.base.nonsingular(v0, v1)

    def view_limits(self, vmin: float, vmax: float) -> tuple[float, float]:
        """The wrapped locator's view limits (autoscaling)."""
        return self.base.view_limits(vmin, vmax)


def ticks_in_view(figure: Any) -> None:
    """Wrap every axis's major and minor locators of ``figure`` in :class:`InViewLocator`
    (once: axes sharing an axis share its locators; a ``NullLocator`` has no ticks)."""
    for axes in figure.axes:
        for axis in (axes.xaxis, axes.yaxis):
            for ticker in (axis.major, axis.minor):
                locator = ticker.locator
                if isinstance(locator, InViewLocator | NullLocator):
                    continue
                wrapped = InViewLocator(locator)
                ticker.locator = wrapped
                wrapped.set_axis(axis)
            axis.stale = True


__all__ = ["VIEW_RTOL", "InViewLocator", "PlainLogFormatter", "ticks_in_view"]

"""Tick formatters and locators shared by the figures (imports matplotlib: import this
module lazily)."""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib import cbook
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


#: The artists a matplotlib tick is made of (``Tick.get_children``).
TICK_PARTS = ("gridline", "tick1line", "tick2line", "label1", "label2")


def _copy_artist(artist: Any) -> Any:
    """A shallow copy of ``artist`` with its own callback registry (and its own font
    properties, which ``Text.set_fontsize`` and the like change in place)."""
    copy = object.__new__(type(artist))
    copy.__dict__.update(artist.__dict__)
    copy._callbacks = cbook.CallbackRegistry(signals=["pchanged"])
    if "_fontproperties" in copy.__dict__:
        copy._fontproperties = copy._fontproperties.copy()
    return copy


def copy_tick(tick: Any) -> Any:
    """A new tick made of shallow copies of ``tick``'s artists.

    What matplotlib itself does for every tick after an axis's first
    (``Axis.get_major_ticks``) is to make a tick from the axis's tick parameters and then
    copy the first tick's properties onto it (``Axis._copy_tick_props``: each artist's
    ``update_from``, a deep copy of each line's marker among them). The result is the
    first tick's state with another position, which the axis sets before it draws
    (``Axis._update_ticks``: ``update_position`` and the label texts). Copying the state
    directly gives that tick for a few percent of the cost (``benchmarks/bench_figures.py``
    prints both); every value a setter replaces
    (data, transforms, markers, texts) is shared until it is replaced, as matplotlib's
    own copy shares transforms, and the two objects a setter changes in place (the
    callback registry, the font properties) are the copy's own.
    """
    copy = _copy_artist(tick)
    for name in TICK_PARTS:
        setattr(copy, name, _copy_artist(getattr(tick, name)))
    copy._copied_from = tick
    return copy


def _copyable(axis: Any) -> bool:
    """Whether ``axis`` makes its ticks the way :func:`copied_ticks` replaces: a tick
    class and matplotlib's two methods, not already replaced (a tick not made of
    :data:`TICK_PARTS` is made by matplotlib: ``copied_ticks``)."""
    kind = type(axis)
    return (
        getattr(kind, "_tick_class", None) is not None
        and callable(getattr(kind, "_get_tick", None))
        and callable(getattr(kind, "_copy_tick_props", None))
        and "_get_tick" not in vars(axis)
    )


def copied_ticks(figure: Any) -> None:
    """Have every axis of ``figure`` make its ticks after the first as copies of its
    first (:func:`copy_tick`); the first major and minor tick are made by matplotlib.

    A tick made by ``Axis._get_tick`` costs about 1 ms (five artists, each set up from
    the rcParams, two marker styles deep-copied by ``_copy_tick_props``); a run's
    figures make about 350 of them (``benchmarks/bench_figures.py``). Only this
    figure's axes are changed (instance attributes), and an axis of another kind
    (:func:`_copyable`) is left as it is.
    """
    for axes in figure.axes:
        for axis in (axes.xaxis, axes.yaxis):
            if not _copyable(axis):
                continue
            kind = type(axis)

            def get_tick(major: bool, axis: Any = axis, kind: Any = kind) -> Any:
                ticks = vars(axis).get("majorTicks" if major else "minorTicks")
                # the first (matplotlib's lazy list is empty while it makes it), or a tick
                # of another make: matplotlib's
                if not ticks or not all(part in vars(ticks[0]) for part in TICK_PARTS):
                    return kind._get_tick(axis, major)
                return copy_tick(ticks[0])

            def copy_props(source: Any, tick: Any, axis: Any = axis, kind: Any = kind) -> None:
                if getattr(tick, "_copied_from", None) is not source:
                    kind._copy_tick_props(axis, source, tick)

            axis._get_tick = get_tick
            axis._copy_tick_props = copy_props


__all__ = [
    "TICK_PARTS",
    "VIEW_RTOL",
    "InViewLocator",
    "PlainLogFormatter",
    "copied_ticks",
    "copy_tick",
    "ticks_in_view",
]

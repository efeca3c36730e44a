"""Work matplotlib repeats within one draw of a figure, done once (imports matplotlib:
import this module lazily).

While a figure is drawn, matplotlib 3.11 updates each axis's ticks (locate, format, set
each tick's position and label) three times: for the axis's own drawing, again to place
the axis label clear of the tick labels (``Axis._get_tick_boxes_siblings``), and again
for the spines' extents. A legend at ``loc="best"`` searches for its place twice: for its
frame's extent, then for its contents. Nothing they depend on changes in between (the
view limits, the axes' size in pixels, the locators and formatters, the legend's size and
the data it avoids), so :func:`repeated_work_once` has each answer computed once per draw
and given again; the pixels are matplotlib's (``tests/unit/test_plot_draw_once.py``).
``benchmarks/bench_figures.py`` prints what that saves.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

#: The per-instance methods :func:`repeated_work_once` installs, by the kind of object.
AXIS_METHOD = "_update_ticks"
LEGEND_METHOD = "_find_best_position"


def _axis_key(axis: Any, *more: Any) -> tuple[Any, ...] | None:
    """What an axis's ticks depend on within a draw: its view interval, its scale, its
    axes' extent in pixels (the automatic locators' tick count) and its tickers; ``None``
    (not kept) for a call with arguments (matplotlib 3.11's has none)."""
    if more:
        return None
    return (
        tuple(float(v) for v in axis.get_view_interval()),
        axis.get_scale(),
        tuple(axis.axes.bbox.bounds),
        id(axis.major.locator),
        id(axis.major.formatter),
        id(axis.minor.locator),
        id(axis.minor.formatter),
    )


def _once_per_key(obj: Any, name: str, key: Callable[..., Any]) -> None:
    """Install on ``obj`` a ``name`` that calls the class's ``name`` once per value of
    ``key(obj, *args)`` and answers the same afterwards (a copy of a list answer); a
    call with keywords, or whose key is ``None``, goes to the class's ``name`` as it is."""
    real = getattr(type(obj), name)
    answers: dict[Any, Any] = {}

    def once(*args: Any, **kwargs: Any) -> Any:
        k = None if kwargs else key(obj, *args)
        if k is None:
            return real(obj, *args, **kwargs)
        if k not in answers:
            answers[k] = real(obj, *args)
        answer = answers[k]
        return list(answer) if isinstance(answer, list) else answer

    setattr(obj, name, once)


def _legend_key(
    legend: Any, width: float, height: float, renderer: Any, *more: Any
) -> tuple[Any, ...] | None:
    """What a legend's best place depends on within a draw: its size (pixels), the
    renderer, and the box it is placed in; ``None`` (not kept) for a call with more
    arguments than matplotlib 3.11's three."""
    if more:
        return None
    return (float(width), float(height), id(renderer), tuple(legend.get_bbox_to_anchor().bounds))


def _targets(figure: Any) -> Iterator[tuple[Any, str, Callable[..., Any]]]:
    """Each axis and axes legend of ``figure`` with its method and that method's key."""
    for axes in figure.axes:
        for axis in (axes.xaxis, axes.yaxis):
            if callable(getattr(type(axis), AXIS_METHOD, None)):
                yield axis, AXIS_METHOD, _axis_key
        legend = axes.get_legend()
        if legend is not None and callable(getattr(type(legend), LEGEND_METHOD, None)):
            yield legend, LEGEND_METHOD, _legend_key


@contextmanager
def repeated_work_once(figure: Any) -> Iterator[None]:
    """While the block runs (one draw of ``figure``), each axis's tick update and each
    axes legend's ``loc="best"`` search is computed once per value of what it depends on
    (see the module's docstring); afterwards the axes and legends are as before."""
    installed = []
    for obj, name, key in _targets(figure):
        if name in vars(obj):  # already installed (a nested call): leave it
            continue
        _once_per_key(obj, name, key)
        installed.append((obj, name))
    try:
        yield
    finally:
        for obj, name in installed:
            delattr(obj, name)


__all__ = ["AXIS_METHOD", "LEGEND_METHOD", "repeated_work_once"]

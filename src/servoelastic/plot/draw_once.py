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

A legend's contents are boxes in boxes (a column of rows, each a handle and a label), and
each box's extent is computed from its children's whenever it is asked for: for the
legend's frame, again for its place, again as each box draws and places its children, so
a label's extent is measured about five times a draw. Within a draw nothing they depend
on changes but a box's width (set by its parent in ``mode="expand"``), so each packer's
extent and offsets, and each label's and handle area's extent, are computed once per
renderer, resolution and size (:data:`BOX_METHODS`).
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
        return _copied(answers[k])

    setattr(obj, name, once)


def _copied(answer: Any) -> Any:
    """A kept answer as given again: a list copied, a bounding box frozen (a copy), a
    box's ``(bbox, offsets)`` both; anything else as it is."""
    if isinstance(answer, list):
        return list(answer)
    if isinstance(answer, tuple):
        return tuple(_copied(part) for part in answer)
    frozen = getattr(answer, "frozen", None)
    return frozen() if callable(frozen) else answer


def _legend_key(
    legend: Any, width: float, height: float, renderer: Any, *more: Any
) -> tuple[Any, ...] | None:
    """What a legend's best place depends on within a draw: its size (pixels), the
    renderer, and the box it is placed in; ``None`` (not kept) for a call with more
    arguments than matplotlib 3.11's three."""
    if more:
        return None
    return (float(width), float(height), id(renderer), tuple(legend.get_bbox_to_anchor().bounds))


def _box_key(box: Any, renderer: Any, *more: Any) -> tuple[Any, ...] | None:
    """What a legend box's extent depends on within a draw: the renderer, its resolution
    and the box's own size (``None`` for other sizes, and for a call with more arguments
    than matplotlib 3.11's renderer)."""
    if more:
        return None
    size = tuple(getattr(box, name, None) for name in ("width", "height", "xdescent", "ydescent"))
    return (id(renderer), float(renderer.points_to_pixels(1.0)), size)


def _boxes(box: Any) -> Iterator[tuple[Any, str]]:
    """The boxes of a legend's tree whose extent :data:`BOX_METHODS` keeps, with the
    method; a box of another kind is left as it is, and so are its children."""
    import matplotlib.offsetbox as moffsetbox

    name = BOX_METHODS.get(type(box).__name__)
    if name is None or getattr(moffsetbox, type(box).__name__, None) is not type(box):
        return
    yield box, name
    for child in box.get_children():
        yield from _boxes(child)


#: The offset boxes of a legend whose extent is kept within a draw, by class name, and the
#: method that computes it (matplotlib 3.11): the packers' extent with their children's
#: offsets, and a label's or a handle area's extent.
BOX_METHODS = {
    "VPacker": "_get_bbox_and_child_offsets",
    "HPacker": "_get_bbox_and_child_offsets",
    "TextArea": "get_bbox",
    "DrawingArea": "get_bbox",
}


def _targets(figure: Any) -> Iterator[tuple[Any, str, Callable[..., Any]]]:
    """Each axis and axes legend of ``figure`` with its method and that method's key."""
    for axes in figure.axes:
        for axis in (axes.xaxis, axes.yaxis):
            if callable(getattr(type(axis), AXIS_METHOD, None)):
                yield axis, AXIS_METHOD, _axis_key
        legend = axes.get_legend()
        if legend is not None and callable(getattr(type(legend), LEGEND_METHOD, None)):
            yield legend, LEGEND_METHOD, _legend_key
        for box, name in _boxes(getattr(legend, "_legend_box", None)):
            if callable(getattr(type(box), name, None)):
                yield box, name, _box_key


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


__all__ = ["AXIS_METHOD", "BOX_METHODS", "LEGEND_METHOD", "repeated_work_once"]

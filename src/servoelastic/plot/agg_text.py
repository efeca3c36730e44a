"""An Agg canvas whose plain text is drawn as one cached bitmap per string.

matplotlib 3.11's Agg renderer draws a string glyph by glyph (a FreeType layout, then one
render and one blit per glyph) and measures it again on every new renderer; the figures
of a run repeat the same strings (tick labels, axis labels, legend entries) on renderers
of their own. :class:`CachedTextRenderer` draws a horizontal plain-text string (no
mathtext, no TeX, no font features or language) the way matplotlib 3.10's Agg renderer
did: the whole string laid out by ``FT2Font.set_text``, drawn into the font's bitmap
(``draw_glyphs_to_bitmap``) and blitted once (``draw_text_image``), and keeps the bitmap
and its offsets in a process-wide cache keyed by the string, the font properties, the
resolution and the antialiasing; every string's extent (rotated or not) is cached the
same way, and a plain string is laid out once for both (the layout, not the drawing, is
the costly part). Anything else (mathtext, rotated text: the y axis labels) is drawn by
matplotlib itself. The text is the same string in the same font at the same place (the
same rows of pixels; a glyph's edge may move by one column: whole-string hinting, as
matplotlib 3.10 drew it; ``tests/unit/test_plot_agg_text.py``, docs/performance.md).

Imports matplotlib: import this module lazily.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib import rcParams
from matplotlib.backends.backend_agg import FigureCanvasAgg, RendererAgg, get_hinting_flag

#: Most strings :data:`BITMAPS` and :data:`EXTENTS` keep before they are emptied (a run of
#: the bundled example draws a few hundred distinct strings).
CACHE_LIMIT = 4096

#: ``(string, font properties, dpi, antialiased)`` -> ``(bitmap, x offset, y offset,
#: descent)``: the string's bitmap (uint8, rows top first) and its offsets in pixels.
BITMAPS: dict[tuple[Any, ...], tuple[np.ndarray, float, float, float]] = {}

#: ``(string, font properties, dpi, ismath)`` -> ``(width, height, descent)`` in pixels.
EXTENTS: dict[tuple[Any, ...], tuple[float, float, float]] = {}

#: ``(font properties, dpi)`` -> ``(ascent, descent, line gap)`` in pixels, the font's own
#: vertical metrics (:meth:`CachedTextRenderer._get_font_height_metrics`).
FONT_HEIGHTS: dict[tuple[Any, ...], tuple[float | None, float | None, float | None]] = {}


def plain(s: str, ismath: bool | str, mtext: Any) -> bool:
    """Whether ``s`` takes the fast path: no mathtext or TeX, and no font features or
    language asked of its Text (the whole-string layout knows neither)."""
    if ismath:
        return False
    if mtext is not None:
        # font features and language are matplotlib 3.11's: an older Text has neither
        for name in ("get_fontfeatures", "get_language"):
            getter = getattr(mtext, name, None)
            if getter is not None and getter():
                return False
    return True


def _remember(cache: dict[tuple[Any, ...], Any], key: tuple[Any, ...], value: Any) -> Any:
    if len(cache) >= CACHE_LIMIT:
        cache.clear()
    cache[key] = value
    return value


def font_heights(prop: Any, dpi: float) -> tuple[float | None, float | None, float | None]:
    """``(ascent, descent, line gap)`` (pixels) of the font of ``prop`` at ``dpi``: the
    OS/2 table's typographic metrics, else the hhea table's, scaled by the font's units per
    em, exactly as matplotlib 3.11's ``Text._get_layout`` reads them when its renderer has no
    ``_get_font_height_metrics``; ``(None, None, None)`` when the font has neither table
    (``Text`` then measures ``"lp"`` itself)."""
    from matplotlib.font_manager import fontManager, get_font

    font: Any = get_font(fontManager._find_fonts_by_props(prop))  # the tables: plain dicts
    for table_name, gap_key, ascent_key, descent_key in (
        ("OS/2", "sTypoLineGap", "sTypoAscender", "sTypoDescender"),
        ("hhea", "lineGap", "ascent", "descent"),
    ):
        table = font.get_sfnt_table(table_name)
        if table is None:
            continue
        scale = 1 / font.get_sfnt_table("head")["unitsPerEm"] * prop.get_size_in_points() * dpi / 72
        return table[ascent_key] * scale, -table[descent_key] * scale, table[gap_key] * scale
    return None, None, None


class CachedTextRenderer(RendererAgg):
    """:class:`~matplotlib.backends.backend_agg.RendererAgg` with plain text drawn from
    :data:`BITMAPS` and measured from :data:`EXTENTS`, and the fonts' vertical metrics
    from :data:`FONT_HEIGHTS` (see the module's docstring)."""

    def _get_font_height_metrics(
        self, prop: Any
    ) -> tuple[float | None, float | None, float | None]:
        """The font's ``(ascent, descent, line gap)`` (pixels) that ``Text._get_layout``
        asks a renderer for where the renderer has this method (matplotlib 3.11; an older
        one never calls it), cached: matplotlib otherwise finds the font file and reads
        three of its tables for every text it lays out (about 0.1 ms each, over a
        thousand layouts a run). The same numbers (:func:`font_heights`)."""
        found = FONT_HEIGHTS.get((prop, self.dpi))
        if found is None:
            # the key must not change with the caller's FontProperties
            found = _remember(FONT_HEIGHTS, (prop.copy(), self.dpi), font_heights(prop, self.dpi))
        return found

    def lay_out(self, s: str, prop: Any, antialiased: bool) -> tuple[Any, ...]:
        """Lay ``s`` out once (``FT2Font.set_text``, the costly part: about 0.1 ms a
        glyph) and cache both its extent, as matplotlib measures it, and its bitmap;
        returns the :data:`BITMAPS` entry."""
        font = self._prepare_font(prop)
        font.set_text(s, 0.0, flags=get_hinting_flag())
        width, height = font.get_width_height()  # FreeType's 26.6 fixed point: 1/64 px
        descent = font.get_descent() / 64.0
        _remember(EXTENTS, (s, prop, self.dpi, False), (width / 64.0, height / 64.0, descent))
        font.draw_glyphs_to_bitmap(antialiased=antialiased)
        xo, yo = font.get_bitmap_offset()
        image = np.array(font.get_image(), dtype=np.uint8, copy=True)
        entry = (image, xo / 64.0, yo / 64.0, descent)
        return _remember(BITMAPS, (s, prop, self.dpi, antialiased), entry)

    def draw_text(
        self,
        gc: Any,
        x: float,
        y: float,
        s: str,
        prop: Any,
        angle: float,
        ismath: bool | str = False,
        mtext: Any = None,
    ) -> None:
        """Draw ``s`` with its bottom left at ``(x, y)`` (pixels, y downwards), rotated
        by ``angle`` (degrees): horizontal plain text from the cache, the rest as
        matplotlib draws it."""
        if angle not in (0, 90) or not plain(s, ismath, mtext):
            super().draw_text(gc, x, y, s, prop, angle, ismath, mtext)
            return
        antialiased = bool(gc.get_antialiased())
        found = BITMAPS.get((s, prop, self.dpi, antialiased))
        if found is None:
            found = self.lay_out(s, prop.copy(), antialiased)
        image, xo, yo, descent = found
        if angle == 0:
            # the bitmap's bottom row sits the descent below the baseline (y is downwards)
            self._renderer.draw_text_image(image, round(x + xo), round(y + yo + descent) + 1, 0, gc)
            return
        # a quarter turn anticlockwise (the y axis labels), pixels turned exactly: the
        # baseline is the column at x, the string runs upwards from y; ``draw_text_image``
        # takes the left column and the row below the bitmap
        height = image.shape[0]
        left = round(x + (yo + descent + 1.0 - height))
        bottom = round(y - xo)
        self._renderer.draw_text_image(np.ascontiguousarray(np.rot90(image)), left, bottom, 0, gc)

    def get_text_width_height_descent(
        self, s: str, prop: Any, ismath: bool | str
    ) -> tuple[float, float, float]:
        """Width, height and descent of ``s`` (pixels), as matplotlib measures it, cached;
        plain text is laid out once for its extent and its bitmap (text is measured
        before it is drawn), in the antialiasing of ``rcParams["text.antialiased"]``."""
        if ismath == "TeX":  # depends on the TeX set-up in rcParams: not cached
            return super().get_text_width_height_descent(s, prop, ismath)
        found = EXTENTS.get((s, prop, self.dpi, ismath))
        if found is not None:
            return found
        copy = prop.copy()  # the key must not change with the caller's FontProperties
        if ismath:
            extent = super().get_text_width_height_descent(s, copy, ismath)
            return _remember(EXTENTS, (s, copy, self.dpi, ismath), extent)
        self.lay_out(s, copy, bool(rcParams["text.antialiased"]))
        return EXTENTS[(s, copy, self.dpi, False)]


class CachedTextCanvas(FigureCanvasAgg):
    """An Agg canvas drawing with a :class:`CachedTextRenderer`."""

    def get_renderer(self) -> CachedTextRenderer:
        """The canvas's renderer (a new one when its size or resolution changed)."""
        w, h = self.get_width_height(physical=True)
        key = w, h, self.figure.dpi
        if self._lastKey != key or not isinstance(self.renderer, CachedTextRenderer):
            self.renderer = CachedTextRenderer(w, h, self.figure.dpi)
            self._lastKey = key
        return self.renderer


__all__ = [
    "BITMAPS",
    "CACHE_LIMIT",
    "EXTENTS",
    "FONT_HEIGHTS",
    "CachedTextCanvas",
    "CachedTextRenderer",
    "font_heights",
    "plain",
]

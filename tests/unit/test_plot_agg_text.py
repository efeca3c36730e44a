"""The cached-text Agg canvas (servoelastic.plot.agg_text) draws the text matplotlib draws.

Independent model: matplotlib's own ``FigureCanvasAgg`` drawing the same figure. The cached
path rasterises a string as a whole (FreeType's layout of the full string, as matplotlib
3.10 did) where matplotlib 3.11 places glyph by glyph, so the pixels are not bit-identical;
what must agree is where the ink is and how much of it there is. Tolerances: the ink's
bounding box on the same rows and within 1 px in columns (hinting of the whole string
moves a glyph's edge by a fraction of a pixel sideways, never the baseline), the ink's
total within 1 % (measured: equal to 0.1 %). Text turned by a quarter turn (the y axis
labels) is the horizontal bitmap turned exactly: its ink box within 1 px (the long axis
labels: the same box); text at other angles is left to matplotlib and must be the same
pixels. A sign error in the descent or the bitmap offset moves a 10 pt label
at 120 dpi by 3 px or more, a dropped pixel of offset moves it by one row, and a string
drawn twice or not at all doubles or removes its ink, so each fails here.
"""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from servoelastic.plot import agg_text
from servoelastic.plot.agg_text import CachedTextCanvas, CachedTextRenderer, plain

DPI = 120


def _draw(canvas_class: type, text: str, rotation: float = 0.0, **kw: object) -> np.ndarray:
    """Ink (0..1, 1 = black) of ``text`` drawn alone on a white 3 x 1.5 in figure."""
    figure = Figure(figsize=(3.0, 1.5), dpi=DPI)
    figure.text(0.2, 0.3, text, rotation=rotation, fontsize=10, **kw)
    canvas = canvas_class(figure)
    canvas.draw()
    grey = np.asarray(canvas.buffer_rgba())[:, :, :3].astype(float).mean(axis=2)
    return 1.0 - grey / 255.0


def _box(ink: np.ndarray) -> tuple[int, int, int, int]:
    rows, cols = np.nonzero(ink > 0.25)
    return rows.min(), rows.max(), cols.min(), cols.max()


@pytest.mark.parametrize("text", ["100", "−0.004", "qbar (kPa)", "bending-1 (conj)", "Ag"])
def test_horizontal_text_lands_where_matplotlib_draws_it(text: str) -> None:
    """Plain text: the same ink box (1 px) and amount (5 %) as matplotlib's own canvas."""
    agg_text.BITMAPS.clear()
    ours, theirs = _draw(CachedTextCanvas, text), _draw(FigureCanvasAgg, text)
    (top, bottom, left, right), box = _box(ours), _box(theirs)
    assert (top, bottom) == box[:2]
    assert abs(left - box[2]) <= 1 and abs(right - box[3]) <= 1
    assert ours.sum() == pytest.approx(theirs.sum(), rel=0.01)


@pytest.mark.parametrize("text", ["damping ratio (-)", "frequency (Hz)", "100", "Ag"])
def test_a_quarter_turn_lands_where_matplotlib_draws_it(text: str) -> None:
    """A label turned by 90 degrees (the y axis labels): the horizontal bitmap turned
    exactly, its ink box within 1 px of matplotlib's (which places each glyph at a
    fraction of a pixel: the same box for the axis labels measured) and the same ink."""
    agg_text.BITMAPS.clear()
    ours, theirs = _draw(CachedTextCanvas, text, 90.0), _draw(FigureCanvasAgg, text, 90.0)
    assert any(key[0] == text for key in agg_text.BITMAPS)
    assert np.abs(np.subtract(_box(ours), _box(theirs))).max() <= 1
    assert ours.sum() == pytest.approx(theirs.sum(), rel=0.01)
    if len(text) > 10:  # the axis labels: the same box
        assert _box(ours) == _box(theirs)


@pytest.mark.parametrize("rotation", [30.0, 270.0])
def test_other_rotations_are_matplotlib_s_own(rotation: float) -> None:
    """Text at any other angle is drawn by matplotlib: its pixels."""
    text = "damping ratio (-)"
    ours = _draw(CachedTextCanvas, text, rotation)
    np.testing.assert_array_equal(ours, _draw(FigureCanvasAgg, text, rotation))


def test_a_string_is_laid_out_once_then_drawn_from_the_cache(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The second figure drawing the same string does not lay it out again, and draws the
    same pixels as the first."""
    agg_text.BITMAPS.clear()
    first = _draw(CachedTextCanvas, "frequency (Hz)")
    assert any(key[0] == "frequency (Hz)" for key in agg_text.BITMAPS)

    def no_layout(*args: object, **kwargs: object) -> None:
        raise AssertionError("the string was laid out again")

    monkeypatch.setattr(CachedTextRenderer, "_prepare_font", no_layout)
    again = _draw(CachedTextCanvas, "frequency (Hz)")
    np.testing.assert_array_equal(again, first)


def test_a_string_measured_then_drawn_is_laid_out_once(monkeypatch: pytest.MonkeyPatch) -> None:
    """matplotlib measures a text before it draws it: the one layout serves both, and the
    figure is the same as when the caches are warm."""
    agg_text.BITMAPS.clear()
    agg_text.EXTENTS.clear()
    laid_out: list[str] = []
    real = CachedTextRenderer.lay_out

    def counted(self: CachedTextRenderer, s: str, *args: object) -> object:
        laid_out.append(s)
        return real(self, s, *args)

    monkeypatch.setattr(CachedTextRenderer, "lay_out", counted)
    cold = _draw(CachedTextCanvas, "qbar (kPa)")
    assert laid_out.count("qbar (kPa)") == 1
    np.testing.assert_array_equal(_draw(CachedTextCanvas, "qbar (kPa)"), cold)
    assert laid_out.count("qbar (kPa)") == 1


def test_mathtext_and_font_features_take_matplotlib_s_own_path() -> None:
    """Mathtext is drawn by matplotlib (the same pixels as its own canvas) and never cached;
    a Text with font features is not plain."""
    agg_text.BITMAPS.clear()
    math = r"$\zeta_1^2$"
    np.testing.assert_array_equal(_draw(CachedTextCanvas, math), _draw(FigureCanvasAgg, math))
    assert not any(key[0] == math for key in agg_text.BITMAPS)
    figure = Figure()
    text = figure.text(0, 0, "x", fontfeatures=["-kern"])
    assert not plain("x", False, text)
    assert plain("x", False, figure.text(0, 0, "x"))
    assert not plain("x", True, None)


def test_the_text_extent_is_matplotlib_s() -> None:
    """Measured extents (layout of labels, legends) are matplotlib's values, cached per
    string and kind: the same string as plain text and as mathtext measures differently."""
    from matplotlib.backends.backend_agg import RendererAgg
    from matplotlib.font_manager import FontProperties

    prop = FontProperties(size=10)
    ours = CachedTextRenderer(100, 100, DPI)
    theirs = RendererAgg(100, 100, DPI)
    for s in ("0.015", r"$\zeta_1^2$"):
        plain_extent = ours.get_text_width_height_descent(s, prop, False)
        assert plain_extent == theirs.get_text_width_height_descent(s, prop, False)
        assert (s, prop, DPI, False) in agg_text.EXTENTS
    math = ours.get_text_width_height_descent(r"$\zeta_1^2$", prop, True)
    assert math == theirs.get_text_width_height_descent(r"$\zeta_1^2$", prop, True)
    assert math != plain_extent


def test_the_caches_are_bounded(monkeypatch: pytest.MonkeyPatch) -> None:
    """Past :data:`CACHE_LIMIT` strings the cache starts again rather than grow."""
    monkeypatch.setattr(agg_text, "CACHE_LIMIT", 3)
    agg_text.BITMAPS.clear()
    for k in range(7):
        _draw(CachedTextCanvas, f"label {k}")
    assert 0 < len(agg_text.BITMAPS) <= 3


@pytest.mark.parametrize("text", ["Dynamic pressure (kPa)", "two\nlines", "a\nb\nc"])
@pytest.mark.parametrize("size", [8.0, 10.0, 14.0])
def test_the_cached_font_heights_are_matplotlibs_own(text: str, size: float) -> None:
    """``Text._get_layout`` on a renderer with ``_get_font_height_metrics`` (the cache)
    against matplotlib's own lookup on a plain ``RendererAgg`` (which has none): the same
    boxes, to the bit, one line or several (where the line gap counts)."""
    from matplotlib.backends.backend_agg import RendererAgg
    from matplotlib.font_manager import FontProperties

    assert not hasattr(RendererAgg, "_get_font_height_metrics")
    figure = Figure(figsize=(3.0, 1.5), dpi=DPI)
    label = figure.text(0.2, 0.3, text, fontsize=size)
    plain_renderer = RendererAgg(360, 180, DPI)
    cached = CachedTextRenderer(360, 180, DPI)
    ours, theirs = label._get_layout(cached), label._get_layout(plain_renderer)
    assert ours[0].bounds == theirs[0].bounds
    assert [(line, wad) for line, wad, _ in ours[1]] == [(line, wad) for line, wad, _ in theirs[1]]
    np.testing.assert_array_equal(np.asarray(ours[2]), np.asarray(theirs[2]))
    ascent, descent, gap = agg_text.font_heights(FontProperties(size=size), DPI)
    assert ascent is not None and descent is not None and gap is not None
    assert ascent > 0.0 and descent > 0.0 and gap >= 0.0
    # the cache is keyed by the properties and the resolution: another size, another entry
    assert cached._get_font_height_metrics(FontProperties(size=size)) == (ascent, descent, gap)
    assert cached._get_font_height_metrics(FontProperties(size=2 * size))[0] == pytest.approx(
        2 * ascent
    )

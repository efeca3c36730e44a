"""The figures' PNG encoder (:mod:`servoelastic.plot.png`) writes the pixels it is given.

Checked against an independent decoder (Pillow, which also verifies every chunk's CRC-32)
and against matplotlib's own ``savefig`` of the same figure: the same pixels, exactly
(lossless, so no tolerance), and the same resolution and ``Software`` text."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure
from PIL import Image

from servoelastic.plot.agg_text import CachedTextCanvas
from servoelastic.plot.png import encode_png
from servoelastic.plot.render import DPI, save


def test_random_rgba_round_trips_through_an_independent_decoder() -> None:
    rng = np.random.default_rng(3)
    rgba = rng.integers(0, 256, size=(37, 53, 4), dtype=np.uint8)
    data = encode_png(rgba, 120, "tester")
    with Image.open(io.BytesIO(data)) as image:
        image.load()  # decodes every row and checks the CRCs
        assert image.mode == "RGBA"
        np.testing.assert_array_equal(np.asarray(image), rgba)
        assert image.info["Software"] == "tester"
        # pHYs holds whole pixels per metre (4724 for 120 dpi): within 0.0254 dpi
        assert image.info["dpi"] == pytest.approx((120.0, 120.0), abs=0.0254)


def test_a_figure_is_written_with_the_pixels_savefig_writes(tmp_path: Path) -> None:
    figure = Figure(figsize=(3.0, 2.0))
    axes = figure.add_subplot()
    axes.plot([0.0, 1.0, 2.0], [0.0, 1.0, 0.5], label="a line")
    axes.fill_between([0.0, 1.0], [0.0, 0.5], alpha=0.3)
    axes.legend()
    axes.set_xlabel("qbar (kPa)")
    save(figure, tmp_path / "ours.png")
    reference = Figure(figsize=(3.0, 2.0))
    ax = reference.add_subplot()
    ax.plot([0.0, 1.0, 2.0], [0.0, 1.0, 0.5], label="a line")
    ax.fill_between([0.0, 1.0], [0.0, 0.5], alpha=0.3)
    ax.legend()
    ax.set_xlabel("qbar (kPa)")
    # drawn on the same canvas class as save() draws (its text path is tested against
    # matplotlib's own in test_plot_agg_text.py): here the encoding is compared
    CachedTextCanvas(reference)
    reference.savefig(tmp_path / "matplotlib.png", dpi=DPI)
    with Image.open(tmp_path / "ours.png") as ours, Image.open(tmp_path / "matplotlib.png") as ref:
        assert ours.size == ref.size == (3 * DPI, 2 * DPI)
        np.testing.assert_array_equal(np.asarray(ours), np.asarray(ref))
        assert ours.info["Software"] == ref.info["Software"]
        assert ours.info["dpi"] == pytest.approx(ref.info["dpi"])


def test_not_rgba_is_refused() -> None:
    with pytest.raises(ValueError, match="RGBA"):
        encode_png(np.zeros((4, 4, 3), dtype=np.uint8), 120)

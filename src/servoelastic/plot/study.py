"""Study figures: histogram and CDF of a critical dynamic pressure with the threshold, a
tornado of rank-correlation sensitivities, and a contour map over a two-key grid.

Each function takes arrays (Pa, SI) and returns a :class:`matplotlib.figure.Figure` built
without ``pyplot``; the caller saves it. Dynamic pressure is shown in kPa.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from matplotlib.figure import Figure

KPA = 1e-3  # Pa -> kPa


def distribution_figure(values: np.ndarray, threshold: float, title: str) -> Figure:
    """Histogram and empirical CDF of ``values`` (Pa; ``+inf`` = no onset in range, ``NaN``
    = failed sample, both left out of the histogram and counted in the caption)."""
    from matplotlib.figure import Figure

    data = np.asarray(values, dtype=float)
    finite = np.sort(data[np.isfinite(data)])
    n_valid = int((~np.isnan(data)).sum())
    fig = Figure(figsize=(7.5, 6.5))
    fig.subplots_adjust(left=0.11, right=0.97, top=0.93, bottom=0.1, hspace=0.35)
    hist, cdf = fig.add_subplot(2, 1, 1), fig.add_subplot(2, 1, 2)
    if finite.size:
        hist.hist(finite * KPA, bins=min(40, max(5, finite.size // 5)), color="tab:blue")
        # the CDF over every valid sample: onsets above the range keep it below 1
        cdf.step(finite * KPA, np.arange(1, finite.size + 1) / max(n_valid, 1), where="post")
    for axes in (hist, cdf):
        axes.axvline(threshold * KPA, color="tab:red", linestyle="--", label="threshold")
        axes.set_xlabel("dynamic pressure (kPa)")
        axes.grid(alpha=0.3)
    hist.set_ylabel("samples")
    cdf.set_ylabel("fraction of samples")
    cdf.set_ylim(0.0, 1.02)
    cdf.legend(loc="lower right")
    above = int(np.isposinf(data).sum())
    failed = int(np.isnan(data).sum())
    hist.set_title(f"{title}: {finite.size} onsets, {above} above the range, {failed} failed")
    return fig


def tornado_figure(sensitivities: Mapping[str, float | None], title: str) -> Figure:
    """Horizontal bars of the Spearman rank correlation of each key, largest on top."""
    from matplotlib.figure import Figure

    items = sorted(
        ((k, v) for k, v in sensitivities.items() if v is not None), key=lambda kv: abs(kv[1])
    )
    fig = Figure(figsize=(7.5, 1.2 + 0.5 * max(len(items), 1)))
    fig.subplots_adjust(left=0.38, right=0.95, top=0.85, bottom=0.25)
    axes = fig.add_subplot(1, 1, 1)
    names = [k for k, _ in items]
    rho = [float(v) for _, v in items]
    axes.barh(names, rho, color=["tab:red" if r < 0 else "tab:blue" for r in rho])
    axes.axvline(0.0, color="black", linewidth=0.8)
    axes.set_xlim(-1.0, 1.0)
    axes.set_xlabel("Spearman rank correlation")
    axes.set_title(title)
    return fig


def contour_figure(
    axes_values: Sequence[Sequence[float]],
    keys: Sequence[str],
    critical: np.ndarray,
    threshold: float,
) -> Figure:
    """Filled contours of the critical dynamic pressure (Pa, shape of the grid) over two
    keys, with the threshold contour; cells above the range or failed are blank."""
    from matplotlib.figure import Figure

    x, y = (np.asarray(v, dtype=float) for v in axes_values)
    grid = np.asarray(critical, dtype=float).reshape(x.size, y.size)
    shown = np.where(np.isfinite(grid), grid * KPA, np.nan)
    fig = Figure(figsize=(7.5, 5.5))
    fig.subplots_adjust(left=0.13, right=0.97, top=0.92, bottom=0.12)
    axes = fig.add_subplot(1, 1, 1)
    if np.isfinite(shown).sum() >= 4 and x.size > 1 and y.size > 1:
        filled = axes.contourf(y, x, shown, levels=12)
        fig.colorbar(filled, ax=axes, label="critical dynamic pressure (kPa)")
        if np.nanmin(shown) < threshold * KPA < np.nanmax(shown):
            axes.contour(y, x, shown, levels=[threshold * KPA], colors="tab:red")
    axes.set_xlabel(keys[1])
    axes.set_ylabel(keys[0])
    axes.set_title(f"critical dynamic pressure; red: threshold {threshold * KPA:.4g} kPa")
    return fig


__all__ = ["contour_figure", "distribution_figure", "tornado_figure"]

"""Tick formatters shared by the figures (imports matplotlib: import this module lazily)."""

from __future__ import annotations

from matplotlib.ticker import LogFormatter


class PlainLogFormatter(LogFormatter):
    """Log-axis tick labels as plain numbers (``0.5``, ``10``, ``200``), not ``10^n``.

    Which ticks get a label is matplotlib's own choice (:class:`~matplotlib.ticker.LogFormatter`:
    the decades, and the minor ticks too on a short axis); only the text differs. The
    default ``LogFormatterSciNotation`` writes mathtext, whose parser costs more the first
    time than all the other text of a figure (``benchmarks/bench_figures.py``).
    """

    def __call__(self, x: float, pos: int | None = None) -> str:
        return f"{x:g}" if super().__call__(x, pos) else ""


__all__ = ["PlainLogFormatter"]

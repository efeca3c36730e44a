"""matplotlib imported for drawing only: without the property tables of its docstrings.

Each :class:`matplotlib.artist.Artist` subclass, as it is defined, gets a ``set`` method
whose docstring lists every settable property with its accepted values
(``matplotlib.artist.kwdoc``: every setter's docstring inspected and parsed), and
matplotlib's docstring templates (``%(Line2D:kwdoc)s``) are filled with the same tables.
That is about a quarter of the CPU of importing ``matplotlib.figure`` and the Agg backend
(``benchmarks/bench_figures.py`` prints both imports; docs/performance.md). A process that
only draws figures (``servoelastic run``) never reads those docstrings:
:func:`import_for_drawing` imports matplotlib with ``kwdoc`` answering an empty table, then
puts the real one back. Nothing else differs: ``set`` keeps its signature (built from the
setters' names, not their docstrings) and every artist behaves the same; only ``help()``
on an artist's ``set``, or on a plotting method, lacks the property table in that process.

It does nothing when ``matplotlib.figure`` is already imported (its docstrings are built).
"""

from __future__ import annotations

import importlib
import sys

#: What :func:`import_for_drawing` imports: the figure, the Agg backend and the parts of
#: matplotlib the figures use that ``matplotlib.figure`` does not import itself.
MODULES = (
    "matplotlib.figure",
    "matplotlib.backends.backend_agg",
    "matplotlib.ticker",
    "matplotlib.legend",
)


def _no_table(artist: object) -> str:
    """``matplotlib.artist.kwdoc`` while importing: no property table."""
    return ""


def import_for_drawing() -> bool:
    """Import :data:`MODULES` without building the artists' property tables (see the
    module's docstring); ``False`` when ``matplotlib.figure`` is already imported (nothing
    done) or when this matplotlib has no ``kwdoc`` (imported as it is). The real ``kwdoc``
    is back afterwards, whatever happens."""
    if "matplotlib.figure" in sys.modules:
        return False
    import matplotlib.artist as artist

    real = getattr(artist, "kwdoc", None)
    if real is None:  # another matplotlib without it: imported as it is
        for name in MODULES:
            importlib.import_module(name)
        return False
    artist.kwdoc = _no_table
    try:
        for name in MODULES:
            importlib.import_module(name)
    finally:
        artist.kwdoc = real
    return True


__all__ = ["MODULES", "import_for_drawing"]

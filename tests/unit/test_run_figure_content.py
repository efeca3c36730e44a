"""Every figure ``servoelastic run`` draws for the bundled example keeps its content.

A regression snapshot (``tests/data/run_figure_content.json``, written from the figures as
they were before the drawing was made cheaper, issue 28 item 1): for each figure of
:func:`servoelastic.report.output.figure_jobs`, its title and, per axes, the titles, axis
labels and scales, the view limits, the tick labels (after a draw), the legend's entries,
each line's label, style, colour and the box of its data (first and last point and
extrema: kept when points beyond the pixel resolution are dropped), the collections, the
shaded patches and the texts. A speed change that drops, moves or relabels anything a
reader sees fails here; the number of points a line holds is not part of it.

Floats are rounded to 4 significant figures: the analysis is regression-tested elsewhere
(``tests/validation/test_run_example.py``), and this test is about what is drawn.

Regenerate (only when a figure's content is meant to change):
``SERVOELASTIC_WRITE_FIGURE_CONTENT=1 python -m pytest tests/unit/test_run_figure_content.py``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_hex
from matplotlib.figure import Figure

from plot_fixtures import build_figure, example_figure_jobs

SNAPSHOT = Path(__file__).parents[1] / "data" / "run_figure_content.json"


def _num(x: float) -> float | str:
    x = float(x)
    if not np.isfinite(x):
        return str(x)
    return float(f"{x:.4g}")


def _box(values: np.ndarray) -> list[float | str]:
    v = np.asarray(values, dtype=float).ravel()
    finite = v[np.isfinite(v)]
    if finite.size == 0:
        return []
    return [_num(finite[0]), _num(finite[-1]), _num(finite.min()), _num(finite.max())]


def _line(line: Any) -> dict[str, Any]:
    x, y = line.get_xdata(orig=False), line.get_ydata(orig=False)
    return {
        "label": line.get_label(),
        "color": to_hex(line.get_color(), keep_alpha=True),
        "linestyle": str(line.get_linestyle()),
        "marker": str(line.get_marker()),
        "x": _box(np.asarray(x, dtype=float)),
        "y": _box(np.asarray(y, dtype=float)),
    }


def _collection(collection: Any) -> dict[str, Any]:
    offsets = np.asarray(collection.get_offsets(), dtype=float).reshape(-1, 2)
    return {
        "kind": type(collection).__name__,
        "label": collection.get_label(),
        "offsets": len(offsets),
        "x": _box(offsets[:, 0]),
        "y": _box(offsets[:, 1]),
        "paths": len(collection.get_paths()),
    }


def figure_content(figure: Figure) -> dict[str, Any]:
    """What a reader sees of ``figure``, as plain data (the figure is drawn once)."""
    FigureCanvasAgg(figure).draw()
    suptitle = figure.get_suptitle() if hasattr(figure, "get_suptitle") else ""
    axes = []
    for ax in figure.axes:
        legend = ax.get_legend()
        axes.append(
            {
                "titles": [ax.get_title(loc) for loc in ("left", "center", "right")],
                "xlabel": ax.get_xlabel(),
                "ylabel": ax.get_ylabel(),
                "scales": [ax.get_xscale(), ax.get_yscale()],
                "xlim": [_num(v) for v in ax.get_xlim()],
                "ylim": [_num(v) for v in ax.get_ylim()],
                "xticks": [t.get_text() for t in ax.get_xticklabels() if t.get_visible()],
                "yticks": [t.get_text() for t in ax.get_yticklabels() if t.get_visible()],
                "legend": [] if legend is None else [t.get_text() for t in legend.get_texts()],
                "lines": [_line(line) for line in ax.get_lines()],
                "collections": [_collection(c) for c in ax.collections],
                "patches": len(ax.patches),
                "texts": [t.get_text() for t in ax.texts],
            }
        )
    return {"suptitle": suptitle, "axes": axes}


@pytest.fixture(scope="module")
def contents() -> dict[str, Any]:
    return {
        job.file: figure_content(build_figure(job, run_rc=False)) for job in example_figure_jobs()
    }


def test_every_figure_of_the_run_keeps_its_content(contents: dict[str, Any]) -> None:
    """Regression: each figure's lines, labels, legends, ticks and limits as the snapshot."""
    if os.environ.get("SERVOELASTIC_WRITE_FIGURE_CONTENT") == "1":
        SNAPSHOT.write_text(json.dumps(contents, indent=1) + "\n", encoding="utf-8")
    expected = json.loads(SNAPSHOT.read_text(encoding="utf-8"))
    assert sorted(contents) == sorted(expected)
    for name, figure in expected.items():
        got = contents[name]
        assert got["suptitle"] == figure["suptitle"], name
        assert len(got["axes"]) == len(figure["axes"]), name
        for k, (want, have) in enumerate(zip(figure["axes"], got["axes"], strict=True)):
            for key in want:
                assert have[key] == want[key], f"{name}, axes {k}, {key}"


def test_the_snapshot_sees_every_kind_of_content(contents: dict[str, Any]) -> None:
    """The snapshot is not empty where the figures are not: every figure has a labelled
    axis and a line or collection, and legends, texts and shaded spans occur somewhere."""
    assert len(contents) == 11
    for name, figure in contents.items():
        assert any(a["xlabel"] and a["ylabel"] for a in figure["axes"]), name
        assert any(a["lines"] or a["collections"] for a in figure["axes"]), name
    every = [a for f in contents.values() for a in f["axes"]]
    assert sum(len(a["legend"]) for a in every) > 20
    assert any(a["texts"] for a in every)
    assert any(a["patches"] for a in every)
    assert all(a["xticks"] and a["yticks"] for a in every)

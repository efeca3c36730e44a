"""The lighter figures (issue 16, figure cost) still draw everything: the root locus's end
markers as one collection per kind, the log frequency axis in plain numbers, the envelope's
markers as lines, and :func:`plot.render.render` writing a complete PNG."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgba

from servoelastic.plot import render as render_module
from servoelastic.plot.render import FigureJob, render
from servoelastic.plot.stability import frequency_damping_figure, root_locus_figure, shown_branches
from servoelastic.stability.sweep import RootSweep

QBAR = np.linspace(0.0, 2.0e5, 7)
SWEEP = RootSweep(
    channel="pitch",
    gain=0.025,
    dynamic_pressure=QBAR,
    roots=np.column_stack(
        [
            -1.0 + 1e-5 * QBAR + 7.0j,
            -1.0 + 1e-5 * QBAR - 7.0j,
            -0.5 + (300.0 + 1e-4 * QBAR) * 1j,
            -0.5 - (300.0 + 1e-4 * QBAR) * 1j,
            -2.0 + 2e-5 * QBAR + 0j,
        ]
    ),
    branch_labels=("bending-1", "bending-1 (conj)", "bending-2", "bending-2 (conj)", "rigid"),
    structural=np.zeros(5, dtype=bool),
    zero_tolerance=np.full(QBAR.size, 1e-9),
)


def test_root_locus_end_markers_carry_every_branch_in_its_colour() -> None:
    """One 'o' collection at the first grid point and one 'x' at the last, per panel, each
    with one point per shown branch, in the colour of that branch's line."""
    fig = root_locus_figure(SWEEP)
    shown = shown_branches(SWEEP)
    assert len(shown) == 3
    for ax in fig.axes:
        lines = [ln for ln in ax.get_lines() if not ln.get_label().startswith("_")]
        assert [ln.get_label() for ln in lines] == [SWEEP.branch_labels[j] for j in shown]
        first, last = ax.collections
        for markers, row in ((first, 0), (last, -1)):
            expected = SWEEP.roots[row, shown]
            points = markers.get_offsets()
            np.testing.assert_allclose(points[:, 0], expected.real)
            np.testing.assert_allclose(points[:, 1], np.abs(expected.imag))
            colours = markers.get_facecolors() if row == 0 else markers.get_edgecolors()
            np.testing.assert_allclose(colours, [to_rgba(ln.get_color()) for ln in lines])


def test_log_frequency_axis_labels_are_plain_numbers() -> None:
    """The frequency axis (log) labels its decades as 1, 10, 100 (Hz), no mathtext."""
    fig = frequency_damping_figure(SWEEP)
    FigureCanvasAgg(fig).draw()
    top = fig.axes[0]
    assert top.get_yscale() == "log"
    labels = [t.get_text() for t in top.get_yticklabels() if t.get_text()]
    assert labels and not any("$" in text for text in labels)
    assert {"1", "10"} <= set(labels)  # the roots sit at 1.1 Hz and 48 Hz


def test_render_writes_a_png_of_the_figure(tmp_path: Path) -> None:
    """render() builds the job's figure and writes it at DPI as a PNG (any compression),
    with the rcParams it sets only while it draws."""
    import matplotlib
    from PIL import Image

    job = FigureJob("locus.png", "servoelastic.plot.stability:root_locus_figure", (SWEEP,))
    before = matplotlib.rcParams["axes.titley"]
    assert render(job, tmp_path) == "locus.png"
    assert matplotlib.rcParams["axes.titley"] == before
    with Image.open(tmp_path / "locus.png") as image:
        assert image.format == "PNG"
        assert image.size == (7.5 * render_module.DPI, 7.2 * render_module.DPI)


def test_envelope_markers_carry_every_crossing() -> None:
    """Each crossing is one marker point, by kind and onset, at its Mach and dynamic
    pressure (kPa) and altitude (km); one below sea level sits at 0 km as a down-triangle."""
    from typing import Any

    from servoelastic.flight.envelope import Envelope, EnvelopeMach, MatchedCrossing, MatchedPoint
    from servoelastic.plot.envelope import envelope_figure

    def crossing(kind: str, onset: bool, qbar: float, altitude: float | None) -> MatchedCrossing:
        point = MatchedPoint(
            altitude=altitude, speed=900.0, below_sea_level=altitude is None, above_model_top=False
        )
        return MatchedCrossing(kind, onset, qbar, 5.0, "bending-1", point, 1, True)

    channels: list[dict[str, Any]] = [
        {"pitch": (crossing("flutter", True, 1e5, 2e4), crossing("divergence", True, 3e5, 5e3))},
        {"pitch": (crossing("flutter", True, 1.2e5, 2.2e4), crossing("flutter", False, 2e5, 1e4))},
        {"pitch": (crossing("divergence", True, 4e5, None),)},
    ]
    points = tuple(
        EnvelopeMach(mach, None, np.zeros(1), ch)  # type: ignore[arg-type]
        for mach, ch in zip((2.0, 3.0, 4.0), channels, strict=True)
    )
    q_ax, h_ax = envelope_figure(Envelope(points)).axes
    marks = {ln.get_label(): ln for ln in q_ax.get_lines() if not ln.get_label().startswith("_")}
    np.testing.assert_allclose(marks["flutter onset"].get_xydata(), [[2.0, 100.0], [3.0, 120.0]])
    np.testing.assert_allclose(marks["flutter recovery"].get_xydata(), [[3.0, 200.0]])
    np.testing.assert_allclose(marks["divergence onset"].get_xydata(), [[2.0, 300], [4.0, 400]])
    assert marks["flutter recovery"].get_markerfacecolor() == "none"
    high = {ln.get_label(): ln for ln in h_ax.get_lines() if not ln.get_label().startswith("_")}
    np.testing.assert_allclose(high["flutter onset"].get_xydata(), [[2.0, 20.0], [3.0, 22.0]])
    np.testing.assert_allclose(high["divergence onset"].get_xydata(), [[2.0, 5.0]])
    below = high["divergence below sea level"]
    assert below.get_marker() == "v"
    np.testing.assert_allclose(below.get_xydata(), [[4.0, 0.0]])


def test_render_all_unfreezes_the_garbage_collector(tmp_path: Path) -> None:
    """The in-process path freezes the objects alive before it only while it draws, also
    when a job fails."""
    import gc

    import pytest

    from servoelastic.plot.render import render_all

    job = FigureJob("locus.png", "servoelastic.plot.stability:root_locus_figure", (SWEEP,))
    before = gc.get_freeze_count()
    seen: list[int] = []
    real = render_module.render

    def spy(job: FigureJob, directory: str | Path) -> str:
        seen.append(gc.get_freeze_count())
        return real(job, directory)

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(render_module, "render", spy)
        assert render_all([job, job], tmp_path, workers=1) == ["locus.png", "locus.png"]
    assert seen and min(seen) > before  # frozen while drawing
    assert gc.get_freeze_count() == before
    bad = FigureJob("x.png", "servoelastic.plot.stability:no_such_figure")
    with pytest.raises(AttributeError):
        render_all([bad], tmp_path, workers=1)
    assert gc.get_freeze_count() == before


def test_render_all_collects_once_per_figure_and_restores_the_collector(tmp_path: Path) -> None:
    """In process: no automatic collection while a figure is drawn, one full collection
    after each figure (its garbage freed: the memory of one figure), and the collector
    enabled or disabled afterwards as it was before, also when a job fails."""
    import gc

    import pytest

    from servoelastic.plot.render import render_all

    job = FigureJob("locus.png", "servoelastic.plot.stability:root_locus_figure", (SWEEP,))
    collections: list[int] = []
    enabled_while_drawing: list[bool] = []
    real = render_module.render

    def spy(job: FigureJob, directory: str | Path) -> str:
        enabled_while_drawing.append(gc.isenabled())
        return real(job, directory)

    def watch(phase: str, info: dict[str, int]) -> None:
        if phase == "start":
            collections.append(info["generation"])

    gc.callbacks.append(watch)
    try:
        with pytest.MonkeyPatch.context() as patch:
            patch.setattr(render_module, "render", spy)
            render_all([job, job, job], tmp_path, workers=1)
    finally:
        gc.callbacks.remove(watch)
    assert enabled_while_drawing == [False, False, False]
    assert collections == [2, 2, 2]  # the three explicit ones, nothing automatic
    assert gc.isenabled()
    gc.disable()
    try:
        render_all([job], tmp_path, workers=1)
        assert not gc.isenabled()  # left as the caller had it
    finally:
        gc.enable()
    bad = FigureJob("x.png", "servoelastic.plot.stability:no_such_figure")
    with pytest.raises(AttributeError):
        render_all([bad], tmp_path, workers=1)
    assert gc.isenabled()


def test_unstable_points_are_shaded_as_one_span_per_run() -> None:
    """Consecutive unstable points are one interval, from halfway to the stable
    neighbour before the run to halfway to the one after it (the grid's end at an end);
    the union is the same as one half-way span per point."""
    from servoelastic.plot.margins import unstable_spans

    q = np.array([0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0])
    stable = np.array([True, False, False, True, False, False, False])
    assert unstable_spans(q, stable) == [(5.0, 25.0), (35.0, 60.0)]
    assert unstable_spans(q, ~stable) == [(0.0, 5.0), (25.0, 35.0)]
    assert unstable_spans(q, np.ones(7, dtype=bool)) == []
    assert unstable_spans(q[:1], np.array([False])) == [(0.0, 0.0)]


def _extent(artist: object, fig: object) -> object:
    return artist.get_window_extent(fig.canvas.get_renderer())  # type: ignore[attr-defined]


def _many_branch_sweep(pairs: int) -> RootSweep:
    """``pairs`` lightly damped pairs (a spinning channel's long list of branches)."""
    columns, labels = [], []
    for k in range(pairs):
        w = 30.0 * (k + 1)
        for sign, suffix in ((1.0, ""), (-1.0, " (conj)")):
            columns.append(-0.1 * (k + 1) + 1e-6 * QBAR + sign * w * 1j)
            labels.append(f"bending-{k + 1}{suffix}")
    return RootSweep(
        channel="pitch_yaw",
        gain=None,
        dynamic_pressure=QBAR,
        roots=np.column_stack(columns),
        branch_labels=tuple(labels),
        structural=np.zeros(2 * pairs, dtype=bool),
        zero_tolerance=np.full(QBAR.size, 1e-9),
    )


def test_frequency_damping_legend_names_each_crossing_line() -> None:
    """Every onset and recovery line is in the legend (issue 24), by branch, kind, onset or
    recovery and dynamic pressure (kPa), drawn in the line's own colour and style."""
    from servoelastic.stability.crossings import Instability

    crossings = [
        Instability("flutter", True, 1.0e5, 1.1, "bending-1"),
        Instability("flutter", False, 1.5e5, 1.2, "bending-1"),
        Instability("divergence", True, 1.2e5, 0.0, "rigid"),
    ]
    fig = frequency_damping_figure(SWEEP, crossings)
    legend = fig.axes[1].get_legend()
    entries = {
        t.get_text(): h for t, h in zip(legend.get_texts(), legend.legend_handles, strict=True)
    }
    onset = entries["bending-1 flutter onset, 100 kPa"]
    recovery = entries["bending-1 flutter recovery, 150 kPa"]
    divergence = entries["rigid divergence onset, 120 kPa"]
    assert onset.get_linestyle() == "-" and recovery.get_linestyle() == ":"
    assert to_rgba(onset.get_color()) == to_rgba("tab:red")
    assert to_rgba(divergence.get_color()) == to_rgba("tab:purple")
    # the lines themselves sit at those dynamic pressures, in both panels
    for ax in fig.axes:
        marks = [ln.get_xdata()[0] for ln in ax.get_lines() if ln.get_xdata()[0] in (100, 150)]
        assert sorted(marks) == [100.0, 150.0]


def test_frequency_damping_legend_fits_under_the_axis_label() -> None:
    """The legend under the damping panel neither covers its x-axis label nor runs off the
    figure's bottom, however many branches it lists (a spinning channel has 20 and more):
    the figure grows by the legend's rows, the panels keep their height."""
    heights = []
    for pairs in (2, 14):
        fig = frequency_damping_figure(_many_branch_sweep(pairs))
        FigureCanvasAgg(fig).draw()
        bottom = fig.axes[1]
        legend = _extent(bottom.get_legend(), fig)
        label = _extent(bottom.xaxis.label, fig)
        assert legend.y1 < label.y0  # below the label, not over it
        assert legend.y0 >= 0.0  # inside the figure
        heights.append(_extent(bottom, fig).height)
    assert heights[1] == pytest.approx(heights[0], rel=1e-3)


def test_zoomed_root_locus_is_set_by_the_roots_near_the_axis() -> None:
    """A nearly real root diverging to +50 1/s (as a spinning channel's rigid root, with a
    small imaginary part) does not set the zoom's window: its x-limits are those of the
    lightly damped roots (twice their median |Re| to the left, the right-most pair plus a
    quarter of that to the right), so the bending pair crossing the axis near +0.2 1/s
    stays readable; a note gives the root beyond the window."""
    roots = SWEEP.roots.copy()
    roots[:, 4] = -2.0 + 2.6e-4 * QBAR + 0.05j  # rigid: -2 -> +50 1/s
    roots[:, 0] = -1.0 + 6e-6 * QBAR + 7.0j  # bending-1: -1 -> +0.2 1/s
    roots[:, 1] = np.conj(roots[:, 0])
    sweep = RootSweep(
        channel="pitch",
        gain=None,
        dynamic_pressure=QBAR,
        roots=roots,
        branch_labels=SWEEP.branch_labels,
        structural=SWEEP.structural,
        zero_tolerance=SWEEP.zero_tolerance,
    )
    fig = root_locus_figure(sweep)
    zoom = fig.axes[1]
    oscillatory = np.concatenate([roots[:, 0].real, roots[:, 2].real])
    width = 2.0 * float(np.median(np.abs(oscillatory)))
    assert zoom.get_xlim() == pytest.approx((-width, 0.2 + 0.25 * width))
    assert zoom.get_xlim()[1] < 2.0  # the +50 1/s root would make it > 50
    notes = [t.get_text() for t in zoom.texts]
    assert notes == ["real roots beyond the window, up to +50 1/s"]
    assert not fig.axes[0].texts  # the whole picture shows everything


def test_trajectory_damping_legend_leaves_the_time_axis_label_clear() -> None:
    """Each panel's legend (beside it) overlaps neither the time axis label (s) nor the
    axes, and stays inside the figure (issue 24: below the panel it covered the label)."""
    from servoelastic.plot.trajectory import damping_history_figure

    time = [0.0, 1.0, 2.0]
    branches = {f"bending-{k} forward": [0.01, 0.005 * k, 0.002] for k in range(1, 9)}
    channel = {"branch_damping_ratio": {"rigid": [0.3, 0.2, 0.1], **branches}}
    roll = {"branch_damping_ratio": {"torsion-1": [0.01, 0.01, 0.02]}}
    fig = damping_history_figure({"time": time, "channels": {"pitch_yaw": channel, "roll": roll}})
    FigureCanvasAgg(fig).draw()
    box = fig.bbox
    for ax in fig.axes:
        assert ax.get_xlabel() == "time (s)"
        legend = _extent(ax.get_legend(), fig)
        label = _extent(ax.xaxis.label, fig)
        assert not legend.overlaps(label)
        assert not legend.overlaps(_extent(ax, fig))
        assert box.x0 <= legend.x0 and legend.x1 <= box.x1 and legend.y0 >= box.y0

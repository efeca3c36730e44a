"""One channel of ``servoelastic run``: sweep, gain study, mode convergence and margins.

Split from :mod:`servoelastic.job.pipeline` (which re-exports the public names). The sweep and
the analysis run inside the ``"sweep"`` guard, the loop margins inside the ``"margins"``
guard (:mod:`servoelastic.case.guards`): a numerical failure there becomes one line naming
the case fields it came from.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from servoelastic.analysis.channel_result import ChannelRun, Progress
from servoelastic.model.channel import ChannelModel, same_model
from servoelastic.vehicle import FloatArray, Vehicle

if TYPE_CHECKING:
    from servoelastic.aero.result import AeroResult
    from servoelastic.margins.nominal_naming import NominalRoots
    from servoelastic.margins.study import MarginStudy
    from servoelastic.stability.sweep import RootSweep
    from servoelastic.structure.modes import ModalResult

#: Dynamic pressures at which the margin study evaluates each loop (a subset of the sweep
#: grid: a frequency response per point costs far more than an eigenvalue problem).
MARGIN_POINTS = 21

#: Most points of the grid the margin rows are named along (the sweep grid, thinned by
#: :func:`servoelastic.stability.sweep.thinned_grid` beyond it): each gain row tracks its
#: own closed loop along it, so a 6,401-point grid at 65 states would cost minutes.
NAMING_POINTS = 401


def margin_dynamic_pressures(grid: FloatArray, points: int = MARGIN_POINTS) -> FloatArray:
    """Evenly spaced dynamic pressures (Pa) over the sweep grid for the margin study."""
    return np.linspace(float(grid[0]), float(grid[-1]), min(points, grid.size))


def mirrored_run(source: ChannelRun, model: ChannelModel) -> ChannelRun:
    """``source``'s results for the mirrored ``model`` (same matrices by symmetry)."""
    # the gain study belongs to the swept channel only (its loop gain was varied)
    return ChannelRun(
        channel=model.channel,
        model=model,
        stability=replace(source.stability, gain_study=None),
        margins=source.margins,
        mirrored_from=model.mirrored_from,
    )


def run_channel(
    vehicle: Vehicle,
    modes: ModalResult,
    aero: AeroResult,
    model: ChannelModel,
    grid: FloatArray,
    gains: tuple[float, ...] | None,
    progress: Progress | None,
) -> ChannelRun:
    """Sweep, gain study (``gains``), mode convergence and loop margins of ``model``.

    Raises
    ------
    CaseError
        When the sweep or the margins fail numerically (a non-finite root, a failed
        eigenvalue problem): one line naming the case fields (``case/guards.py``).
    """
    from servoelastic.case.guards import check_finite, stage
    from servoelastic.margins.study import margin_study
    from servoelastic.stability.analysis import analyse_channel
    from servoelastic.stability.sweep import thinned_grid

    channel = model.channel
    counts = mode_counts(vehicle, channel)
    keep_roots = vehicle.analysis.save_roots == "all"
    report = None if progress is None else _channel_progress(progress, channel)
    naming_grid = thinned_grid(grid, NAMING_POINTS)
    with stage("sweep"):
        nominal, sweep = _nominal_sweep(model, grid, naming_grid)
        stability = analyse_channel(
            model,
            grid,
            gains=None if gains is None or model.loop is None else gains,
            build_for_modes=mode_builder(vehicle, modes, aero, channel, model),
            mode_counts=counts,
            keep_roots=keep_roots,
            progress=report,
            sweep=sweep,
        )
        check_finite("sweep", f"a {channel} root of the sweep", stability.sweep.roots)
    margins = None
    if model.loop is not None:
        task = f"{channel}: loop margins"
        if progress is not None:
            progress(task, 0, 1)
        with stage("margins"):
            margins = margin_study(
                model,
                margin_dynamic_pressures(grid),
                vehicle.requirements,
                naming_grid=naming_grid,
                nominal=nominal,
            )
        if progress is not None:
            progress(task, 1, 1)
    loop_margins = None
    if channel == "pitch_yaw" and margins is not None:
        with stage("margins"):
            loop_margins = _each_loop_margins(vehicle, modes, aero, model, margins, grid)
    return ChannelRun(
        channel=channel,
        model=model,
        stability=stability,
        margins=margins,
        loop_margins=loop_margins,
    )


def _nominal_sweep(
    model: ChannelModel, grid: FloatArray, naming_grid: FloatArray
) -> tuple[NominalRoots | None, RootSweep | None]:
    """The nominal eigenpairs the margin study names its rows with, and the channel's sweep
    from them, when the sweep grid is the naming grid (one solve of the grid for both:
    :meth:`~servoelastic.margins.nominal_naming.NominalRoots.sweep` is ``sweep_roots`` to
    the bit); ``(None, None)`` otherwise (no loop, or a grid thinned for the naming)."""
    from servoelastic.margins.nominal_naming import NominalRoots
    from servoelastic.stability import blas

    q = np.asarray(grid, dtype=float)
    if model.loop is None or not np.array_equal(naming_grid, q) or q.size < 2:
        return None, None
    if not np.all(np.isfinite(q)) or np.any(np.diff(q) <= 0.0):
        return None, None  # sweep_roots says what is wrong with the grid
    with blas.one_thread():  # as sweep_roots and margin_study solve them
        nominal = NominalRoots.on_grid(model, q)
        return nominal, nominal.sweep()


def _each_loop_margins(
    vehicle: Vehicle,
    modes: ModalResult,
    aero: AeroResult,
    model: ChannelModel,
    margins: MarginStudy,
    grid: FloatArray,
) -> dict[str, MarginStudy]:
    # pitch_yaw: the margins of each loop broken with the other closed (docs/spin.md)
    from servoelastic.margins.study import margin_study
    from servoelastic.model.fin_channels import flexible_fins
    from servoelastic.model.pitch_yaw import build_pitch_yaw_model
    from servoelastic.stability.sweep import thinned_grid

    assert vehicle.flight is not None
    loops = {k: v for k, v in vehicle.control.items() if k in ("pitch", "yaw")}
    broken = model.state_names[-1].split("_", 1)[0]  # the broken loop's states come last
    out = {broken: margins}
    for other in loops:
        if other != broken and replace(loops[other], channel=broken) == loops[broken]:
            # the same loop in the other plane: breaking it with the first one closed is
            # the mirror image of breaking the first (a signed permutation of the states,
            # docs/spin.md, "What you get"), so its margins are the same numbers
            out[other] = margins
        elif other != broken:
            rebuilt = build_pitch_yaw_model(
                modes, aero, vehicle.flight, loops, broken=other, fins=flexible_fins(vehicle)
            )
            # named along the sweep grid as the broken loop's rows are (the nominal eigenpairs
            # solved once for the study, not one 201-point sweep from 0 Pa per row)
            out[other] = margin_study(
                rebuilt,
                margin_dynamic_pressures(grid),
                vehicle.requirements,
                naming_grid=thinned_grid(grid, NAMING_POINTS),
            )
    return dict(sorted(out.items()))


def mode_counts(vehicle: Vehicle, channel: str) -> tuple[int, ...]:
    """The elastic-mode counts of the channel's mode-convergence study (1 .. the case's)."""
    # roll converges in torsion modes, the planes in bending modes
    # (docs/theory.md, "Mode convergence")
    count = vehicle.analysis.torsion_modes if channel == "roll" else vehicle.analysis.bending_modes
    return tuple(range(1, count + 1))


def mode_builder(
    vehicle: Vehicle,
    modes: ModalResult,
    aero: AeroResult,
    channel: str,
    model: ChannelModel,
) -> Callable[[int], ChannelModel]:
    """A closure ``build(n)``: the channel's model with only the first ``n`` elastic modes.

    Bending modes for pitch and yaw, torsion modes for roll; the loop gain is the nominal
    model's. Truncation keeps the CG, so the aerodynamics are reused unchanged.
    """
    from servoelastic.model.build import channel_model

    def build(count: int) -> ChannelModel:
        if channel == "roll":
            truncated = modes.truncated(modes.n_bending, count)
        else:
            truncated = modes.truncated(count, modes.n_torsion)
        rebuilt = channel_model(vehicle, truncated, aero, channel)
        if model.loop is not None and rebuilt.loop is not None:
            rebuilt = rebuilt.with_gain(model.loop.gain)
        return rebuilt

    return build


def _channel_progress(progress: Progress, channel: str) -> Callable[[int, int], None]:
    def report(done: int, total: int) -> None:
        progress(f"{channel}: gain study and mode convergence", int(done), int(total))

    return report


__all__ = [
    "MARGIN_POINTS",
    "NAMING_POINTS",
    "margin_dynamic_pressures",
    "mirrored_run",
    "mode_builder",
    "mode_counts",
    "run_channel",
    "same_model",
]

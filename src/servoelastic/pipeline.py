"""The main job as one pure function: vehicle -> modes -> aerodynamics -> models -> stability.

``run_pipeline`` chains the numerical core and returns a frozen :class:`RunResult`; it
reads no files, writes nothing and plots nothing (the CLI and :mod:`servoelastic.report`
do that with the result). Heavy imports happen inside the function so that importing this
module stays cheap.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from types import MappingProxyType
from typing import TYPE_CHECKING

import numpy as np

from servoelastic.case.errors import CaseError
from servoelastic.vehicle import FloatArray, Vehicle

if TYPE_CHECKING:
    from servoelastic.aero.result import AeroResult
    from servoelastic.envelope import Envelope
    from servoelastic.margins.study import MarginStudy
    from servoelastic.model.channel import ChannelModel
    from servoelastic.spin import SpinVerdict
    from servoelastic.stability.analysis import ChannelStability
    from servoelastic.stability.crossings import Instability
    from servoelastic.stability.sweep import RootSweep
    from servoelastic.structure.modes import ModalResult
    from servoelastic.trajectory_result import TrajectoryResult

#: ``progress(task, done, total)``: ``task`` names the work (e.g. ``"pitch: gain study"``),
#: ``done`` of ``total`` steps are finished. The CLI draws a progress bar from it.
Progress = Callable[[str, int, int], None]

#: Dynamic pressures at which the margin study evaluates each loop (a subset of the sweep
#: grid: a frequency response per point costs far more than an eigenvalue problem).
MARGIN_POINTS = 21

#: Most points of the grid the margin rows are named along (the sweep grid, thinned by
#: :func:`servoelastic.stability.sweep.thinned_grid` beyond it): each gain row tracks its
#: own closed loop along it, so a 6,401-point grid at 65 states would cost minutes.
NAMING_POINTS = 401


@dataclass(frozen=True)
class ChannelRun:
    """One channel's results.

    Attributes
    ----------
    channel : str
        ``"pitch"``, ``"yaw"`` or ``"roll"``.
    model : ChannelModel
        The linear model at the nominal gain (closed loop when the channel has a loop).
    stability : ChannelStability
        Sweep, instabilities, restrained divergence, gain study, mode convergence.
    margins : MarginStudy or None
        Loop margins versus dynamic pressure; ``None`` without a loop.
    mirrored_from : str or None
        ``"pitch"`` when the channel's results are reused from the pitch plane (same
        matrices by symmetry), ``None`` when computed for this channel.
    loop_margins : mapping of str to MarginStudy or None
        ``pitch_yaw`` only: the margins of each loop (``"pitch"``, ``"yaw"``) broken with
        the other closed (``margins`` is the one ``model.loop`` breaks).
    """

    channel: str
    model: ChannelModel
    stability: ChannelStability
    margins: MarginStudy | None
    mirrored_from: str | None = None
    loop_margins: Mapping[str, MarginStudy] | None = None

    @property
    def has_loop(self) -> bool:
        """Whether the channel has a closed control loop."""
        return self.model.loop is not None

    @property
    def gain(self) -> float | None:
        """Nominal loop gain, or ``None`` without a loop."""
        return None if self.model.loop is None else float(self.model.loop.gain)

    @property
    def sweep(self) -> RootSweep:
        """The tracked roots over the dynamic-pressure grid at the nominal gain."""
        return self.stability.sweep

    @property
    def instabilities(self) -> tuple[Instability, ...]:
        """Every crossing of the imaginary axis in the sweep, by dynamic pressure."""
        return self.stability.instabilities

    @property
    def lowest_flutter(self) -> Instability | None:
        """The lowest flutter onset of the sweep, or ``None`` (none in the range)."""
        return self.stability.flutter_onset

    @property
    def lowest_divergence(self) -> Instability | None:
        """The lowest free-flight divergence onset of the sweep, or ``None``."""
        return self.stability.divergence_onset


@dataclass(frozen=True)
class RunResult:
    """Everything ``servoelastic run`` computes for one case.

    Attributes
    ----------
    vehicle : Vehicle
        The validated input.
    modes : ModalResult
        Free-free modes with the case's mode counts.
    aero : AeroResult
        Aerodynamics per unit dynamic pressure about the CG.
    dynamic_pressure : ndarray
        The sweep grid, Pa.
    channels : mapping of str to ChannelRun
        Per channel, in the order pitch, yaw, roll (those the vehicle has).
    gain_study_channel : str or None
        The channel whose gain was swept; ``None`` when no gain study ran.
    notes : tuple of str
        Plain-language remarks for the report (skipped studies and why, and every entry
        of ``warnings`` prefixed ``"aerodynamic validity: "``).
    warnings : tuple of str
        The aerodynamic-validity warnings raised while computing ``aero`` (a method used
        outside its range, :class:`~servoelastic.aero.ranges.AeroRangeWarning`), each once,
        then the spin warnings (:meth:`servoelastic.spin.SpinVerdict.warnings`).
    envelope : Envelope or None
        The matched-point envelope when the case has ``[analysis.envelope]``.
    trajectory : TrajectoryResult or None
        The analysis along the case's ``[trajectory]`` (``servoelastic.trajectory``).
    spin : SpinVerdict or None
        Gyroscopic stability, roll resonance, whirl onsets (non-zero ``flight.roll_rate``).
    """

    vehicle: Vehicle
    modes: ModalResult
    aero: AeroResult
    dynamic_pressure: FloatArray
    channels: Mapping[str, ChannelRun]
    gain_study_channel: str | None
    notes: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()
    envelope: Envelope | None = None
    trajectory: TrajectoryResult | None = None
    spin: SpinVerdict | None = None


def check_runnable(vehicle: Vehicle) -> None:
    """Raise :class:`CaseError` naming the section ``run`` needs but the case lacks."""
    if vehicle.flight is None:
        raise CaseError(
            "flight: required section [flight] is missing: `servoelastic run` needs the flight "
            "condition (mach, speed in m/s)"
        )
    if vehicle.aerodynamics is None:
        raise CaseError(
            "aerodynamics: required section [aerodynamics] is missing: `servoelastic run` "
            "needs the body and fin aerodynamics"
        )
    if vehicle.analysis.dynamic_pressure is None:
        raise CaseError(
            "analysis.dynamic_pressure: required key is missing: `servoelastic run` needs "
            "the sweep range { start, stop, points } in Pa"
        )
    sweep = vehicle.analysis.gain_sweep
    if sweep is not None and vehicle.control and sweep.channel not in vehicle.control:
        raise CaseError(
            f"analysis.gain_sweep.channel = {sweep.channel!r}: that channel has no control "
            f"loop (loops: {', '.join(sorted(vehicle.control))})"
        )


def margin_dynamic_pressures(grid: FloatArray, points: int = MARGIN_POINTS) -> FloatArray:
    """Evenly spaced dynamic pressures (Pa) over the sweep grid for the margin study."""
    return np.linspace(float(grid[0]), float(grid[-1]), min(points, grid.size))


def run_pipeline(vehicle: Vehicle, progress: Progress | None = None) -> RunResult:
    """Run the whole analysis of one case.

    Parameters
    ----------
    vehicle : Vehicle
        A validated case with ``flight``, ``aerodynamics`` and
        ``analysis.dynamic_pressure``.
    progress : callable, optional
        ``progress(task, done, total)`` called during the long studies (gain study,
        mode convergence).

    Returns
    -------
    RunResult

    Raises
    ------
    CaseError
        When a section the run needs is missing (see :func:`check_runnable`), or the
        modes, aerodynamics or model assembly reject the input (their ``ValueError``).
    """
    from threadpoolctl import threadpool_limits

    from servoelastic.aero.model import aerodynamics
    from servoelastic.model.build import channel_models
    from servoelastic.structure.modes import free_free_modes

    check_runnable(vehicle)
    flight, aero_input = vehicle.flight, vehicle.aerodynamics
    analysis = vehicle.analysis
    assert flight is not None and aero_input is not None  # check_runnable
    assert analysis.dynamic_pressure is not None
    grid = analysis.dynamic_pressure.values()

    # many small eigenvalue problems: BLAS threads only add overhead on shared cores
    with threadpool_limits(1):
        try:
            # these stages raise ValueError for inputs the case schema cannot judge alone
            # (more modes than the mesh holds, a channel without roll inertia, ...)
            modes = free_free_modes(
                vehicle.structure, analysis.bending_modes, analysis.torsion_modes
            )
            aero, aero_warnings = aerodynamics_with_warnings(
                lambda: aerodynamics(aero_input, flight, modes.cg_station)
            )
            models = channel_models(vehicle, modes, aero)
        except ValueError as exc:
            raise CaseError(str(exc)) from None
        notes = [f"aerodynamic validity: {message}" for message in aero_warnings]
        sweep = analysis.gain_sweep
        if not vehicle.control:
            notes.append("gain study skipped: the case has no control loop")
        elif sweep is None:
            notes.append("gain study skipped: the case has no analysis.gain_sweep")
        study_channel = sweep.channel if sweep is not None and vehicle.control else None
        if study_channel in ("pitch", "yaw") and "pitch_yaw" in models:
            study_channel = "pitch_yaw"  # spin couples the planes: that loop's break is swept

        channels: dict[str, ChannelRun] = {}
        for name, model in models.items():
            source = channels.get(model.mirrored_from or "")
            if source is not None and name != study_channel and same_model(source.model, model):
                # a mirrored plane with the same loop has its source's roots: reuse them
                channels[name] = _mirrored(source, model)
                continue
            channels[name] = _run_channel(
                vehicle,
                modes,
                aero,
                model,
                grid,
                gains=sweep.values if sweep is not None and name == study_channel else None,
                progress=progress,
            )
        spin = None
        if "pitch_yaw" in models:
            from servoelastic.spin import vehicle_spin_verdict

            spin = vehicle_spin_verdict(vehicle, modes, models["pitch_yaw"])
            notes.extend(f"spin: {message}" for message in spin.warnings())
    envelope = run_envelope(vehicle, modes, progress)
    # after the fixed-condition run: the same analysis at each trajectory point
    from servoelastic.trajectory import run_trajectory

    trajectory = None if vehicle.trajectory is None else run_trajectory(vehicle, progress)
    return RunResult(
        vehicle=vehicle,
        modes=modes,
        aero=aero,
        dynamic_pressure=grid,
        channels=MappingProxyType(channels),  # read-only: the result is frozen data
        gain_study_channel=study_channel,
        notes=tuple(notes),
        warnings=aero_warnings + (() if spin is None else spin.warnings()),
        envelope=envelope,
        trajectory=trajectory,
        spin=spin,
    )


def aerodynamics_with_warnings(
    compute: Callable[[], AeroResult],
) -> tuple[AeroResult, tuple[str, ...]]:
    """``compute()`` with its aerodynamic-validity warnings returned as data, each once,
    in the order raised (other warnings pass on unchanged)."""
    # the range warnings are results (the report and results.json state them), not
    # messages for stderr: record them, each once, in the order raised
    import warnings

    from servoelastic.aero.ranges import AeroRangeWarning

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", AeroRangeWarning)
        aero = compute()
    messages = [str(w.message) for w in caught if issubclass(w.category, AeroRangeWarning)]
    for other in caught:
        if not issubclass(other.category, AeroRangeWarning):  # not ours: pass it on
            warnings.warn_explicit(
                other.message, other.category, other.filename, other.lineno, source=other.source
            )
    return aero, tuple(dict.fromkeys(messages))


def run_envelope(
    vehicle: Vehicle, modes: ModalResult, progress: Progress | None = None
) -> Envelope | None:
    """The matched-point envelope of ``[analysis.envelope]`` (``None`` without one)."""
    from threadpoolctl import threadpool_limits

    from servoelastic.envelope import envelope_analysis

    if vehicle.analysis.envelope is None:
        return None

    def report(done: int, total: int) -> None:
        if progress is not None:
            progress("envelope: matched-point Mach sweep", done, total)

    with threadpool_limits(1):
        try:
            return envelope_analysis(vehicle, modes, progress=report)
        except ValueError as exc:
            raise CaseError(str(exc)) from None


def same_model(a: ChannelModel, b: ChannelModel) -> bool:
    """Whether two channel models have the same matrices, loop-break matrices and gain
    (so one's roots, crossings and margins are the other's)."""
    # the loop-break matrices too: the margins are computed from them
    same = np.array_equal(a.A0, b.A0) and np.array_equal(a.A1, b.A1)
    if a.loop is None or b.loop is None:
        return bool(same and a.loop is None and b.loop is None)
    return bool(
        same
        and a.loop.gain == b.loop.gain
        and np.array_equal(a.loop.B, b.loop.B)
        and np.array_equal(a.loop.C, b.loop.C)
    )


def _mirrored(source: ChannelRun, model: ChannelModel) -> ChannelRun:
    # the gain study belongs to the swept channel only (its loop gain was varied)
    return ChannelRun(
        channel=model.channel,
        model=model,
        stability=replace(source.stability, gain_study=None),
        margins=source.margins,
        mirrored_from=model.mirrored_from,
    )


def _run_channel(
    vehicle: Vehicle,
    modes: ModalResult,
    aero: AeroResult,
    model: ChannelModel,
    grid: FloatArray,
    gains: tuple[float, ...] | None,
    progress: Progress | None,
) -> ChannelRun:
    from servoelastic.margins.study import margin_study
    from servoelastic.stability.analysis import analyse_channel

    channel = model.channel
    counts = _mode_counts(vehicle, channel)
    keep_roots = vehicle.analysis.save_roots == "all"
    report = None if progress is None else _channel_progress(progress, channel)
    stability = analyse_channel(
        model,
        grid,
        gains=None if gains is None or model.loop is None else gains,
        build_for_modes=mode_builder(vehicle, modes, aero, channel, model),
        mode_counts=counts,
        keep_roots=keep_roots,
        progress=report,
    )
    margins = None
    if model.loop is not None:
        task = f"{channel}: loop margins"
        if progress is not None:
            progress(task, 0, 1)
        from servoelastic.stability.sweep import thinned_grid

        margins = margin_study(
            model,
            margin_dynamic_pressures(grid),
            vehicle.requirements,
            naming_grid=thinned_grid(grid, NAMING_POINTS),
        )
        if progress is not None:
            progress(task, 1, 1)
    loop_margins = None
    if channel == "pitch_yaw" and margins is not None:
        loop_margins = _each_loop_margins(vehicle, modes, aero, model, margins, grid)
    return ChannelRun(
        channel=channel,
        model=model,
        stability=stability,
        margins=margins,
        loop_margins=loop_margins,
    )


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
    from servoelastic.model.pitch_yaw import build_pitch_yaw_model

    assert vehicle.flight is not None
    loops = {k: v for k, v in vehicle.control.items() if k in ("pitch", "yaw")}
    broken = model.state_names[-1].split("_", 1)[0]  # the broken loop's states come last
    out = {broken: margins}
    for other in loops:
        if other != broken:
            rebuilt = build_pitch_yaw_model(modes, aero, vehicle.flight, loops, broken=other)
            out[other] = margin_study(rebuilt, margin_dynamic_pressures(grid), vehicle.requirements)
    return dict(sorted(out.items()))


def _mode_counts(vehicle: Vehicle, channel: str) -> tuple[int, ...]:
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
    "ChannelRun",
    "Progress",
    "RunResult",
    "aerodynamics_with_warnings",
    "check_runnable",
    "margin_dynamic_pressures",
    "mode_builder",
    "run_envelope",
    "run_pipeline",
    "same_model",
]

"""The main job as one pure function: vehicle -> modes -> aerodynamics -> models -> stability.

``run_pipeline`` chains the numerical core and returns a frozen :class:`RunResult`; it
reads no files, writes nothing and plots nothing (the CLI and :mod:`servoelastic.report`
do that with the result). Each numerical stage (modes, aerodynamics, model, sweep,
margins, envelope, trajectory) runs inside a guard (:func:`servoelastic.case.guards.stage`)
so that a failed or non-finite computation becomes one :class:`CaseError` line naming the
case fields it came from. Heavy imports happen inside the function so that importing this
module stays cheap. The results live in :mod:`servoelastic.analysis.channel_result`, the per-channel
runner in :mod:`servoelastic.analysis.channel`; both are re-exported here.
"""

from __future__ import annotations

from types import MappingProxyType
from typing import TYPE_CHECKING

from servoelastic.aero.ranges import aerodynamics_with_warnings
from servoelastic.analysis.channel import (
    MARGIN_POINTS,
    NAMING_POINTS,
    margin_dynamic_pressures,
    mirrored_run,
    mode_builder,
    mode_counts,
    run_channel,
    same_model,
)
from servoelastic.analysis.channel_result import ChannelRun, Progress
from servoelastic.errors import CaseError
from servoelastic.job.result import RunResult
from servoelastic.vehicle import Vehicle

if TYPE_CHECKING:
    from servoelastic.analysis.fins import FinSetAnalysis
    from servoelastic.analysis.response import ResponseAnalysis
    from servoelastic.flight.envelope import Envelope
    from servoelastic.flight.trajectory_result import TrajectoryResult
    from servoelastic.response.wind import WindLoads
    from servoelastic.structure.modes import ModalResult

#: The old private name (benchmarks/bench_envelope.py imports it).
_mode_counts = mode_counts


def check_runnable(vehicle: Vehicle) -> None:
    """Raise :class:`CaseError` naming the section ``run`` needs but the case lacks, or
    the part of the request above the work limits (``case.budget.check_budget``)."""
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
    if (
        sweep is not None
        and vehicle.control
        and sweep.channel not in vehicle.control
        and sweep.channel not in vehicle.disabled_loops  # skipped with a note
    ):
        raise CaseError(
            f"analysis.gain_sweep.channel = {sweep.channel!r}: that channel has no control "
            f"loop (loops: {', '.join(sorted(vehicle.control))})"
        )
    from servoelastic.case.budget import check_budget

    check_budget(vehicle)


def run_pipeline(vehicle: Vehicle, progress: Progress | None = None) -> RunResult:
    """Run the whole analysis of one case.

    Parameters
    ----------
    vehicle : Vehicle
        A validated case with ``flight``, ``aerodynamics`` and
        ``analysis.dynamic_pressure``.
    progress : callable, optional
        ``progress(task, done, total)`` called during the long studies (gain study,
        mode convergence, margins, envelope, trajectory).

    Returns
    -------
    RunResult

    Raises
    ------
    CaseError
        When a section the run needs is missing or the request is above the work limits
        (see :func:`check_runnable`), or a numerical stage rejects the input or fails
        (one line naming the case fields, :mod:`servoelastic.case.guards`).
    """
    from threadpoolctl import threadpool_limits

    from servoelastic.aero.model import aerodynamics
    from servoelastic.case.guards import AERO_UNDEFINED, check_result, stage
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
        # these stages raise ValueError for inputs the case schema cannot judge alone
        # (more modes than the mesh holds, a channel without roll inertia, ...)
        with stage("modes"):
            modes = free_free_modes(
                vehicle.structure, analysis.bending_modes, analysis.torsion_modes
            )
            check_result("modes", "a mass property, modal frequency or shape", modes)
        with stage("aerodynamics"):
            aero, aero_warnings = aerodynamics_with_warnings(
                lambda: aerodynamics(aero_input, flight, modes.cg_station)
            )
            check_result("aerodynamics", "an aerodynamic coefficient", aero, AERO_UNDEFINED)
        with stage("model"):
            models = channel_models(vehicle, modes, aero)
            for model in models.values():
                check_result("model", f"the {model.channel} model matrix", model)
        notes = [f"aerodynamic validity: {message}" for message in aero_warnings]
        sweep = analysis.gain_sweep
        if not vehicle.control:
            notes.append("gain study skipped: the case has no control loop")
        elif sweep is None:
            notes.append("gain study skipped: the case has no analysis.gain_sweep")
        elif sweep.channel not in vehicle.control:  # check_runnable: a disabled loop
            notes.append(
                f"gain study skipped: the {sweep.channel} loop is switched off (enabled = "
                f"false), analysis.gain_sweep.channel = {sweep.channel!r} has no loop to vary"
            )
        study_channel = (
            sweep.channel if sweep is not None and sweep.channel in vehicle.control else None
        )
        if study_channel in ("pitch", "yaw") and "pitch_yaw" in models:
            study_channel = "pitch_yaw"  # spin couples the planes: that loop's break is swept

        channels: dict[str, ChannelRun] = {}
        for name, model in models.items():
            source = channels.get(model.mirrored_from or "")
            if source is not None and name != study_channel and same_model(source.model, model):
                # a mirrored plane with the same loop has its source's roots: reuse them
                channels[name] = mirrored_run(source, model)
                continue
            channels[name] = run_channel(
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
            from servoelastic.flight.spin import vehicle_spin_verdict

            with stage("model"):
                spin = vehicle_spin_verdict(vehicle, modes, models["pitch_yaw"])
            notes.extend(f"spin: {message}" for message in spin.warnings())
        fins = run_fins(vehicle)
        notes.extend(f"fin set {a.fin_set.name!r}: {w}" for a in fins for w in a.flutter.warnings)
        response = run_response(vehicle)
        if response is not None:
            notes.extend(f"response: {w}" for w in response.warnings)
        from servoelastic.analysis.response import analyse_turbulence

        turbulence = analyse_turbulence(vehicle)
    envelope = run_envelope(vehicle, modes, progress, fins)
    # after the fixed-condition run: the same analysis at each trajectory point
    from servoelastic.flight.trajectory import run_trajectory

    trajectory = None
    if vehicle.trajectory is not None:
        with stage("trajectory"):
            trajectory = run_trajectory(vehicle, progress)
        if fins:
            trajectory = _with_fins(vehicle, trajectory, fins)
        notes.extend(f"trajectory: {note}" for note in trajectory.notes)
    wind = run_wind(vehicle)
    if wind is not None:
        notes.extend(f"wind loads: {w}" for w in wind.warnings)
    from servoelastic.job.fin_range import coupled_fin_range_warnings, coupled_fin_spin_warnings

    fin_range = coupled_fin_range_warnings(vehicle, envelope, trajectory)
    fin_range += coupled_fin_spin_warnings(vehicle, fins, trajectory)
    notes.extend(fin_range)
    return RunResult(
        vehicle=vehicle,
        modes=modes,
        aero=aero,
        dynamic_pressure=grid,
        channels=MappingProxyType(channels),  # read-only: the result is frozen data
        gain_study_channel=study_channel,
        notes=tuple(notes),
        warnings=aero_warnings + (() if spin is None else spin.warnings()) + fin_range,
        envelope=envelope,
        trajectory=trajectory,
        spin=spin,
        fins=fins,
        response=response,
        turbulence=turbulence,
        wind=wind,
    )


def run_response(vehicle: Vehicle) -> ResponseAnalysis | None:
    """The time responses to the case's ``[[response.gust]]`` and ``[[response.command]]``
    (docs/loads.md), as ``servoelastic response`` computes them; None without any."""
    spec = vehicle.response
    if spec is None or not (spec.gusts or spec.commands):
        return None
    from servoelastic.analysis.response import analyse_response

    return analyse_response(vehicle)


def run_wind(vehicle: Vehicle) -> WindLoads | None:
    """The q-alpha loads of ``[response.wind]`` along ``[trajectory]`` (docs/loads.md), as
    ``servoelastic response`` computes them; None without a wind profile."""
    spec = vehicle.response
    if spec is None or spec.wind is None or vehicle.trajectory is None:
        return None
    from servoelastic.flight.wind_loads import analyse_wind

    return analyse_wind(vehicle)


def run_fins(vehicle: Vehicle) -> tuple[FinSetAnalysis, ...]:
    """Every flexible fin set on its own at the ``[flight]`` condition (docs/fins.md), as
    ``servoelastic fins`` computes it (quasi-steady linear theory); empty when every fin is
    rigid. A failure becomes one line naming the fin set's plate (the ``fins`` guard)."""
    from servoelastic.analysis.fins import analyse_fin_sets, flexible_fin_sets
    from servoelastic.case.guards import stage

    if not flexible_fin_sets(vehicle):
        return ()
    with stage("fins"):
        return analyse_fin_sets(vehicle)


def _with_fins(
    vehicle: Vehicle, trajectory: TrajectoryResult, fins: tuple[FinSetAnalysis, ...]
) -> TrajectoryResult:
    # the fin sets along the flight, with the fixed condition's plate modes (computed once)
    from dataclasses import replace

    from threadpoolctl import threadpool_limits

    from servoelastic.case.guards import stage
    from servoelastic.flight.trajectory_fins import fin_histories

    with threadpool_limits(1), stage("fins"):
        found = fin_histories(vehicle, fins, trajectory.history, trajectory.indices)
    return replace(trajectory, fins=found)


def run_envelope(
    vehicle: Vehicle,
    modes: ModalResult,
    progress: Progress | None = None,
    fins: tuple[FinSetAnalysis, ...] = (),
) -> Envelope | None:
    """The matched-point envelope of ``[analysis.envelope]`` (``None`` without one), with
    each flexible fin set of ``fins`` matched too (its modes reused).

    A numerical failure at some Mach becomes one line naming ``analysis.envelope``.
    """
    from threadpoolctl import threadpool_limits

    from servoelastic.case.guards import stage
    from servoelastic.flight.envelope import envelope_analysis

    if vehicle.analysis.envelope is None:
        return None

    def report(done: int, total: int) -> None:
        if progress is not None:
            progress("envelope: matched-point Mach sweep", done, total)

    with threadpool_limits(1), stage("envelope"):
        return envelope_analysis(vehicle, modes, progress=report, fins=fins)


__all__ = [
    "MARGIN_POINTS",
    "NAMING_POINTS",
    "ChannelRun",
    "Progress",
    "RunResult",
    "aerodynamics_with_warnings",
    "check_runnable",
    "margin_dynamic_pressures",
    "mode_builder",
    "run_envelope",
    "run_fins",
    "run_pipeline",
    "run_response",
    "run_wind",
    "same_model",
]

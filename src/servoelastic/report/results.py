"""``results.json``: the run as a JSON-ready dict, and its JSON Schema.

Keys are documented in ``docs/results.md`` and checked by ``results.schema.json`` (shipped
beside this module). Keys may be added, never renamed. Values are SI (Pa, Hz, rad/s, m, kg);
``None`` (JSON ``null``) means "none in the range" or "not studied".
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from importlib import resources
from typing import Any

import numpy as np

from servoelastic._version import __version__
from servoelastic.job.pipeline import ChannelRun, RunResult
from servoelastic.vehicle import Vehicle

#: Bumped only on an incompatible change (a removed or renamed key), which we avoid.
SCHEMA_VERSION = 1


@dataclass(frozen=True)
class CaseSource:
    """Where a run's case came from, for the record.

    Attributes
    ----------
    file : str or None
        The case file path as given (``None`` for the bundled example).
    overrides : tuple of str
        The ``--set dotted.key=value`` strings, in order.
    """

    file: str | None
    overrides: tuple[str, ...] = ()


def results_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of ``results.json``."""
    text = (resources.files("servoelastic.report") / "results.schema.json").read_text("utf-8")
    schema: dict[str, Any] = json.loads(text)
    return schema


def results_dict(
    result: RunResult, source: CaseSource, files: Sequence[str] = ()
) -> dict[str, Any]:
    """The whole run as plain JSON-ready data.

    Parameters
    ----------
    result : RunResult
        The pipeline's result.
    source : CaseSource
        Case file and overrides as the user gave them.
    files : sequence of str
        Names of the files written beside ``results.json``.

    Returns
    -------
    dict
        See ``docs/results.md``; floats are SI, ``None`` where a value does not exist.
    """
    from servoelastic.aero.summary import aero_summary
    from servoelastic.job.verdict import verdict
    from servoelastic.structure.summary import modal_summary

    vehicle = result.vehicle
    return {
        "schema_version": SCHEMA_VERSION,
        "servoelastic_version": __version__,
        "case": _case(vehicle, source),
        "verdict": verdict(result).to_dict(),
        "flight": _flight(vehicle),
        "analysis": _analysis(vehicle),
        "structure": modal_summary(result.modes),
        "aerodynamics": aero_summary(result.aero),
        "channels": {name: channel_dict(run) for name, run in result.channels.items()},
        "gain_study_channel": result.gain_study_channel,
        "spin": None if result.spin is None else result.spin.to_dict(),
        "notes": list(result.notes),
        "files": sorted(files),
        "envelope": None if result.envelope is None else result.envelope.to_list(),
        "trajectory": None if result.trajectory is None else result.trajectory.to_dict(),
        "propulsion": _propulsion(result),
        "fins": _fins(result),
        "response": _response(result),
    }


def _response(result: RunResult) -> dict[str, Any] | None:
    """``results.json["response"]``: ``servoelastic response --json`` of the run's case
    (None without gusts, commands, turbulence or a wind profile)."""
    if result.response is None and result.turbulence is None and result.wind is None:
        return None
    from servoelastic.report.response_json import full_document

    return full_document(result.response, result.turbulence, result.wind)


def _fins(result: RunResult) -> dict[str, Any] | None:
    """``results.json["fins"]``: ``servoelastic fins --json`` of the run's case (None when
    every fin is rigid)."""
    if not result.fins:
        return None
    from servoelastic.analysis.fins_summary import fins_summary

    flight = result.vehicle.flight
    assert flight is not None  # run_pipeline checked it
    return fins_summary(flight.mach, flight.speed, result.fins)


def _propulsion(result: RunResult) -> dict[str, Any] | None:
    """``results.json["propulsion"]``: the fixed condition's thrust (N, m) and the loaded
    bending modes beside the unloaded ones; None without ``[propulsion]``."""
    propulsion = result.vehicle.propulsion
    if propulsion is None:
        return None
    from servoelastic.propulsion.summary import loaded_modes_summary

    loaded = loaded_modes_summary(result.vehicle.structure, propulsion, result.modes)
    return {
        "thrust": propulsion.thrust,
        "nozzle_station": propulsion.nozzle_station,
        "follower": propulsion.follower,
        "drag": propulsion.drag,
        "drag_distribution": propulsion.drag_distribution,
        "gimbals": [
            {"channels": list(g.channels), "station": g.station} for g in propulsion.gimbals
        ],
        "time": propulsion.time,
        "curve": None
        if propulsion.thrust_curve is None
        else [list(row) for row in propulsion.thrust_curve],
        "loaded_modes": loaded["modes"],
    }


def _case(vehicle: Vehicle, source: CaseSource) -> dict[str, Any]:
    return {
        "name": vehicle.name,
        "description": vehicle.description,
        "file": source.file,
        "bundled": source.file is None,
        "overrides": list(source.overrides),
    }


def _flight(vehicle: Vehicle) -> dict[str, Any]:
    flight = vehicle.flight
    assert flight is not None  # run_pipeline checked it
    return {
        "mach": flight.mach,
        "speed": flight.speed,
        "altitude": flight.altitude,
        "dynamic_pressure": flight.dynamic_pressure,
        "temperature_offset": vehicle.temperature_offset,
        "roll_rate": flight.roll_rate,
    }


def _analysis(vehicle: Vehicle) -> dict[str, Any]:
    analysis = vehicle.analysis
    dp = analysis.dynamic_pressure
    assert dp is not None  # run_pipeline checked it
    sweep = analysis.gain_sweep
    return {
        "bending_modes": analysis.bending_modes,
        "torsion_modes": analysis.torsion_modes,
        "dynamic_pressure": {"start": dp.start, "stop": dp.stop, "points": dp.points},
        "gain_sweep": None
        if sweep is None
        else {"channel": sweep.channel, "values": list(sweep.values)},
        "save_roots": analysis.save_roots,
    }


def channel_dict(run: ChannelRun) -> dict[str, Any]:
    """One channel's entry in ``results.json["channels"]``."""
    stability = run.stability
    sweep = stability.sweep
    flutter = stability.flutter_onset
    divergence = stability.divergence_onset
    gain_study = stability.gain_study
    convergence = stability.mode_convergence
    return {
        "channel": run.channel,
        "mirrored_from": run.mirrored_from,
        "has_loop": run.has_loop,
        "gain": run.gain,
        "states": list(run.model.state_names),
        "branches": list(sweep.branch_labels),
        "structural_zero_branches": [
            label
            for label, fixed in zip(sweep.branch_labels, sweep.structural, strict=True)
            if fixed
        ],
        "instabilities": [_instability(i) for i in stability.instabilities],
        "unstable_at_start": list(sweep.unstable_at_start),
        "flutter_dynamic_pressure": None if flutter is None else flutter.dynamic_pressure,
        "flutter_frequency_hz": None if flutter is None else flutter.frequency_hz,
        "flutter_branch": None if flutter is None else flutter.branch,
        "divergence_dynamic_pressure": None if divergence is None else divergence.dynamic_pressure,
        "divergence_branch": None if divergence is None else divergence.branch,
        "restrained_divergence_dynamic_pressure": _opt(
            stability.restrained_divergence_dynamic_pressure
        ),
        "gain_study": None if gain_study is None else gain_study.to_dict(),
        "mode_convergence": None if convergence is None else convergence.to_dict(),
        "margins": None if run.margins is None else run.margins.to_dict(),
        **(
            {}
            if run.loop_margins is None
            else {"loop_margins": {k: m.to_dict() for k, m in run.loop_margins.items()}}
        ),
    }


def _instability(item: Any) -> dict[str, Any]:
    entry = dict(item.to_dict())
    return {
        "kind": str(entry["kind"]),
        "onset": bool(entry["onset"]),
        "dynamic_pressure": float(entry["dynamic_pressure"]),
        "frequency_hz": float(entry["frequency_hz"]),
        "branch": str(entry["branch"]),
        **{k: v for k, v in entry.items() if k not in _INSTABILITY_KEYS},
    }


_INSTABILITY_KEYS = ("kind", "onset", "dynamic_pressure", "frequency_hz", "branch")


def _opt(value: float | None) -> float | None:
    if value is None or not np.isfinite(value):
        return None
    return float(value)


__all__ = ["SCHEMA_VERSION", "CaseSource", "channel_dict", "results_dict", "results_schema"]

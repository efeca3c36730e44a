"""The JSON document of the time responses (``servoelastic response --json`` and
``results.json["response"]``), its CSV files, from a
:class:`~servoelastic.analysis.response.ResponseAnalysis` (docs/loads.md, "JSON").

The document has exactly the keys ``time`` (s), ``inputs``, ``outputs``, ``loads`` and
``peaks``; each of the last four carries the ``units`` of its own quantities.
"""

from __future__ import annotations

import csv
from dataclasses import asdict
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from servoelastic.analysis.response import ResponseAnalysis, TurbulenceAnalysis
    from servoelastic.response.peaks import LoadEnvelope
    from servoelastic.response.wind import WindLoads

#: Standard gravity, m/s^2 (the load factor's unit).
STANDARD_GRAVITY = 9.80665

#: Most time samples of each history in the JSON document (``results.json["response"]``):
#: every k-th sample of the full-rate response, ``k = ceil((T - 1) / 400)``. The peaks,
#: the envelope and the margins are from the full rate; the CSVs hold every sample.
MAX_JSON_SAMPLES = 401

#: CSV files written by ``servoelastic response --out DIR`` (and ``run``).
HISTORY_CSV = "response.csv"
MOMENT_CSV = "response_bending_moment.csv"
SHEAR_CSV = "response_shear_force.csv"
ENVELOPE_CSV = "response_envelope.csv"

INPUT_UNITS = {
    "gust_velocity": "m/s (at the nose tip, all gusts summed)",
    "reference": "rad/s (loop reference e, at the actuator command: u = gain (e + z))",
    "dynamic_pressure": "Pa",
    "speed": "m/s",
    "time_step": "s",
    "duration": "s",
    "fastest_frequency": "Hz",
    "samples": "1 (the full-rate response's samples, all in the CSVs)",
    "stored_every": "1 (the histories here keep every k-th sample)",
}

OUTPUT_UNITS = {
    "alpha": "rad",
    "q": "rad/s",
    "zeta_i": "1 (modal coordinate; shapes max |phi| = 1 m)",
    "zeta_dot_i": "1/s",
    "sensed_rate": "rad/s",
    "deflection": "rad",
    "deflection_rate": "rad/s",
    "normal_acceleration": "m/s^2 (CG, lift sense)",
    "pitch_acceleration": "rad/s^2 (nose up)",
    "load_factor": "g (9.80665 m/s^2)",
}

LOAD_UNITS = {
    "stations": "m",
    "bending_moment": "N m (time x stations)",
    "shear_force": "N (time x stations)",
    "envelope": "N m or N; times in s",
    "bending_capacity": "N m",
    "bending_utilisation": "1 (max_t |M| / capacity)",
    "margin_of_safety": "1 (capacity / max_t |M| - 1)",
}


#: The yaw and roll responses' own names and units (docs/loads.md, "Yaw and roll commands").
CHANNEL_UNITS = {
    "beta": "rad (sideslip)",
    "r": "rad/s (yaw rate)",
    "eta_i": "1 (modal coordinate in the yaw plane)",
    "eta_dot_i": "1/s",
    "lateral_acceleration": "m/s^2 (CG, side-force sense)",
    "yaw_acceleration": "rad/s^2",
    "p": "rad/s (roll rate)",
    "gamma_i": "1 (torsion modal coordinate)",
    "gamma_dot_i": "1/s",
    "roll_acceleration": "rad/s^2",
}

#: Each channel's names of the two rigid accelerations.
ACCELERATIONS = {
    "pitch": ("normal_acceleration", "pitch_acceleration"),
    "yaw": ("lateral_acceleration", "yaw_acceleration"),
}


def output_units(channel: str) -> dict[str, str]:
    """The unit of each output of a ``channel`` response (``"pitch"``, ``"yaw"``, ``"roll"``)."""
    loop = {k: OUTPUT_UNITS[k] for k in ("sensed_rate", "deflection", "deflection_rate")}
    if channel == "pitch":
        return dict(OUTPUT_UNITS)
    if channel == "yaw":
        names = ("beta", "r", "eta_i", "eta_dot_i", "lateral_acceleration", "yaw_acceleration")
        units = {k: CHANNEL_UNITS[k] for k in names}
        return {**units, **loop, "load_factor": "g (lateral, 9.80665 m/s^2)"}
    roll = ("p", "gamma_i", "gamma_dot_i", "roll_acceleration")
    return {**{k: CHANNEL_UNITS[k] for k in roll}, **loop}


def output_series(analysis: ResponseAnalysis) -> dict[str, np.ndarray]:
    """The time histories by name: the airframe's states, gyro, actuator, accelerations
    (for roll: ``p``, the torsion coordinates, gyro, actuator, ``roll_acceleration``)."""
    r = analysis.events.response
    series: dict[str, np.ndarray] = {}
    roll = analysis.channel == "roll"
    n_air = 1 + 2 * sum(n.startswith("gamma_dot_") for n in r.state_names) if roll else 0
    n_air = n_air or 2 + 2 * analysis.bending_modes
    for k, name in enumerate(r.state_names[:n_air]):
        series[name] = r.states[:, k]
    for name in ("sensed_rate", "deflection", "deflection_rate"):
        value = getattr(r, name)
        if value is not None:
            series[name] = value
    if roll:
        series["roll_acceleration"] = r.state_derivatives[:, 0]
        return series
    normal, angular = ACCELERATIONS[analysis.channel]
    series[normal] = r.normal_acceleration
    series[angular] = r.pitch_acceleration
    series["load_factor"] = r.normal_acceleration / STANDARD_GRAVITY
    return series


def output_unit(name: str, channel: str = "pitch") -> str:
    """The short unit of output ``name`` (``zeta_3 -> "1"``, ``q -> "rad/s"``)."""
    units = output_units(channel)
    head = name.rstrip("0123456789")
    for family in (head + "i", name):
        if family in units:
            return units[family].split(" ")[0]
    raise KeyError(name)


def _envelope(env: LoadEnvelope) -> dict[str, Any]:
    return {
        "maximum": env.maximum,
        "minimum": env.minimum,
        "time_of_maximum": env.time_of_maximum,
        "time_of_minimum": env.time_of_minimum,
    }


def _peak(value: float, time: float, station: float | None = None) -> dict[str, Any]:
    out: dict[str, Any] = {"value": value, "time": time}
    if station is not None:
        out["station"] = station
    return out


def stored_samples(count: int, most: int = MAX_JSON_SAMPLES) -> np.ndarray:
    """Indices of the samples the JSON keeps of ``count``: every ``k``-th from the first,
    ``k = ceil((count - 1) / (most - 1))`` (all of them when ``count <= most``)."""
    stride = max(1, -(-(count - 1) // (most - 1)))
    return np.arange(0, count, stride)


def response_document(analysis: ResponseAnalysis) -> dict[str, Any]:
    """The document ``{"time", "inputs", "outputs", "loads", "peaks"}``: plain lists and
    floats, non-finite values (a margin where the moment is zero) as None.

    The histories (``time``, ``inputs.gust_velocity`` and ``reference``, ``outputs.<name>``,
    ``loads.bending_moment`` and ``shear_force``) keep the samples of :func:`stored_samples`
    (at most :data:`MAX_JSON_SAMPLES`); ``peaks``, the envelopes and the margins are from
    every sample."""
    from servoelastic.response.peaks import peak, peak_load

    events = analysis.events
    r = events.response
    t = r.time
    keep = stored_samples(t.size)
    series = output_series(analysis)
    inputs = {
        "gust_velocity": events.gust_velocity[keep],
        "reference": events.reference[keep],
        "gusts": [asdict(g) for g in events.gusts],
        "commands": [asdict(c) for c in events.commands],
        "channel": analysis.channel,
        "dynamic_pressure": events.dynamic_pressure,
        "speed": events.speed,
        "time_step": events.time_step,
        "duration": events.duration,
        "automatic_time_step": events.automatic_time_step,
        "automatic_duration": events.automatic_duration,
        "fastest_frequency": events.fastest_frequency,
        "bending_modes": analysis.bending_modes,
        "samples": t.size,
        "stored_every": int(keep[1] - keep[0]) if keep.size > 1 else 1,
        "units": INPUT_UNITS,
    }
    stored = {name: values[keep] for name, values in series.items()}
    units = output_units(analysis.channel)
    outputs: dict[str, Any] = {**stored, "units": units, "warnings": analysis.warnings}
    margin = analysis.margin_of_safety
    worst = None
    if margin is not None and analysis.bending_utilisation is not None:
        j = int(np.argmax(analysis.bending_utilisation))
        env = analysis.moment_envelope
        upper = env.maximum[j] >= -env.minimum[j]
        when = env.time_of_maximum[j] if upper else env.time_of_minimum[j]
        worst = {"value": margin[j], "station": r.stations[j], "time": when}
    loads = {
        "stations": r.stations,
        "bending_moment": r.bending_moment[keep],
        "shear_force": r.shear_force[keep],
        "bending_moment_envelope": _envelope(analysis.moment_envelope),
        "shear_force_envelope": _envelope(analysis.shear_envelope),
        "bending_capacity": analysis.bending_capacity,
        "bending_utilisation": analysis.bending_utilisation,
        "margin_of_safety": margin,
        "minimum_margin_of_safety": worst,
        "units": LOAD_UNITS,
    }
    peaks: dict[str, Any] = {}
    for kind, values in (("bending_moment", r.bending_moment), ("shear_force", r.shear_force)):
        p = peak_load(values, t, r.stations)
        peaks[kind] = _peak(p.value, p.time, p.station)
    for name, values in series.items():
        p = peak(values, t)
        peaks[name] = _peak(p.value, p.time)
    peaks["units"] = {"value": "the quantity's unit", "time": "s", "station": "m"}
    doc = {"time": t[keep], "inputs": inputs, "outputs": outputs, "loads": loads, "peaks": peaks}
    return _plain(doc)


def full_document(
    analysis: ResponseAnalysis | None,
    turbulence: TurbulenceAnalysis | None,
    wind: WindLoads | None = None,
) -> dict[str, Any]:
    """The time response's document (:func:`response_document`) with, when the case has
    ``[response.turbulence]``, the key ``turbulence``
    (:func:`servoelastic.report.turbulence_json.turbulence_document`) and, with
    ``[response.wind]``, the key ``wind`` (:func:`servoelastic.report.wind_json.wind_document`)."""
    from servoelastic.report.turbulence_json import turbulence_document

    doc = {} if analysis is None else response_document(analysis)
    if turbulence is not None:
        doc["turbulence"] = _plain(turbulence_document(turbulence))
    if wind is not None:
        from servoelastic.report.wind_json import wind_document

        doc["wind"] = _plain(wind_document(wind))
    return doc


def _plain(data: Any) -> Any:
    """Arrays as lists and numpy scalars as floats, non-finite floats as None."""
    if isinstance(data, dict):
        return {k: _plain(v) for k, v in data.items()}
    if isinstance(data, list | tuple):
        return [_plain(v) for v in data]
    if isinstance(data, np.ndarray):
        return _plain(data.tolist())
    if isinstance(data, np.bool_):
        return bool(data)
    if isinstance(data, float | np.floating):
        return float(data) if np.isfinite(data) else None
    if isinstance(data, np.integer):
        return int(data)
    return data


def _fmt(value: float) -> str:
    return repr(float(value))


def write_response_csvs(directory: Path, analysis: ResponseAnalysis) -> list[Path]:
    """Write the CSV files into ``directory`` (which exists); return their paths.

    ``response.csv``: time (s), the inputs and every output history, units in the header.
    ``response_bending_moment.csv``, ``response_shear_force.csv``: time x stations (N m, N).
    ``response_envelope.csv``: per station the envelope of both and the margins.
    """
    events = analysis.events
    r = events.response
    series = output_series(analysis)
    paths = [directory / name for name in (HISTORY_CSV, MOMENT_CSV, SHEAR_CSV, ENVELOPE_CSV)]

    def unit(name: str) -> str:
        return output_unit(name, analysis.channel)

    with paths[0].open("w", newline="") as stream:
        w = csv.writer(stream)
        names = list(series)
        w.writerow(
            ["time (s)", "gust_velocity (m/s)", "reference (rad/s)"]
            + [f"{n} ({unit(n)})" for n in names]
        )
        for k, time in enumerate(r.time):
            row = [time, events.gust_velocity[k], events.reference[k]]
            w.writerow([_fmt(v) for v in row] + [_fmt(series[n][k]) for n in names])
    for path, values, what in ((paths[1], r.bending_moment, "N m"), (paths[2], r.shear_force, "N")):
        with path.open("w", newline="") as stream:
            w = csv.writer(stream)
            w.writerow(["time (s)"] + [f"{s:.6g} m ({what})" for s in r.stations])
            for k, time in enumerate(r.time):
                w.writerow([_fmt(time)] + [_fmt(v) for v in values[k]])
    m, v = analysis.moment_envelope, analysis.shear_envelope
    with paths[3].open("w", newline="") as stream:
        w = csv.writer(stream)
        w.writerow(
            [
                "station (m)",
                "max bending moment (N m)",
                "at (s)",
                "min bending moment (N m)",
                "at (s)",
                "max shear (N)",
                "at (s)",
                "min shear (N)",
                "at (s)",
                "capacity (N m)",
                "margin of safety (1)",
            ]
        )
        for j, s in enumerate(r.stations):
            cap = margin = ""
            if analysis.bending_capacity is not None and analysis.margin_of_safety is not None:
                cap = _fmt(analysis.bending_capacity[j])
                mos = float(analysis.margin_of_safety[j])
                margin = _fmt(mos) if np.isfinite(mos) else ""
            row = [s, m.maximum[j], m.time_of_maximum[j], m.minimum[j], m.time_of_minimum[j]]
            row += [v.maximum[j], v.time_of_maximum[j], v.minimum[j], v.time_of_minimum[j]]
            w.writerow([_fmt(x) for x in row] + [cap, margin])
    return paths


__all__ = [
    "ENVELOPE_CSV",
    "HISTORY_CSV",
    "MAX_JSON_SAMPLES",
    "MOMENT_CSV",
    "SHEAR_CSV",
    "full_document",
    "output_series",
    "output_unit",
    "output_units",
    "response_document",
    "stored_samples",
    "write_response_csvs",
]

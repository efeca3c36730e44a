"""The ``wind`` part of the response document (``servoelastic response --json`` and
``results.json["response"]["wind"]``) and its CSV, from a
:class:`~servoelastic.response.wind.WindLoads` (docs/loads.md, "Wind along the trajectory")."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from servoelastic.response.wind import WindGust, WindLoads

#: The CSV of the wind loads (``--out DIR`` and ``run``).
WIND_CSV = "wind_loads.csv"

UNITS = {
    "time": "s",
    "altitude": "m",
    "mach": "1",
    "speed": "m/s",
    "dynamic_pressure": "Pa",
    "wind_speed": "m/s (horizontal, pitch plane, positive raises alpha)",
    "flight_path_angle": "rad above the horizontal (pi/2: vertical, the default)",
    "angle_of_attack": "rad (atan2(w sin gamma, V + w cos gamma); atan(w / V) vertical)",
    "q_alpha": "Pa rad",
    "deflection": "rad, lift sense (the trim's; zeros when untrimmed)",
    "normal_acceleration": "m/s^2, lift sense, at the CG (inertia relief)",
    "pitch_acceleration": "rad/s^2, nose up (zero when trimmed)",
    "stations": "m",
    "bending_moment": "N m, [time][station]",
    "shear_force": "N, [time][station]",
    "bending_moment_peak": "N m, signed, largest |M| over time at each station",
    "bending_moment_peak_time": "s",
    "shear_force_peak": "N",
    "shear_force_peak_time": "s",
    "bending_capacity": "N m",
    "margin_of_safety": "1 (capacity / max_t |M| - 1)",
    "bending_utilisation": "1 (max_t |M| / capacity)",
}


def _gust(gust: WindGust | None, stations: Any) -> dict[str, Any] | None:
    if gust is None:
        return None
    least = None
    if gust.margin_of_safety is not None and gust.bending_utilisation is not None:
        g = int(np.argmax(gust.bending_utilisation))
        least = {"value": gust.margin_of_safety[g], "station": stations[g]}
    return {
        "time": gust.time,
        "dynamic_pressure": gust.dynamic_pressure,
        "speed": gust.speed,
        "bending_moment_maximum": gust.maximum,
        "bending_moment_minimum": gust.minimum,
        "bending_moment_peak": gust.peak,
        "margin_of_safety": gust.margin_of_safety,
        "bending_utilisation": gust.bending_utilisation,
        "minimum_margin_of_safety": least,
    }


def wind_document(wind: WindLoads) -> dict[str, Any]:
    """Every array of :class:`WindLoads`, the max-q-alpha point, the peak moment and the
    least margin (numpy inside; the caller makes it plain)."""
    k = wind.max_q_alpha_index
    magnitude = np.abs(wind.bending_moment_peak)
    j = int(np.argmax(magnitude))
    least = None
    if wind.margin_of_safety is not None and wind.bending_utilisation is not None:
        w = int(np.argmax(wind.bending_utilisation))
        least = {
            "value": wind.margin_of_safety[w],
            "station": wind.stations[w],
            "time": wind.bending_moment_peak_time[w],
        }
    return {
        "time": wind.time,
        "altitude": wind.altitude,
        "mach": wind.mach,
        "speed": wind.speed,
        "dynamic_pressure": wind.dynamic_pressure,
        "wind_speed": wind.wind_speed,
        "flight_path_angle": wind.flight_path_angle,
        "angle_of_attack": wind.angle_of_attack,
        "q_alpha": wind.q_alpha,
        "deflection": wind.deflection,
        "normal_acceleration": wind.normal_acceleration,
        "pitch_acceleration": wind.pitch_acceleration,
        "max_q_alpha": {
            "value": wind.q_alpha[k],
            "time": wind.time[k],
            "angle_of_attack": wind.angle_of_attack[k],
            "dynamic_pressure": wind.dynamic_pressure[k],
        },
        "stations": wind.stations,
        "bending_moment": wind.bending_moment,
        "shear_force": wind.shear_force,
        "bending_moment_peak": wind.bending_moment_peak,
        "bending_moment_peak_time": wind.bending_moment_peak_time,
        "shear_force_peak": wind.shear_force_peak,
        "shear_force_peak_time": wind.shear_force_peak_time,
        "peak_bending_moment": {
            "value": wind.bending_moment_peak[j],
            "station": wind.stations[j],
            "time": wind.bending_moment_peak_time[j],
        },
        "bending_capacity": wind.bending_capacity,
        "margin_of_safety": wind.margin_of_safety,
        "bending_utilisation": wind.bending_utilisation,
        "minimum_margin_of_safety": least,
        "rigid": wind.rigid,
        "trim": wind.trimmed,
        "flight_path": wind.flight_path,
        "bending_modes": wind.bending_modes,
        "gust": _gust(wind.gust, wind.stations),
        "units": UNITS,
        "warnings": list(wind.warnings),
    }


def write_wind_csv(path: Path, wind: WindLoads) -> Path:
    """One row per trajectory time: s, m, Mach, m/s, Pa, the wind (m/s), alpha_w (rad),
    q alpha_w (Pa rad), the deflection (rad), then the bending moment (N m) at every
    station."""
    with path.open("w", newline="") as stream:
        w = csv.writer(stream)
        w.writerow(
            [
                "time (s)",
                "altitude (m)",
                "mach",
                "speed (m/s)",
                "dynamic_pressure (Pa)",
                "wind_speed (m/s)",
                "angle_of_attack (rad)",
                "q_alpha (Pa rad)",
                "deflection (rad)",
            ]
            + [f"bending_moment at {s:.6g} m (N m)" for s in wind.stations]
        )
        for k in range(wind.time.size):
            row = [
                wind.time[k],
                wind.altitude[k],
                wind.mach[k],
                wind.speed[k],
                wind.dynamic_pressure[k],
                wind.wind_speed[k],
                wind.angle_of_attack[k],
                wind.q_alpha[k],
                wind.deflection[k],
                *wind.bending_moment[k],
            ]
            w.writerow([repr(float(v)) for v in row])
    return path


__all__ = ["UNITS", "WIND_CSV", "wind_document", "write_wind_csv"]

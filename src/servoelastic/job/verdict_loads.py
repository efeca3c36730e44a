"""The response's loads judged as a loads engineer signs them (docs/loads.md, "The verdict on
the loads").

At every loads station ``s_j`` the peak ``|M|_j = max_t |M(s_j, t)|`` of the case's gusts and
commands (full rate, ``response/peaks.py``), times the ultimate factor of safety ``FS``
(``[requirements] load_factor_of_safety``, default 1.4, NASA-STD-5001), is set against the
allowable moment ``C_j`` (``[structure] bending_capacity``)::

    MS_j = C_j / (FS |M|_j) - 1          (MS_j < 0 fails)

A station where the moment is zero (the free ends) has no margin. Without a capacity the
loads are not judged (a note says so). In turbulence, the expected rate of exceeding
``[response.turbulence] bending_moment_level`` (Rice's formula) is judged only against a
given ``[requirements] turbulence_exceedance_rate`` (1/s); none is invented. The wind
(q-alpha) loads along the trajectory, ``[response.wind]``, are judged by the same rule
(:mod:`servoelastic.job.verdict_stations`, :mod:`servoelastic.job.verdict_wind`).

Public API: ``event_at(analysis, time) -> str``, ``loads_verdict(...) -> LoadsVerdict``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from servoelastic.job.verdict_stations import (
    judge_stations,
    least_margin,
    stations_dict,
)
from servoelastic.job.verdict_stations import (
    moment_text as _moment,
)
from servoelastic.job.verdict_wind import WindVerdict, wind_verdict
from servoelastic.vehicle import FloatArray, Requirements

if TYPE_CHECKING:
    from servoelastic.analysis.response import ResponseAnalysis, TurbulenceAnalysis
    from servoelastic.response.wind import WindLoads

#: The note when the case has responses but no ``[structure] bending_capacity``.
NO_CAPACITY = "no capacity given: loads not judged ([structure] bending_capacity)"

#: The note on a roll command's response (no bending loads to set against the capacity).
NO_ROLL_LOADS = "a roll response has no bending loads (torsion not modelled): not judged"


@dataclass(frozen=True)
class TurbulenceVerdict:
    """The rates of exceeding ``bending_moment_level`` against the required rate.

    Attributes
    ----------
    level : float
        N m.
    required_rate : float
        1/s.
    exceedance_rate : ndarray
        1/s at each station.
    worst_station : float
        m, the station of the largest rate.
    passed : bool
    """

    level: float
    required_rate: float
    stations: FloatArray
    exceedance_rate: FloatArray
    passed: bool

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready ``results.json["verdict"]["loads"]["turbulence"]`` (N m, 1/s, m)."""
        j = int(np.argmax(self.exceedance_rate))
        return {
            "bending_moment_level": self.level,
            "required_exceedance_rate": self.required_rate,
            "exceedance_rate": [float(v) for v in self.exceedance_rate],
            "maximum_exceedance_rate": {
                "value": float(self.exceedance_rate[j]),
                "station": float(self.stations[j]),
            },
            "pass": self.passed,
        }


@dataclass(frozen=True)
class LoadsVerdict:
    """The response's bending moments against the capacity with the factor of safety.

    Attributes
    ----------
    passed : bool or None
        ``None``: nothing judged (no capacity, no turbulence requirement).
    factor_of_safety : float
    stations : ndarray or None
        m, the loads stations (``None`` without a time response).
    peak_moment : ndarray or None
        ``max_t |M|`` at each station, N m (full rate).
    time_of_peak : ndarray or None
        s.
    event_of_peak : tuple of str
        The input in progress at each peak (:func:`event_at`).
    capacity : ndarray or None
        N m at the stations (``None``: not judged).
    margin_of_safety : ndarray or None
        ``C / (FS |M|) - 1``; ``inf`` where the moment is zero.
    turbulence : TurbulenceVerdict or None
    wind : WindVerdict or None
        The wind (q-alpha) loads along the trajectory judged the same way
        (:mod:`servoelastic.job.verdict_wind`); ``None`` without ``[response.wind]``.
    reasons : tuple of str
        One line each, why the loads fail (empty when they pass or are not judged).
    notes : tuple of str
        What is not judged and why.
    """

    passed: bool | None
    factor_of_safety: float
    stations: FloatArray | None = None
    peak_moment: FloatArray | None = None
    time_of_peak: FloatArray | None = None
    event_of_peak: tuple[str, ...] = ()
    capacity: FloatArray | None = None
    margin_of_safety: FloatArray | None = None
    turbulence: TurbulenceVerdict | None = None
    wind: WindVerdict | None = None
    reasons: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()

    def minimum(self) -> int | None:
        """Index of the station with the least finite margin (``None``: none)."""
        return least_margin(self.margin_of_safety)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready ``results.json["verdict"]["loads"]`` (m, s, N m; ``inf`` as null)."""
        return {
            "pass": self.passed,
            "factor_of_safety": self.factor_of_safety,
            **stations_dict(
                self.stations,
                self.peak_moment,
                self.time_of_peak,
                self.event_of_peak,
                self.capacity,
                self.margin_of_safety,
            ),
            "turbulence": None if self.turbulence is None else self.turbulence.to_dict(),
            "wind": None if self.wind is None else self.wind.to_dict(),
            "reasons": list(self.reasons),
            "notes": list(self.notes),
        }


def event_at(analysis: ResponseAnalysis, time: float) -> str:
    """The input a peak at ``time`` (s) belongs to: the latest to start at or before it.

    ``"gust 1"``, ``"command 2"`` (1-based in the case's order). The inputs superpose
    (docs/loads.md): when an earlier input has not ended yet its name is added,
    ``"gust 2 (with gust 1)"``. Before every start: ``"none"``.
    """
    from servoelastic.response.events import input_at, input_windows

    events = analysis.events
    windows = input_windows(events.gusts, events.commands, events.speed, analysis.body_length)
    return input_at(windows, time)


def loads_verdict(
    analysis: ResponseAnalysis | None,
    turbulence: TurbulenceAnalysis | None,
    requirements: Requirements,
    wind: WindLoads | None = None,
) -> LoadsVerdict | None:
    """Judge the response's loads and the wind's (``None`` without a response, turbulence
    or wind loads)."""
    if analysis is None and turbulence is None and wind is None:
        return None
    factor = requirements.load_factor_of_safety
    reasons: list[str] = []
    notes: list[str] = []
    fields: dict[str, Any] = {}
    judged = False
    if analysis is not None:
        env = analysis.moment_envelope
        upper = env.maximum >= -env.minimum
        peak = env.magnitude
        when = np.where(upper, env.time_of_maximum, env.time_of_minimum)
        stations = analysis.events.response.stations
        named = tuple(event_at(analysis, float(t)) for t in when)
        fields.update(stations=stations, peak_moment=peak, time_of_peak=when, event_of_peak=named)
        capacity = analysis.bending_capacity
        if analysis.channel == "roll":
            notes.append(NO_ROLL_LOADS)
        elif capacity is None:
            notes.append(NO_CAPACITY)
        else:
            judged = True
            where = [f" (t = {t:.3g} s)" for t in when]
            margin, reason = judge_stations(peak, capacity, factor, stations, where)
            fields.update(capacity=capacity, margin_of_safety=margin)
            j = least_margin(margin)
            if reason is not None and j is not None:  # a failing margin is finite
                reasons.append(f"{named[j]} {reason}")
    gusts = None
    if turbulence is not None:
        gusts = _turbulence(turbulence, requirements, reasons, notes)
        judged = judged or gusts is not None
    reasons = [f"response: {r}" for r in reasons]
    along = None
    if wind is not None:
        along = wind_verdict(wind, factor)
        if along.passed is None:
            notes.append(NO_CAPACITY)
        judged = judged or along.passed is not None
        reasons += along.reasons
    return LoadsVerdict(
        passed=(not reasons) if judged else None,
        factor_of_safety=factor,
        turbulence=gusts,
        wind=along,
        reasons=tuple(reasons),
        notes=tuple(dict.fromkeys(notes)),
        **fields,
    )


def _turbulence(
    turbulence: TurbulenceAnalysis,
    requirements: Requirements,
    reasons: list[str],
    notes: list[str],
) -> TurbulenceVerdict | None:
    rate, required = turbulence.level_exceedance_rate, requirements.turbulence_exceedance_rate
    level = turbulence.response.turbulence.bending_moment_level
    if rate is None or level is None:
        if required is not None:
            notes.append(
                "turbulence not judged: requirements.turbulence_exceedance_rate is given but "
                "[response.turbulence] has no bending_moment_level"
            )
        return None
    if required is None:
        notes.append(
            "turbulence exceedance rates reported, not judged (no "
            "requirements.turbulence_exceedance_rate)"
        )
        return None
    stations = turbulence.response.stations
    j = int(np.argmax(rate))
    passed = bool(rate[j] <= required)
    if not passed:
        reasons.append(
            f"turbulence exceeds the bending moment level {_moment(level)} at "
            f"{stations[j]:.3g} m {rate[j]:.3g} times a second, above the required "
            f"{required:.3g} 1/s"
        )
    return TurbulenceVerdict(level, required, stations, rate, passed)


__all__ = [
    "NO_CAPACITY",
    "NO_ROLL_LOADS",
    "LoadsVerdict",
    "TurbulenceVerdict",
    "WindVerdict",
    "event_at",
    "loads_verdict",
]

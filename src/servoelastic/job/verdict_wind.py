"""The wind (q-alpha) loads judged as the time responses' are (docs/loads.md, "The verdict on
the loads").

At every loads station the peak ``|M|`` of the wind along the trajectory (the q-alpha loads'
envelope, ``WindLoads.bending_moment_peak``: the largest magnitude over the analysed times)
and, with ``[response.wind] gust = true``, the wind-plus-gust peak at the time of largest
``|q alpha_w|`` (``WindLoads.gust.peak``), each times the factor of safety, against
``[structure] bending_capacity``: ``MS = C / (FS |M|) - 1``, negative fails
(:func:`servoelastic.job.verdict_stations.judge_stations`, the same rule as the responses').

Public API: ``wind_verdict(wind, factor) -> WindVerdict``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from servoelastic.job.verdict_stations import (
    judge_stations,
    least_margin,
    listed,
    stations_dict,
)
from servoelastic.vehicle import FloatArray

if TYPE_CHECKING:
    from servoelastic.response.wind import WindLoads


@dataclass(frozen=True)
class JudgedPeaks:
    """One set of peak moments against the capacity.

    Attributes
    ----------
    stations : ndarray
        m.
    peak_moment : ndarray
        ``|M|`` at each station, N m.
    time_of_peak : ndarray
        s (trajectory time).
    event_of_peak : tuple of str
        ``"wind"``, ``"wind + gust 1"``.
    capacity, margin_of_safety : ndarray or None
        N m and ``C / (FS |M|) - 1`` (``inf`` where the moment is zero); ``None``: no
        capacity, not judged.
    passed : bool or None
    """

    stations: FloatArray
    peak_moment: FloatArray
    time_of_peak: FloatArray
    event_of_peak: tuple[str, ...]
    capacity: FloatArray | None
    margin_of_safety: FloatArray | None
    passed: bool | None

    def to_dict(self) -> dict[str, Any]:
        """``{"pass", "stations", "peak_bending_moment", "time_of_peak", "event_of_peak",
        "bending_capacity", "margin_of_safety", "minimum_margin_of_safety"}``."""
        return {
            "pass": self.passed,
            **stations_dict(
                self.stations,
                self.peak_moment,
                self.time_of_peak,
                self.event_of_peak,
                self.capacity,
                self.margin_of_safety,
            ),
        }


@dataclass(frozen=True)
class WindVerdict:
    """The wind's peaks along the trajectory, and the gusts on top at max ``q alpha``.

    Attributes
    ----------
    passed : bool or None
        ``None``: no capacity.
    peaks : JudgedPeaks
        The q-alpha envelope's.
    mach_of_peak, q_alpha_of_peak : ndarray
        At each station's peak time: Mach number and ``q alpha_w`` (Pa rad).
    gust : JudgedPeaks or None
        The wind-plus-gust peaks at the time of largest ``|q alpha_w|`` (``None`` without
        ``gust = true``).
    reasons : tuple of str
        ``"wind: ..."``, ``"wind + gust 1 at max q alpha (t = 4 s): ..."``.
    """

    passed: bool | None
    peaks: JudgedPeaks
    mach_of_peak: FloatArray
    q_alpha_of_peak: FloatArray
    gust: JudgedPeaks | None = None
    reasons: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready ``results.json["verdict"]["loads"]["wind"]`` (m, s, N m, Pa rad)."""
        return {
            **self.peaks.to_dict(),
            "pass": self.passed,
            "mach_of_peak": listed(self.mach_of_peak),
            "q_alpha_of_peak": listed(self.q_alpha_of_peak),
            "gust": None if self.gust is None else self.gust.to_dict(),
        }


def _kpa_deg(q_alpha: float) -> str:
    return f"{math.degrees(q_alpha) / 1e3:.3g} kPa deg"


def wind_verdict(wind: WindLoads, factor: float) -> WindVerdict:
    """Judge ``wind``'s peaks with the factor of safety ``factor`` (module docstring)."""
    stations = wind.stations
    k = np.abs(wind.bending_moment).argmax(axis=0)  # the peak's time, as signed_peaks
    peak = np.abs(wind.bending_moment_peak)
    mach, q_alpha = wind.mach[k], wind.q_alpha[k]
    capacity = wind.bending_capacity
    reasons: list[str] = []
    margin = reason = None
    if capacity is not None:
        where = [
            f" (t = {t:.3g} s, Mach {m:.3g}, q alpha {_kpa_deg(q)})"
            for t, m, q in zip(wind.bending_moment_peak_time, mach, q_alpha, strict=True)
        ]
        margin, reason = judge_stations(peak, capacity, factor, stations, where)
        if reason is not None:
            reasons.append(f"wind: {reason}")
    peaks = JudgedPeaks(
        stations,
        peak,
        wind.bending_moment_peak_time,
        ("wind",) * stations.size,
        capacity,
        margin,
        None if margin is None else reason is None,
    )
    gust = None if wind.gust is None else _gust(wind, factor, reasons)
    passed = None if capacity is None else not reasons
    return WindVerdict(passed, peaks, mach, q_alpha, gust, tuple(reasons))


def _gust(wind: WindLoads, factor: float, reasons: list[str]) -> JudgedPeaks:
    """The wind-plus-gust peaks at max ``q alpha`` judged; a reason appended on failure."""
    on_top = wind.gust
    assert on_top is not None
    stations, capacity = wind.stations, wind.bending_capacity
    named = on_top.event_of_peak or ("gusts",) * stations.size
    events = tuple(f"wind + {'gusts' if e == 'none' else e}" for e in named)
    margin = None
    passed = None
    if capacity is not None:
        margin, reason = judge_stations(
            on_top.peak, capacity, factor, stations, [""] * stations.size
        )
        passed = reason is None
        if reason is not None:
            j = least_margin(margin)
            assert j is not None
            reasons.append(f"{events[j]} at max q alpha (t = {on_top.time:.3g} s): {reason}")
    return JudgedPeaks(
        stations,
        on_top.peak,
        np.full(stations.size, on_top.time),
        events,
        capacity,
        margin,
        passed,
    )


__all__ = ["JudgedPeaks", "WindVerdict", "wind_verdict"]

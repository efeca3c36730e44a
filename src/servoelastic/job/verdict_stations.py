"""One rule for every set of peak moments the verdict judges (docs/loads.md, "The verdict on
the loads"): the time responses' (:mod:`servoelastic.job.verdict_loads`) and the wind's along
the trajectory (:mod:`servoelastic.job.verdict_wind`).

At every loads station ``s_j`` the peak ``|M|_j`` times the ultimate factor of safety ``FS``
is set against the allowable moment ``C_j``::

    MS_j = C_j / (FS |M|_j) - 1          (MS_j < 0 fails)

A station where the moment is zero (the free ends) has no margin (``inf``).

Public API: ``judge_stations(...) -> (margin, reason)``, ``stations_dict(...) -> dict``,
``moment_text(value) -> str``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from servoelastic.response.static import bending_margins
from servoelastic.vehicle import FloatArray


def moment_text(value: float) -> str:
    """``"29.5 N m"``, ``"1.2 kN m"`` (``value`` in N m, three digits)."""
    return f"{value / 1e3:.3g} kN m" if abs(value) >= 1e3 else f"{value:.3g} N m"


def judge_stations(
    peak: FloatArray,
    capacity: FloatArray,
    factor: float,
    stations: FloatArray,
    where: Sequence[str],
) -> tuple[FloatArray, str | None]:
    """The margins of safety ``C / (FS |M|) - 1`` and the reason line when one is negative.

    Parameters
    ----------
    peak : ndarray, shape (S,)
        ``|M|`` at each station, N m (not negative).
    capacity : ndarray, shape (S,)
        The allowable (ultimate) moment, N m.
    factor : float
        The factor of safety ``FS``.
    stations : ndarray, shape (S,)
        m.
    where : sequence of str, length S
        What to say of each station's peak after its station: ``" (t = 0.127 s)"``, or
        ``""``.

    Returns
    -------
    margin : ndarray, shape (S,)
        ``inf`` where the moment is a rounded zero (below 1e-9 of the peak, the static
        loads' rule).
    reason : str or None
        ``"bending moment 29.5 N m at 1.35 m (t = 0.127 s) x 1.4 exceeds the capacity
        31.9 N m (margin of safety -0.23; 5 stations fail, 1.35 m to 4.05 m)"`` at the worst
        station; ``None`` when no margin is negative.
    """
    _, margin = bending_margins(factor * np.asarray(peak, dtype=float), capacity)
    failing = np.flatnonzero(margin < 0.0)
    if not failing.size:
        return margin, None
    j = int(failing[np.argmin(margin[failing])])
    more = ""
    if failing.size > 1:
        more = (
            f"; {failing.size} stations fail, {stations[failing[0]]:.3g} m to "
            f"{stations[failing[-1]]:.3g} m"
        )
    reason = (
        f"bending moment {moment_text(peak[j])} at {stations[j]:.3g} m{where[j]} x "
        f"{factor:.3g} exceeds the capacity {moment_text(capacity[j])} (margin of safety "
        f"{margin[j]:.2f}{more})"
    )
    return margin, reason


def least_margin(margin: FloatArray | None) -> int | None:
    """Index of the least finite margin (``None``: no margin, or none finite)."""
    if margin is None or not np.any(np.isfinite(margin)):
        return None
    return int(np.argmin(np.where(np.isfinite(margin), margin, np.inf)))


def listed(values: FloatArray | None) -> list[float | None] | None:
    """Plain floats, ``inf`` and ``nan`` as ``None`` (JSON null); ``None`` stays."""
    if values is None:
        return None
    return [float(v) if np.isfinite(v) else None for v in values]


def stations_dict(
    stations: FloatArray | None,
    peak: FloatArray | None,
    time: FloatArray | None,
    events: Sequence[str],
    capacity: FloatArray | None,
    margin: FloatArray | None,
) -> dict[str, Any]:
    """The keys every judged set of peaks has in ``results.json["verdict"]["loads"]``:
    ``stations`` (m), ``peak_bending_moment`` (N m), ``time_of_peak`` (s), ``event_of_peak``,
    ``bending_capacity`` (N m), ``margin_of_safety`` and ``minimum_margin_of_safety``
    (``{value, station, time, event, peak_bending_moment, bending_capacity}`` or null)."""
    j = least_margin(margin)
    worst = None
    if j is not None:
        assert margin is not None and stations is not None and time is not None
        assert peak is not None and capacity is not None
        worst = {
            "value": float(margin[j]),
            "station": float(stations[j]),
            "time": float(time[j]),
            "event": events[j],
            "peak_bending_moment": float(peak[j]),
            "bending_capacity": float(capacity[j]),
        }
    return {
        "stations": listed(stations),
        "peak_bending_moment": listed(peak),
        "time_of_peak": listed(time),
        "event_of_peak": list(events),
        "bending_capacity": listed(capacity),
        "margin_of_safety": listed(margin),
        "minimum_margin_of_safety": worst,
    }


__all__ = ["judge_stations", "least_margin", "listed", "moment_text", "stations_dict"]

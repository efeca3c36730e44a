"""A matched point and a crossing found on a matched sweep: the types and the fixed-speed
crossing finder that the envelope (:mod:`servoelastic.flight.envelope`) and its fixed point
on the speed (:mod:`servoelastic.flight.envelope_fixed_point`) share."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from servoelastic.vehicle import FloatArray

if TYPE_CHECKING:
    from servoelastic.model.channel import ChannelModel
    from servoelastic.stability.crossings import Instability

#: Convergence of the fixed-point iteration on the crossing dynamic pressure, relative.
QBAR_RTOL = 1e-9
#: At most this many fixed-speed analyses per crossing after the first.
MAX_ITERATIONS = 30


@dataclass(frozen=True)
class MatchedPoint:
    """Where a dynamic pressure lies in the atmosphere at one Mach number.

    Attributes
    ----------
    altitude : float or None
        Geometric altitude, m; ``None`` outside 0 .. 86 km.
    speed : float
        ``M a(h)``, m/s (at sea level or 86 km when outside).
    below_sea_level, above_model_top : bool
        The dynamic pressure is above ``0.7 p0 M^2`` / below ``0.7 p(86 km) M^2``.
    """

    altitude: float | None
    speed: float
    below_sea_level: bool
    above_model_top: bool


def matched_point(
    mach: float, dynamic_pressure: float, temperature_offset: float = 0.0
) -> MatchedPoint:
    """Altitude and speed of flight at ``mach`` with ``dynamic_pressure`` (Pa)."""
    from servoelastic.atmosphere import (
        GAMMA,
        MAX_ALTITUDE,
        MIN_PRESSURE,
        SEA_LEVEL_PRESSURE,
        altitude_at_pressure,
        standard_atmosphere,
    )

    pressure = dynamic_pressure / (0.5 * GAMMA * mach**2)
    below, above = pressure > SEA_LEVEL_PRESSURE, pressure < MIN_PRESSURE
    if below or above:
        edge = 0.0 if below else MAX_ALTITUDE
        sound = float(standard_atmosphere(edge, temperature_offset).speed_of_sound)
        return MatchedPoint(None, mach * sound, below, above)
    altitude = float(altitude_at_pressure(pressure))
    sound = float(standard_atmosphere(altitude, temperature_offset).speed_of_sound)
    return MatchedPoint(altitude, mach * sound, False, False)


@dataclass(frozen=True)
class MatchedCrossing:
    """One flutter or divergence crossing on a matched sweep at one Mach.

    Attributes
    ----------
    kind, onset, branch : str, bool, str
        As :class:`~servoelastic.stability.crossings.Instability`.
    dynamic_pressure : float
        Critical dynamic pressure, Pa.
    frequency_hz : float
        Hz (0 for divergence).
    point : MatchedPoint
        Altitude (m) and speed (m/s) of the crossing.
    iterations : int
        Fixed-speed sweeps the fixed point took after the first sweep (not counting the
        local analyses that start it, :func:`servoelastic.flight.envelope_local.local_start`);
        0 where the local fixed point is the crossing, with no sweep
        (:func:`servoelastic.flight.envelope_local.local_result`).
    converged : bool
        The iteration met :data:`QBAR_RTOL` within :data:`MAX_ITERATIONS`.
    """

    kind: str
    onset: bool
    dynamic_pressure: float
    frequency_hz: float
    branch: str
    point: MatchedPoint
    iterations: int
    converged: bool

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready ``{kind, onset, dynamic_pressure, altitude, speed, frequency_hz,
        branch, below_sea_level, above_model_top, iterations, converged}``."""
        return {
            "kind": self.kind,
            "onset": self.onset,
            "dynamic_pressure": self.dynamic_pressure,
            "altitude": self.point.altitude,
            "speed": self.point.speed,
            "frequency_hz": self.frequency_hz,
            "branch": self.branch,
            "below_sea_level": self.point.below_sea_level,
            "above_model_top": self.point.above_model_top,
            "iterations": self.iterations,
            "converged": self.converged,
        }


def fixed_speed_crossings(model: ChannelModel, grid: FloatArray) -> tuple[Instability, ...]:
    """Every crossing of ``A0 + qbar A1`` at the model's fixed speed over ``grid`` (Pa)."""
    from servoelastic.stability.crossings import find_instabilities
    from servoelastic.stability.sweep import sweep_roots

    return find_instabilities(model, sweep_roots(model, grid))


__all__ = [
    "MAX_ITERATIONS",
    "QBAR_RTOL",
    "MatchedCrossing",
    "MatchedPoint",
    "fixed_speed_crossings",
    "matched_point",
]

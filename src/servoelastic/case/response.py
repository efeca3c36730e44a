"""Case-file section ``[response]``: loads stations, gusts, commands, turbulence and the wind
along the trajectory (docs/loads.md).

``stations`` is a count of evenly spaced stations from nose to tail (default 41) or a list of
stations (m aft of the nose tip, increasing, on the body: ``case/checks.py``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from servoelastic.case.base import (
    CaseModel,
    Finite,
    NonNegative,
    Positive,
    PositiveDynamicPressure,
    Station,
    check_increasing,
)
from servoelastic.vehicle.response import (
    DEFAULT_LOAD_STATIONS,
    Command,
    Gust,
    ResponseSpec,
    Turbulence,
    WindProfile,
)

#: Most loads stations a case may ask for (each is a row of the loads over time).
MAX_LOAD_STATIONS = 2001

#: Largest gust velocity, m/s (a hundred times the design gusts of the handbooks).
MAX_GUST_VELOCITY = 1.0e3

StationCount = Annotated[int, Field(ge=2, le=MAX_LOAD_STATIONS, strict=True)]


class GustSection(CaseModel):
    """``[[response.gust]]``: a one-minus-cosine or step gust in the pitch plane."""

    kind: Literal["one-minus-cosine", "step"] = "one-minus-cosine"
    velocity: Annotated[float, Field(ge=-MAX_GUST_VELOCITY, le=MAX_GUST_VELOCITY)]  # m/s
    gradient_length: Positive | None = None  # m, H: the gust rises over H, falls over H
    start: NonNegative = 0.0  # s
    penetration: bool = True

    @model_validator(mode="after")
    def _length(self) -> GustSection:
        if self.kind == "one-minus-cosine" and self.gradient_length is None:
            raise ValueError(
                "response.gust.gradient_length: required key is missing (m; a "
                "one-minus-cosine gust rises over it and falls over it)"
            )
        return self

    def to_gust(self) -> Gust:
        return Gust(
            kind=self.kind,
            velocity=self.velocity,
            gradient_length=self.gradient_length or 0.0,
            start=self.start,
            penetration=self.penetration,
        )


class CommandSection(CaseModel):
    """``[[response.command]]``: a step or doublet of one loop's reference (rad/s)."""

    channel: Literal["pitch", "yaw", "roll"] = "pitch"
    kind: Literal["step", "doublet"] = "step"
    amplitude: Finite  # rad/s of sensed rate
    start: NonNegative = 0.0  # s
    width: Positive | None = None  # s, each half of a doublet

    @model_validator(mode="after")
    def _width(self) -> CommandSection:
        if self.kind == "doublet" and self.width is None:
            raise ValueError("response.command.width: required key is missing (s, a doublet)")
        return self

    def to_command(self) -> Command:
        return Command(self.channel, self.kind, self.amplitude, self.start, self.width or 0.0)


class TurbulenceSection(CaseModel):
    """``[response.turbulence]``: Dryden or von Karman vertical turbulence (MIL-HDBK-1797)."""

    model: Literal["dryden", "von_karman"]
    intensity: Annotated[float, Field(gt=0.0, le=MAX_GUST_VELOCITY)]  # m/s rms
    scale_length: Positive  # m
    penetration: bool = True
    bending_moment_level: Positive | None = None  # N m

    def to_turbulence(self) -> Turbulence:
        return Turbulence(
            self.model,
            self.intensity,
            self.scale_length,
            self.penetration,
            self.bending_moment_level,
        )


#: Largest wind speed in a profile, m/s (the jet stream's strongest is about 110 m/s).
MAX_WIND_SPEED = 300.0

#: Altitudes a wind profile may give, m (the standard atmosphere's range, with room below).
WIND_ALTITUDE = (-1.0e3, 1.0e5)

Altitude = Annotated[float, Field(ge=WIND_ALTITUDE[0], le=WIND_ALTITUDE[1], allow_inf_nan=False)]
WindSpeed = Annotated[float, Field(ge=-MAX_WIND_SPEED, le=MAX_WIND_SPEED, allow_inf_nan=False)]


class WindSection(CaseModel):
    """``[response.wind]``: a wind profile (altitude m, speed m/s) inline or in a CSV file."""

    altitude: Annotated[list[Altitude], Field(min_length=1)] | None = None  # m
    speed: Annotated[list[WindSpeed], Field(min_length=1)] | None = None  # m/s
    file: str | None = None  # CSV, columns altitude and speed, relative to the case file
    gust: bool = False
    rigid: bool = False
    trim: bool = False
    flight_path: Literal["vertical", "trajectory"] = "vertical"

    @model_validator(mode="after")
    def _profile(self) -> WindSection:
        inline = self.altitude is not None or self.speed is not None
        if self.file is not None and inline:
            raise ValueError("response.wind: give either file or altitude and speed, not both")
        if self.file is None:
            if self.altitude is None or self.speed is None:
                missing = "altitude" if self.altitude is None else "speed"
                raise ValueError(
                    f'response.wind.{missing}: required key is missing (or give file = "wind.csv")'
                )
            if len(self.speed) != len(self.altitude):
                raise ValueError(
                    f"response.wind.speed: {len(self.speed)} values for "
                    f"{len(self.altitude)} altitudes; give one speed (m/s) per altitude"
                )
            check_altitudes("response.wind.altitude", self.altitude)
        return self

    def to_wind(self, base_dir: Path) -> WindProfile:
        """The core's profile; a ``file`` is read relative to ``base_dir``."""
        if self.file is None:
            assert self.altitude is not None and self.speed is not None
            altitude = np.asarray(self.altitude, dtype=float)
            speed = np.asarray(self.speed, dtype=float)
            source = "[response.wind]"
        else:
            from servoelastic.io.wind import read_wind_file

            path = Path(self.file)
            path = path if path.is_absolute() else base_dir / path
            altitude, speed = read_wind_file(path, WIND_ALTITUDE, MAX_WIND_SPEED)
            source = f"wind file {str(path)!r}"
        return WindProfile(
            altitude=altitude,
            speed=speed,
            gust=self.gust,
            rigid=self.rigid,
            trim=self.trim,
            flight_path=self.flight_path,
            source=source,
        )


def check_altitudes(path: str, values: list[float]) -> None:
    """Raise ``ValueError`` naming the first altitude not above the one before it (m)."""
    for i in range(1, len(values)):
        if not values[i] > values[i - 1]:
            raise ValueError(
                f"{path}[{i}] = {values[i]!r}: not greater than {path}[{i - 1}] = "
                f"{values[i - 1]!r}; altitudes must increase (m)"
            )


class ResponseSection(CaseModel):
    """``[response]``: SI units (m, Pa, s)."""

    stations: (
        StationCount | Annotated[list[Station], Field(min_length=2, max_length=MAX_LOAD_STATIONS)]
    ) = DEFAULT_LOAD_STATIONS
    dynamic_pressure: PositiveDynamicPressure | None = None  # Pa
    duration: Positive | None = None  # s
    time_step: Positive | None = None  # s
    gust: list[GustSection] = []
    command: list[CommandSection] = []
    turbulence: TurbulenceSection | None = None
    wind: WindSection | None = None

    @model_validator(mode="after")
    def _stations(self) -> ResponseSection:
        if isinstance(self.stations, list):
            check_increasing("response.stations", self.stations)
        return self

    def to_response(self, base_dir: Path | None = None) -> ResponseSpec:
        """The core's :class:`~servoelastic.vehicle.response.ResponseSpec`; a wind ``file``
        is read relative to ``base_dir`` (default: the current directory)."""
        listed = isinstance(self.stations, list)
        return ResponseSpec(
            stations=np.asarray(self.stations, dtype=float) if listed else None,
            station_count=len(self.stations) if listed else int(self.stations),  # type: ignore[arg-type]
            dynamic_pressure=self.dynamic_pressure,
            duration=self.duration,
            time_step=self.time_step,
            gusts=tuple(g.to_gust() for g in self.gust),
            commands=tuple(c.to_command() for c in self.command),
            turbulence=None if self.turbulence is None else self.turbulence.to_turbulence(),
            wind=None if self.wind is None else self.wind.to_wind(base_dir or Path.cwd()),
        )


__all__ = [
    "CommandSection",
    "GustSection",
    "ResponseSection",
    "TurbulenceSection",
    "WindSection",
    "check_altitudes",
]

"""Print the U.S. Standard Atmosphere 1976 at geometric altitudes (m, km or ft; bare: m):
temperature, pressure, density and speed of sound."""

from __future__ import annotations

import math
from typing import Any

import typer
from rich.table import Table

from servoelastic.cli.common import console, fail, print_json
from servoelastic.cli.units import parse_quantity
from servoelastic.vehicle import Flight

#: Metres per unit accepted after an altitude (bare numbers are m).
LENGTH_UNITS: dict[str, float] = {"m": 1.0, "km": 1000.0, "ft": 0.3048}


def parse_altitude(text: str, option: str = "ALTITUDE") -> float:
    """An altitude in m from ``text`` such as ``11km``, ``36089ft`` or ``5000``.

    Raises
    ------
    ValueError
        ``option = 'text': reason`` for a malformed number or an unknown unit.
    """
    return parse_quantity(text, option, LENGTH_UNITS, "m", "length", "11km")


def flight_dict(flight: Flight) -> dict[str, Any]:
    """``{mach, speed (m/s), altitude (m or None), dynamic_pressure (Pa or None)}``."""
    return {
        "mach": flight.mach,
        "speed": flight.speed,
        "altitude": flight.altitude,
        "dynamic_pressure": flight.dynamic_pressure,
    }


def flight_text(flight: Flight) -> str:
    """``Mach 4.7, 1400 m/s`` plus ``at 20000 m, qbar 59.1 kPa`` when flown by altitude."""
    text = f"Mach {flight.mach:g}, {flight.speed:.6g} m/s"
    if flight.altitude is not None and flight.dynamic_pressure is not None:
        text += f" at {flight.altitude:g} m, qbar {flight.dynamic_pressure / 1e3:.4g} kPa"
    return text


def atmosphere_table(altitudes: list[float], temperature_offset: float = 0.0) -> dict[str, Any]:
    """The JSON document: lists ``altitude`` (m), ``temperature`` (K), ``pressure`` (Pa),
    ``density`` (kg/m^3), ``speed_of_sound`` (m/s), and the ``temperature_offset`` (K)."""
    from servoelastic.atmosphere import standard_atmosphere

    state = standard_atmosphere(altitudes, temperature_offset)
    return {
        "temperature_offset": temperature_offset,
        "altitude": state.altitude.tolist(),
        "temperature": state.temperature.tolist(),
        "pressure": state.pressure.tolist(),
        "density": state.density.tolist(),
        "speed_of_sound": state.speed_of_sound.tolist(),
    }


def command(
    altitude: list[str] = typer.Argument(
        ...,
        metavar="ALTITUDE...",
        help="Geometric altitudes, 0 to 86 km: a number with m, km or ft (bare numbers: m).",
        show_default=False,
    ),
    json_out: bool = typer.Option(False, "--json", help="Print JSON instead of a table."),
    temperature_offset: float = typer.Option(
        0.0,
        "--temperature-offset",
        metavar="K",
        help="Hot (+) or cold (-) day: K added to the temperature at the standard's pressure.",
    ),
) -> None:
    """Print the U.S. Standard Atmosphere 1976 at geometric altitudes (m, km or ft; bare: m):
    temperature, pressure, density and speed of sound."""
    try:
        heights = [parse_altitude(text) for text in altitude]
        if not math.isfinite(temperature_offset):
            raise ValueError(f"--temperature-offset = {temperature_offset!r}: not a finite K")
        data = atmosphere_table(heights, temperature_offset)
    except ValueError as exc:
        message = str(exc)
        if message.startswith("altitude "):
            bad = next(t for t, h in zip(altitude, heights, strict=True) if not 0 <= h <= 86000)
            message = f"ALTITUDE = {bad!r}: {message}"
        fail(message)
    if json_out:
        print_json(data)
        return
    title = "U.S. Standard Atmosphere 1976"
    if temperature_offset:
        title += f", temperature offset {temperature_offset:+g} K"
    table = Table(title=title, title_justify="left")
    for header in (
        "altitude (m)",
        "temperature (K)",
        "pressure (Pa)",
        "density (kg/m^3)",
        "speed of sound (m/s)",
    ):
        table.add_column(header, justify="right")
    for row in zip(
        data["altitude"],
        data["temperature"],
        data["pressure"],
        data["density"],
        data["speed_of_sound"],
        strict=True,
    ):
        h, t, p, rho, a = row
        table.add_row(f"{h:g}", f"{t:.3f}", f"{p:.6g}", f"{rho:.6g}", f"{a:.3f}")
    console.print(table)

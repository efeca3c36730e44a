"""Dynamic pressures typed on the command line: a number with an optional pressure unit.

Bare numbers are Pa. The units are matched case-sensitively where the SI prefix carries
meaning (``MPa`` is mega, ``mPa`` would be milli and is refused as almost certainly a typo).
"""

from __future__ import annotations

import math
import re

#: Pascals per unit, for the units accepted after a number.
PRESSURE_UNITS: dict[str, float] = {
    "Pa": 1.0,
    "hPa": 1.0e2,
    "kPa": 1.0e3,
    "MPa": 1.0e6,
    "bar": 1.0e5,
    "psi": 6894.757293168361,  # lbf/in^2
    "psf": 47.88025898033584,  # lbf/ft^2
}

_NUMBER_UNIT = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-z]*)\s*$")


def parse_quantity(
    text: str, option: str, units: dict[str, float], default: str, kind: str, example: str
) -> float:
    """A number with an optional unit from ``units`` (SI per unit), in SI.

    Parameters
    ----------
    text : str
        A number, optionally followed by one of ``units`` (bare numbers: ``default``).
    option : str
        The option's name, for the error message.
    units : dict of str to float
        SI units per named unit (case-sensitive).
    default, kind, example : str
        The unit of a bare number, the quantity's name (``"pressure"``) and an example.

    Raises
    ------
    ValueError
        ``option = 'text': reason``, when the text is not a finite number with a known unit.
    """
    match = _NUMBER_UNIT.match(text)
    names = ", ".join(units)
    if match is None:
        raise ValueError(
            f"{option} = {text!r}: expected a number with an optional unit ({names}; bare "
            f"numbers are {default}), e.g. {example}"
        )
    number, unit = match.groups()
    if unit and unit not in units:
        raise ValueError(f"{option} = {text!r}: unknown {kind} unit {unit!r} (use {names})")
    value = float(number) * units[unit or default]
    if not math.isfinite(value):
        raise ValueError(f"{option} = {text!r}: not a finite {kind}")
    return value


def parse_pressure(text: str, option: str = "--dynamic-pressure") -> float:
    """A pressure in Pa from ``text`` such as ``60kPa``, ``0.06 MPa`` or ``60000``.

    Parameters
    ----------
    text : str
        A number, optionally followed by one of :data:`PRESSURE_UNITS` (bare numbers: Pa).
    option : str
        The option's name, for the error message.

    Returns
    -------
    float
        The pressure, Pa (finite).

    Raises
    ------
    ValueError
        ``option = 'text': reason``, when the text is not a finite number with a known unit.
    """
    return parse_quantity(text, option, PRESSURE_UNITS, "Pa", "pressure", "60kPa")


def parse_pressure_range(text: str, option: str = "--dynamic-pressure") -> tuple[float, float, int]:
    """``START:STOP:POINTS`` (START and STOP with optional units) as (Pa, Pa, count).

    Raises
    ------
    ValueError
        Naming ``option`` and the text when the form, a value, the order or the count is wrong.
    """
    parts = text.split(":")
    if len(parts) != 3:
        raise ValueError(
            f"{option} = {text!r}: expected START:STOP:POINTS, e.g. 0:500kPa:201 (bare numbers "
            "are Pa)"
        )
    start = parse_pressure(parts[0], option)
    stop = parse_pressure(parts[1], option)
    try:
        points = int(parts[2])
    except ValueError:
        raise ValueError(
            f"{option} = {text!r}: POINTS = {parts[2]!r} must be a whole number"
        ) from None
    if points < 2:
        raise ValueError(f"{option} = {text!r}: POINTS = {points} must be at least 2")
    if start < 0.0:
        raise ValueError(f"{option} = {text!r}: START = {start:g} Pa must not be negative")
    if not stop > start:
        raise ValueError(
            f"{option} = {text!r}: STOP = {stop:g} Pa must be greater than START = {start:g} Pa"
        )
    return start, stop, points

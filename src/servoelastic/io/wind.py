"""Reading a wind profile: a CSV file with an altitude and a speed column -> SI arrays.

The input edge of ``[response.wind] file`` (docs/loads.md, "Wind along the trajectory").
Headers are matched as the trajectory reader matches them (:mod:`servoelastic.io.trajectory`):
a leading ``#``, a unit in parentheses or brackets and the case are dropped, so
``"Altitude (km)"``, ``"# altitude [ft]"``, ``"wind speed (kn)"`` are understood. Altitude in
``m``, ``km`` or ``ft``; speed in ``m/s``, ``km/h``, ``ft/s`` or ``kn`` (no unit: SI). Every
problem is one :class:`~servoelastic.errors.CaseError` line naming the file, the row
(1-based line of the file) and the column.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from servoelastic.errors import CaseError
from servoelastic.io.trajectory import UNITS, read_table_rows, split_header
from servoelastic.vehicle import FloatArray

#: Header names (lower case, unit removed) read as each column, first match wins.
WIND_ALIASES: dict[str, tuple[str, ...]] = {
    "altitude": ("altitude", "altitude asl", "altitude above sea level", "height", "z", "h"),
    "speed": ("speed", "wind speed", "wind", "wind_speed", "velocity", "wind velocity"),
}

#: The case key the file comes from (named in every message).
KEY = "response.wind.file"


def read_wind_file(
    path: Path, altitude_range: tuple[float, float], max_speed: float
) -> tuple[FloatArray, FloatArray]:
    """Altitudes (m, strictly increasing) and speeds (m/s) of a wind profile CSV.

    Parameters
    ----------
    path : Path
        The CSV file.
    altitude_range : (float, float)
        Allowed altitudes, m.
    max_speed : float
        Largest allowed |speed|, m/s.

    Raises
    ------
    CaseError
        A missing file or column, an unknown unit, a value that is not a finite number or
        out of range, altitudes that do not increase, fewer than one row.
    """
    source = f"{KEY} = {str(path)!r}"
    headers, rows, header_row = read_table_rows(path, KEY)
    names = [split_header(h)[0] for h in headers]
    columns: dict[str, FloatArray] = {}
    lines = [line for line, _ in rows]
    for ours, aliases in WIND_ALIASES.items():
        col = next((names.index(a) for a in aliases if a in names), None)
        if col is None:
            raise CaseError(
                f"{source}: no {ours} column (columns: {', '.join(repr(h) for h in headers)}); "
                f"name them {' and '.join(repr(k) for k in WIND_ALIASES)}"
            )
        header = headers[col]
        unit = split_header(header)[1]
        factor = UNITS[ours].get(unit)
        if factor is None:
            known = ", ".join(u for u in UNITS[ours] if u)
            raise CaseError(
                f"{source}, row {header_row}, column {header!r}: unit {unit!r} not "
                f"understood (known: {known})"
            )
        values = []
        for line, fields in rows:
            text = fields[col] if col < len(fields) else ""
            try:
                value = float(text)
            except ValueError:
                value = math.nan
            if not math.isfinite(value):
                raise CaseError(
                    f"{source}, row {line}, column {header!r}: {text!r} is not a finite number"
                )
            values.append(value * factor)
        columns[ours] = np.asarray(values, dtype=float)
    altitude, speed = columns["altitude"], columns["speed"]
    for i, h in enumerate(altitude.tolist()):
        if not altitude_range[0] <= h <= altitude_range[1]:
            raise CaseError(
                f"{source}, row {lines[i]}: altitude {h!r} m is outside "
                f"{altitude_range[0]:g} .. {altitude_range[1]:g} m"
            )
        if i and not h > altitude[i - 1]:
            raise CaseError(
                f"{source}, row {lines[i]}: altitude {h!r} m is not greater than the row "
                f"before ({float(altitude[i - 1])!r} m); altitudes must increase"
            )
    for i, w in enumerate(speed.tolist()):
        if abs(w) > max_speed:
            raise CaseError(
                f"{source}, row {lines[i]}: wind speed {w!r} m/s is beyond +-{max_speed:g} m/s"
            )
    return altitude, speed


__all__ = ["KEY", "WIND_ALIASES", "read_wind_file"]

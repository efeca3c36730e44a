"""Reading a flight history: a CSV export or the case's inline arrays -> ``Trajectory``.

The input edge of the trajectory analysis (the core in ``servoelastic.flight.trajectory`` never
reads files). Headers are matched by name after dropping a leading ``#``, a unit in
parentheses or brackets and the case: ``"Time (s)"``, ``"# Time (s)"``, ``"time[s]"`` are
all ``time``. The unit in the header is converted to SI (``g``, ``lb`` -> kg; ``ft``,
``km`` -> m; ``ft/s``, ``km/h`` -> m/s; ``ms`` -> s; ``deg/s``, ``°/s``, ``rpm``, ``Hz``
(rev/s) -> rad/s). OpenRocket CSV exports ("Time (s)", "Altitude (m)", "Mach number",
"Total velocity (m/s)", "Mass (g)", "Roll rate (°/s)") and RocketPy exports ("# Time (s)",
"Z (m)" or "Altitude AGL (m)", "Mach Number", "Speed - Velocity Magnitude (m/s)") are
read as they are; ``[trajectory.columns]`` names the headers of any other file.
Every problem is one :class:`~servoelastic.errors.CaseError` line naming the file,
the row (1-based line of the file) and the column.
"""

from __future__ import annotations

import csv
import math
import re
from collections.abc import Callable
from pathlib import Path

import numpy as np

from servoelastic.errors import CaseError
from servoelastic.io import is_number
from servoelastic.vehicle import FloatArray, Structure

#: Altitudes the standard atmosphere covers, m (servoelastic.atmosphere: 0 .. 86 km).
ALTITUDE_RANGE = (0.0, 86_000.0)

#: A trajectory mass may lie this far (relative) outside dry .. loaded mass and is clipped
#: there: exports round the mass (OpenRocket writes grams with a few digits), and a design
#: imported by ``import-ork`` may differ from OpenRocket's own mass by this much before the
#: import warns (``io/openrocket/flight.py`` uses this same number).
MASS_TOLERANCE = 0.02

#: Negative values this small are rounding noise (OpenRocket writes Mach -1.2e-9 on the
#: rail) and are read as 0: Mach number (-) and speed (m/s).
NOISE = {"mach": 1e-6, "speed": 1e-4}

#: Header names (lower case, unit removed) read as each of our columns, first match wins.
ALIASES: dict[str, tuple[str, ...]] = {
    "time": ("time", "t"),
    # above sea level first: OpenRocket's "Altitude above sea level" is preferred to its
    # "Altitude" (above the launch site) when a file has both; RocketPy's Z is above sea
    # level, preferred to its "altitude agl"
    "altitude": (
        "altitude above sea level",
        "altitude asl",
        "z",
        "altitude",
        "altitude agl",
        "height",
    ),
    "mach": ("mach", "mach number"),
    "speed": (
        "speed",
        "total velocity",
        "speed - velocity magnitude",
        "velocity magnitude",
        "velocity",
        "airspeed",
    ),
    "mass": ("mass", "total mass"),
    # OpenRocket's "Roll rate (°/s)"; optional: without it [flight] roll_rate applies
    "roll_rate": ("roll rate", "roll_rate", "spin rate", "spin_rate"),
}

#: Unit (lower case, as in a header) -> factor to SI, per column.
UNITS: dict[str, dict[str, float]] = {
    "time": {"": 1.0, "s": 1.0, "ms": 1e-3, "min": 60.0},
    "altitude": {"": 1.0, "m": 1.0, "km": 1e3, "ft": 0.3048},
    "mach": {"": 1.0, "-": 1.0, "1": 1.0},
    "speed": {"": 1.0, "m/s": 1.0, "km/h": 1.0 / 3.6, "ft/s": 0.3048, "kn": 1852.0 / 3600.0},
    "mass": {"": 1.0, "kg": 1.0, "g": 1e-3, "lb": 0.45359237},
    "roll_rate": {
        "": 1.0,
        "rad/s": 1.0,
        "deg/s": math.pi / 180.0,
        "°/s": math.pi / 180.0,
        "rpm": 2.0 * math.pi / 60.0,
        "hz": 2.0 * math.pi,
        "rev/s": 2.0 * math.pi,
        "rps": 2.0 * math.pi,
    },
}

_UNIT = re.compile(r"^(.*?)\s*[\(\[]([^\)\]]*)[\)\]]\s*$")


def split_header(header: str) -> tuple[str, str]:
    """``"# Time (s)"`` -> ``("time", "s")``: name and unit, lower case, stripped."""
    text = header.replace("\u200b", "").replace("\ufeff", "").strip().lstrip("#").strip()
    match = _UNIT.match(text)
    name, unit = (match.group(1), match.group(2)) if match else (text, "")
    return " ".join(name.lower().split()), unit.strip().lower()


def _sniff(line: str) -> str:
    counts = {d: line.count(d) for d in (",", ";", "\t")}
    best = max(counts, key=lambda d: counts[d])
    return best if counts[best] else ","


def read_table(path: Path) -> tuple[list[str], list[tuple[int, list[str]]]]:
    """Headers and data rows ``(line number, fields)`` of a CSV export."""
    headers, rows, _ = read_table_rows(path)
    return headers, rows


def read_table_rows(
    path: Path, key: str = "trajectory.file"
) -> tuple[list[str], list[tuple[int, list[str]]], int]:
    """:func:`read_table` with the header's own (1-based) line number, for messages
    (``key``: the case key the file was given by, named in them).

    The header is the nearest line above the first data line (a line whose first field is
    a number) with as many fields; comment lines (``#``) after the data starts are
    skipped (OpenRocket's events).
    """
    try:
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise CaseError(f"{key} = {str(path)!r}: the file does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise CaseError(f"{key} = {str(path)!r}: cannot be read ({exc})") from None
    lines = text.splitlines()
    first_data = next(
        (
            i
            for i, line in enumerate(lines)
            if line.strip()
            and not line.lstrip().startswith("#")
            and is_number(re.split(r"[,;\t]", line)[0].strip())
        ),
        None,
    )
    if first_data is None:
        raise CaseError(f"{key} = {str(path)!r}: no data rows (numbers) found")
    delimiter = _sniff(lines[first_data])
    width = len(next(csv.reader([lines[first_data]], delimiter=delimiter)))
    # the nearest line above with as many fields (OpenRocket puts event comments between)
    header_index = next(
        (
            i
            for i in range(first_data - 1, -1, -1)
            if len(next(csv.reader([lines[i]], delimiter=delimiter), [])) == width
        ),
        None,
    )
    if header_index is None:
        raise CaseError(f"{key} = {str(path)!r}: no header line above the data")
    headers = [h.strip() for h in next(csv.reader([lines[header_index]], delimiter=delimiter))]
    rows = []
    for i in range(first_data, len(lines)):
        line = lines[i]
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        rows.append((i + 1, [f.strip() for f in next(csv.reader([line], delimiter=delimiter))]))
    return headers, rows, header_index + 1


def find_columns(headers: list[str], mapping: dict[str, str | None], source: str) -> dict[str, int]:
    """Index of each of our columns in ``headers`` (those found)."""
    names = [split_header(h)[0] for h in headers]
    found: dict[str, int] = {}
    for ours, aliases in ALIASES.items():
        wanted = mapping.get(ours)
        if wanted is not None:
            key = split_header(wanted)[0]
            hits = [i for i, h in enumerate(headers) if h == wanted or names[i] == key]
            if not hits:
                raise CaseError(
                    f"trajectory.columns.{ours} = {wanted!r}: no such column in {source} "
                    f"(columns: {', '.join(repr(h) for h in headers)})"
                )
            found[ours] = hits[0]
            continue
        for alias in aliases:
            if alias in names:
                found[ours] = names.index(alias)
                break
    return found


def _column_error(source: str, row: int | None, header: str, reason: str) -> CaseError:
    where = f"{source}" if row is None else f"{source}, row {row}"
    return CaseError(f"{where}, column {header!r}: {reason}")


def read_trajectory_file(
    path: Path, mapping: dict[str, str | None]
) -> dict[str, tuple[FloatArray, list[int], str]]:
    """Columns (SI values, file line numbers, header) of a trajectory CSV."""
    source = f"trajectory file {str(path)!r}"
    headers, rows, header_row = read_table_rows(path)
    index = find_columns(headers, mapping, source)
    for required in ("time", "altitude"):
        if required not in index:
            raise CaseError(
                f"{source}: no {required} column (columns: "
                f"{', '.join(repr(h) for h in headers)}); name it in [trajectory.columns]"
            )
    if "mach" not in index and "speed" not in index:
        raise CaseError(
            f"{source}: no Mach number or speed column (columns: "
            f"{', '.join(repr(h) for h in headers)}); name one in [trajectory.columns]"
        )
    out: dict[str, tuple[FloatArray, list[int], str]] = {}
    for ours, col in index.items():
        header = headers[col]
        unit = split_header(header)[1]
        factor = UNITS[ours].get(unit)
        if factor is None:
            raise _column_error(
                source,
                header_row,
                header,
                f"unit {unit!r} not understood (known: {', '.join(u for u in UNITS[ours] if u)})",
            )
        values = []
        for line, fields in rows:
            text = fields[col] if col < len(fields) else ""
            try:
                value = float(text)
            except ValueError:
                raise _column_error(source, line, header, f"{text!r} is not a number") from None
            values.append(value * factor)
        out[ours] = (np.asarray(values, dtype=float), [line for line, _ in rows], header)
    return out


def clamp_noise(
    columns: dict[str, tuple[FloatArray, list[int] | None, str]],
) -> dict[str, tuple[FloatArray, list[int] | None, str]]:
    """Mach numbers and speeds within :data:`NOISE` below zero (rounding noise) set to 0."""
    out = dict(columns)
    for name, least in NOISE.items():
        if name in out:
            values, lines, header = out[name]
            noise = (values < 0.0) & (values >= -least)
            out[name] = (np.where(noise, 0.0, values), lines, header)
    return out


def check_columns(
    columns: dict[str, tuple[FloatArray, list[int] | None, str]],
    where: Callable[[str, int], str],
) -> None:
    """Finite values, strictly increasing time, altitudes in the atmosphere, Mach and
    speed >= 0 (the mass is checked against the vehicle by :func:`check_mass`);
    ``where(column, index)`` names the place of a bad value."""
    for name, (values, _, _) in columns.items():
        for i, v in enumerate(values):
            if not math.isfinite(v):
                raise CaseError(f"{where(name, i)}: {float(v)!r} is not a finite number")
    time = columns["time"][0]
    for i in range(1, time.size):
        if not time[i] > time[i - 1]:
            raise CaseError(
                f"{where('time', i)}: time {float(time[i])!r} s does not increase (previous "
                f"{float(time[i - 1])!r} s); the time must increase strictly"
            )
    low, high = ALTITUDE_RANGE
    for i, h in enumerate(columns["altitude"][0]):
        if not low <= h <= high:
            raise CaseError(
                f"{where('altitude', i)}: altitude {float(h)!r} m lies outside the standard "
                f"atmosphere ({low:g} .. {high:g} m above sea level)"
            )
    # on the pad (Mach 0) is allowed: the analysis skips points without airflow
    for name, unit, least in (("mach", "-", 0.0), ("speed", "m/s", 0.0)):
        if name in columns:
            for i, v in enumerate(columns[name][0]):
                if not v >= least:
                    raise CaseError(f"{where(name, i)}: {float(v)!r} {unit} must be >= 0")


def check_mass(
    mass: FloatArray,
    structure: Structure,
    where: Callable[[int], str],
    hint: str = "",
    dry_is: str = "the structure tables and point masses, without propellant",
) -> FloatArray:
    """The trajectory mass (kg) within dry .. loaded mass (clipped inside the tolerance);
    ``dry_is`` says what the dry mass holds and ``hint`` ends the message of a mass below
    it."""
    from servoelastic.structure.burn import burn_limits

    limits = burn_limits(structure)
    dry, loaded = limits.dry.mass, limits.loaded.mass
    slack = MASS_TOLERANCE * loaded
    for i, m in enumerate(mass):
        if m < dry - slack:
            raise CaseError(
                f"{where(i)}: mass {m:.6g} kg is below the dry mass {dry:.6g} kg ({dry_is}){hint}"
            )
        if m > loaded + slack:
            raise CaseError(
                f"{where(i)}: mass {m:.6g} kg is above the loaded mass {loaded:.6g} kg "
                f"(dry {dry:.6g} kg plus {loaded - dry:.6g} kg of [[structure.propellant]])"
            )
    return np.clip(mass, dry, loaded)


__all__ = [
    "ALIASES",
    "ALTITUDE_RANGE",
    "MASS_TOLERANCE",
    "NOISE",
    "UNITS",
    "check_columns",
    "clamp_noise",
    "find_columns",
    "read_table",
    "read_table_rows",
    "read_trajectory_file",
    "split_header",
]

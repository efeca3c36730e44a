"""``envelope.csv``: the matched-point envelope, one row per (Mach, channel, crossing).

A flexible fin set's isolated matched crossings (docs/fins.md, "Across the envelope") are
rows with the channel ``fin-<name>`` after the channels' at each Mach number analysed for
the fins (none where it is not, between Mach 0.8 and 1.2).

Columns and units: ``mach`` (-), ``channel``, ``kind`` (flutter or divergence), ``onset``
(true: onset, false: recovery), ``dynamic_pressure`` (Pa), ``altitude`` (m, geometric; empty
below sea level or above 86 km), ``speed`` (m/s), ``frequency_hz`` (Hz), ``branch``,
``below_sea_level``, ``above_model_top`` (true/false), ``converged`` (true/false).
"""

from __future__ import annotations

import csv
from collections.abc import Iterator
from pathlib import Path

from servoelastic.flight.envelope import Envelope

ENVELOPE_COLUMNS: tuple[str, ...] = (
    "mach",
    "channel",
    "kind",
    "onset",
    "dynamic_pressure",
    "altitude",
    "speed",
    "frequency_hz",
    "branch",
    "below_sea_level",
    "above_model_top",
    "converged",
)


def _flag(value: bool) -> str:
    return "true" if value else "false"


def envelope_rows(envelope: Envelope) -> Iterator[tuple[str, ...]]:
    """Rows of ``envelope.csv`` (columns :data:`ENVELOPE_COLUMNS`), floats at full precision."""
    for point in envelope.points:
        for channel, crossings in point.crossings().items():
            for c in crossings:
                altitude = c.point.altitude
                yield (
                    repr(point.mach),
                    channel,
                    c.kind,
                    _flag(c.onset),
                    repr(c.dynamic_pressure),
                    "" if altitude is None else repr(altitude),
                    repr(c.point.speed),
                    repr(c.frequency_hz),
                    c.branch,
                    _flag(c.point.below_sea_level),
                    _flag(c.point.above_model_top),
                    _flag(c.converged),
                )


def write_envelope_csv(path: Path, envelope: Envelope) -> None:
    """Write ``envelope.csv``."""
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(ENVELOPE_COLUMNS)
        writer.writerows(envelope_rows(envelope))


__all__ = ["ENVELOPE_COLUMNS", "envelope_rows", "write_envelope_csv"]

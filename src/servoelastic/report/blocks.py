"""The report's vocabulary: the blocks that Markdown and HTML both render, and the two
number formats every section uses."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Heading:
    level: int
    text: str


@dataclass(frozen=True)
class Paragraph:
    text: str


@dataclass(frozen=True)
class Bullets:
    items: tuple[str, ...]


@dataclass(frozen=True)
class Table:
    headers: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]


@dataclass(frozen=True)
class Image:
    path: str  # relative to the report
    caption: str


Block = Heading | Paragraph | Bullets | Table | Image


def kpa(value: float | None) -> str:
    """A dynamic pressure in Pa shown in kPa (4 significant digits, whole kPa above
    10 MPa), or an en dash for none."""
    if value is None:
        return "–"
    return f"{value / 1e3:.0f}" if abs(value) >= 1e7 else f"{value / 1e3:.4g}"


def num(value: float | None, digits: int = 4) -> str:
    """A number with ``digits`` significant digits, or an en dash for none."""
    return "–" if value is None else f"{value:.{digits}g}"


__all__ = ["Block", "Bullets", "Heading", "Image", "Paragraph", "Table", "kpa", "num"]

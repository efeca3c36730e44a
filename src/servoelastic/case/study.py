"""Case-file section ``[study]``: uncertain parameters (Monte Carlo) or a parameter map.

A ``[study]`` section is ignored by ``servoelastic run``; ``servoelastic study`` reads it.
Each parameter names a dotted key exactly as ``--set`` does (docs/study.md).
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from servoelastic.case.base import CaseModel, Finite, Positive

Distribution = Literal["normal", "lognormal", "uniform", "truncnormal"]
Applies = Literal["value", "factor"]

#: The shape parameters each distribution needs (and the only ones it accepts).
DISTRIBUTION_FIELDS: dict[str, tuple[str, ...]] = {
    "normal": ("mean", "std"),
    "lognormal": ("median", "sigma"),
    "uniform": ("low", "high"),
    "truncnormal": ("mean", "std", "low", "high"),
}
_SHAPE_FIELDS = ("mean", "std", "median", "sigma", "low", "high")


class ParameterSection(CaseModel):
    """``[[study.parameter]]``: one uncertain input.

    ``applies = "value"`` draws the value itself; ``"factor"`` draws a factor that
    multiplies the nominal value (a whole table for an array key).
    """

    key: Annotated[str, Field(min_length=1)]
    distribution: Distribution
    applies: Applies = "value"
    mean: Finite | None = None
    std: Positive | None = None
    median: Positive | None = None
    sigma: Positive | None = None
    low: Finite | None = None
    high: Finite | None = None


class GridSection(CaseModel):
    """``[[study.grid]]``: one axis of a parameter map, ``values = [...]`` or
    ``start, stop, points``."""

    key: Annotated[str, Field(min_length=1)]
    applies: Applies = "value"
    values: Annotated[list[Finite], Field(min_length=1)] | None = None
    start: Finite | None = None
    stop: Finite | None = None
    points: Annotated[int, Field(ge=1, le=100_000, strict=True)] | None = None

    def axis(self) -> tuple[float, ...]:
        """The grid values (or factors) along this key."""
        if self.values is not None:
            return tuple(float(v) for v in self.values)
        assert self.start is not None and self.stop is not None and self.points is not None
        return tuple(float(v) for v in np.linspace(self.start, self.stop, self.points))


class StudySection(CaseModel):
    """``[study]``: sample count, seed, threshold, and parameters or a grid."""

    samples: Annotated[int, Field(ge=1, le=100_000_000, strict=True)] = 100
    seed: Annotated[int, Field(ge=0, strict=True)] = 0
    threshold_dynamic_pressure: Positive | None = None
    chunk_size: Annotated[int, Field(ge=1, le=100_000, strict=True)] = 16
    parameter: list[ParameterSection] = Field(default_factory=list)
    grid: Annotated[list[GridSection], Field(max_length=2)] = Field(default_factory=list)

    @model_validator(mode="after")
    def _consistent(self) -> StudySection:
        if self.parameter and self.grid:
            raise ValueError(
                "study: give [[study.parameter]] (Monte Carlo) or [[study.grid]] (a map), not both"
            )
        for k, p in enumerate(self.parameter):
            _check_parameter(f"study.parameter[{k}]", p)
        for k, g in enumerate(self.grid):
            _check_grid(f"study.grid[{k}]", g)
        keys = [p.key for p in self.parameter] + [g.key for g in self.grid]
        for key in keys:
            if keys.count(key) > 1:
                raise ValueError(f"study: key {key!r} is given twice")
        return self


def _check_parameter(where: str, p: ParameterSection) -> None:
    needed = DISTRIBUTION_FIELDS[p.distribution]
    for name in needed:
        if getattr(p, name) is None:
            raise ValueError(f"{where}.{name}: required for distribution {p.distribution!r}")
    for name in _SHAPE_FIELDS:
        if name not in needed and getattr(p, name) is not None:
            raise ValueError(
                f"{where}.{name} = {getattr(p, name)!r}: not a parameter of distribution "
                f"{p.distribution!r} (it takes {', '.join(needed)})"
            )
    if p.low is not None and p.high is not None and not p.high > p.low:
        raise ValueError(f"{where}.high = {p.high!r}: must exceed low = {p.low!r}")


def _check_grid(where: str, g: GridSection) -> None:
    ranged = (g.start, g.stop, g.points)
    if g.values is not None and any(v is not None for v in ranged):
        raise ValueError(f"{where}: give either values = [...] or start, stop, points, not both")
    if g.values is None and any(v is None for v in ranged):
        raise ValueError(f"{where}: give values = [...] or all of start, stop, points")


__all__ = ["DISTRIBUTION_FIELDS", "GridSection", "ParameterSection", "StudySection"]

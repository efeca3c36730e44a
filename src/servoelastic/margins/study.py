"""Margins of one channel over dynamic pressure, and its clearance table.

``margin_study(model, dynamic_pressures, requirements)`` breaks the loop at every ``qbar``,
finds every crossing (:mod:`~servoelastic.margins.margins`), counts Nyquist encirclements
and checks the verdict against the closed-loop eigenvalues
(:mod:`~servoelastic.margins.nyquist`), and, given requirements, clears the loop at the
operating and limit dynamic pressures and checks stability at ``1.3225 * limit``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from servoelastic.margins.clearance import ClearanceRow, clear_condition, stability_row
from servoelastic.margins.crossing_roots import name_crossings
from servoelastic.margins.frequency_response import open_loop, response_and_evaluator
from servoelastic.margins.margins import LoopMargins, loop_margins
from servoelastic.margins.nyquist import NyquistResult, nyquist
from servoelastic.model.channel import ChannelModel
from servoelastic.stability import blas
from servoelastic.vehicle import FloatArray, Requirements

if TYPE_CHECKING:
    from servoelastic.margins.nominal_naming import NominalRoots


@dataclass(frozen=True)
class LoopAnalysis:
    """Margins and Nyquist verdict of one loop at one dynamic pressure (Pa)."""

    channel: str
    dynamic_pressure: float
    margins: LoopMargins
    nyquist: NyquistResult

    @property
    def closed_loop_stable(self) -> bool:
        return self.nyquist.stable

    def to_dict(self) -> dict[str, object]:
        out: dict[str, object] = {
            "dynamic_pressure": self.dynamic_pressure,  # Pa
            "channel": self.channel,
        }
        out.update(self.margins.to_dict())
        out.update(self.nyquist.to_dict())
        return out


def analyse_loop(
    model: ChannelModel,
    dynamic_pressure: float,
    omega_min: float | None = None,
    omega_max: float | None = None,
    naming_grid: FloatArray | None = None,
    nominal: NominalRoots | None = None,
) -> LoopAnalysis:
    """Break ``model``'s loop at ``dynamic_pressure`` (Pa) and analyse it.

    Parameters
    ----------
    omega_min, omega_max : float, optional
        Frequency range of the margin search, rad/s (default: two decades beyond the
        loop's slowest and fastest pole). The Nyquist count always uses the whole axis.
    naming_grid : ndarray, optional
        The eigenvalue sweep's dynamic-pressure grid (Pa): each crossing is named after the
        root it puts on the imaginary axis, as a sweep on this grid names that root
        (:func:`~servoelastic.margins.crossing_roots.name_crossings`); default 0 Pa to
        ``dynamic_pressure``.
    nominal : NominalRoots, optional
        ``model``'s eigenpairs on ``naming_grid``, computed once by a study for all its
        loops (:mod:`~servoelastic.margins.nominal_naming`); the names are the same.

    Raises
    ------
    ValueError
        For a channel without a loop, a negative or non-finite dynamic pressure, or a bad
        frequency range.
    """
    check_dynamic_pressure(dynamic_pressure)
    loop = open_loop(model, dynamic_pressure)
    # one Schur form of the loop for its grid, its crossings and its Nyquist count
    response, evaluate = response_and_evaluator(loop, omega_min, omega_max)
    # every row is named here: the local label of each (loop_margins) is not computed
    found = loop_margins(loop, response=response, label=False, evaluate=evaluate)
    margins = name_crossings(model, loop, found, naming_grid, nominal)
    return LoopAnalysis(
        channel=model.channel,
        dynamic_pressure=float(dynamic_pressure),
        margins=margins,
        nyquist=nyquist(loop, evaluate=evaluate),
    )


def check_dynamic_pressure(dynamic_pressure: float) -> None:
    """Raise ``ValueError`` unless ``dynamic_pressure`` (Pa) is finite and not negative."""
    if not np.isfinite(dynamic_pressure) or dynamic_pressure < 0.0:
        raise ValueError(
            f"dynamic pressure {dynamic_pressure!r} Pa must be finite and not negative"
        )


@dataclass(frozen=True)
class MarginStudy:
    """Margins of one channel at each dynamic pressure, and its clearance rows."""

    channel: str
    dynamic_pressures: FloatArray  # Pa
    analyses: tuple[LoopAnalysis, ...]
    clearance: tuple[ClearanceRow, ...] = ()
    #: ``(condition, analysis)`` at the operating and limit dynamic pressures (empty
    #: without requirements): the clearance rows' loops, kept for their mode table
    conditions: tuple[tuple[str, LoopAnalysis], ...] = ()

    def smallest_gain_margin_db(self) -> FloatArray:
        """Smallest ``|GM|`` (dB) at each ``qbar``; NaN where there is no phase crossover."""
        return np.array(
            [
                min((abs(g.db) for g in a.margins.gain_margins), default=np.nan)
                for a in self.analyses
            ]
        )

    def smallest_phase_margin_deg(self) -> FloatArray:
        """Smallest ``|PM|`` (deg) at each ``qbar``; NaN where there is no gain crossover."""
        return np.array(
            [
                min((abs(p.deg) for p in a.margins.phase_margins), default=np.nan)
                for a in self.analyses
            ]
        )

    def closed_loop_stable(self) -> np.ndarray:
        return np.array([a.closed_loop_stable for a in self.analyses], dtype=bool)

    @property
    def cleared(self) -> bool | None:
        """All clearance rows pass (``None`` without requirements)."""
        if not self.clearance:
            return None
        return all(row.passed for row in self.clearance)

    def to_dict(self) -> dict[str, object]:
        """JSON-ready summary: per-``qbar`` margins and the clearance table."""
        return {
            "channel": self.channel,
            "dynamic_pressure_pa": [float(q) for q in self.dynamic_pressures],
            "smallest_gain_margin_db": [float(v) for v in self.smallest_gain_margin_db()],
            "smallest_phase_margin_deg": [float(v) for v in self.smallest_phase_margin_deg()],
            "closed_loop_stable": [bool(v) for v in self.closed_loop_stable()],
            "points": [a.to_dict() for a in self.analyses],
            "clearance": [row.to_dict() for row in self.clearance],
            "cleared": self.cleared,
            "conditions": [
                {"condition": condition, **analysis.to_dict()}
                for condition, analysis in self.conditions
            ],
        }


def clearance_rows(
    model: ChannelModel,
    requirements: Requirements,
    omega_min: float | None = None,
    omega_max: float | None = None,
    naming_grid: FloatArray | None = None,
) -> tuple[ClearanceRow, ...]:
    """Operating and limit rows, and the stability row at ``factor * limit qbar``
    (``naming_grid`` as in :func:`analyse_loop`)."""
    return _clearance(model, requirements, omega_min, omega_max, naming_grid)[0]


def _clearance(
    model: ChannelModel,
    requirements: Requirements,
    omega_min: float | None,
    omega_max: float | None,
    naming_grid: FloatArray | None = None,
    nominal: NominalRoots | None = None,
    done: Mapping[float, LoopAnalysis] | None = None,
) -> tuple[tuple[ClearanceRow, ...], tuple[tuple[str, LoopAnalysis], ...]]:
    # ``done``: analyses of the same loop already made (same range and naming grid), by
    # qbar; a condition at one of them reuses it (the bundled example's operating qbar is
    # a point of its margin grid)
    rows: list[ClearanceRow] = []
    conditions: list[tuple[str, LoopAnalysis]] = []
    for condition, qbar in (
        ("operating", requirements.operating_dynamic_pressure),
        ("limit", requirements.limit_dynamic_pressure),
    ):
        a = (done or {}).get(float(qbar)) or analyse_loop(
            model, qbar, omega_min, omega_max, naming_grid, nominal
        )
        conditions.append((condition, a))
        rows += clear_condition(
            model.channel, condition, qbar, a.margins, a.closed_loop_stable, requirements
        )
    q_stab = (
        requirements.stability_factor_on_limit_dynamic_pressure
        * requirements.limit_dynamic_pressure
    )
    check_dynamic_pressure(q_stab)
    rows.append(stability_row(model.channel, q_stab, nyquist(open_loop(model, q_stab)).stable))
    return tuple(rows), tuple(conditions)


def margin_study(
    model: ChannelModel,
    dynamic_pressures: FloatArray,
    requirements: Requirements | None = None,
    omega_min: float | None = None,
    omega_max: float | None = None,
    naming_grid: FloatArray | None = None,
    nominal: NominalRoots | None = None,
) -> MarginStudy:
    """Margins of ``model``'s loop at each of ``dynamic_pressures`` (Pa).

    Parameters
    ----------
    model : ChannelModel
        A channel with a loop.
    dynamic_pressures : ndarray
        Pa, each finite and not negative.
    requirements : Requirements, optional
        Adds the clearance rows (operating, limit, stability at ``1.3225 * limit``).
    omega_min, omega_max : float, optional
        Margin search range, rad/s.
    naming_grid : ndarray, optional
        The eigenvalue sweep's grid (Pa), so that the margin rows carry the sweep's branch
        names (see :func:`analyse_loop`).
    nominal : NominalRoots, optional
        ``model``'s eigenpairs on ``naming_grid`` already solved
        (``NominalRoots.on_grid(model, naming_grid)``, e.g. by the run, whose sweep they
        also give): used instead of solving them again when they are of this model on
        this grid.

    Returns
    -------
    MarginStudy
    """
    from servoelastic.margins.nominal_naming import NominalRoots

    qbars = np.atleast_1d(np.asarray(dynamic_pressures, dtype=float))
    # one BLAS thread: many small dense problems, cores shared with other sweeps
    with blas.one_thread():
        # the phase rows' nominal sweeps share the grid's eigenproblems: solved once
        if naming_grid is None:
            nominal = None
        elif nominal is None or not nominal.holds(model, naming_grid):
            nominal = NominalRoots.on_grid(model, naming_grid)
        analyses = tuple(
            analyse_loop(model, q, omega_min, omega_max, naming_grid, nominal) for q in qbars
        )
        done = {a.dynamic_pressure: a for a in analyses}
        rows, conditions = (
            _clearance(model, requirements, omega_min, omega_max, naming_grid, nominal, done)
            if requirements is not None
            else ((), ())
        )
    return MarginStudy(model.channel, qbars, analyses, rows, conditions)


__all__ = [
    "LoopAnalysis",
    "MarginStudy",
    "analyse_loop",
    "check_dynamic_pressure",
    "clearance_rows",
    "margin_study",
]

"""Matched-point flight envelope: flutter and divergence onsets versus Mach number.

At each Mach number ``M`` the dynamic-pressure sweep is matched to the standard
atmosphere: ``qbar`` fixes the altitude ``h`` where ``qbar = (gamma/2) p(h) M^2`` and the
speed ``u = M a(h)``. The aerodynamics are those of that Mach (the fin panel slopes change
with it); the modes do not depend on the flight and are shared by every Mach.

The linear model at fixed Mach and speed is exact in ``qbar``: ``A0 + qbar A1(u)``, where
``A1`` depends on the speed through its aerodynamic damping terms (``1/u``). Along a
matched sweep the speed varies with ``qbar``, so each crossing is found by a fixed-point
iteration on the speed: the fixed-speed analysis (:mod:`servoelastic.stability`) at speed
``u_k`` gives the crossing ``q_k``; the next speed is the matched one, ``u_{k+1} =
u(q_k)``; it stops when ``q`` changes by less than :data:`QBAR_RTOL` relative. At the fixed
point the matched model and the fixed-speed model at the crossing's own speed are the same
matrix, so the crossing is exact to the stability core's refinement (docs/envelope.md).

A crossing at a ``qbar`` above ``(gamma/2) p0 M^2`` lies below sea level: it is reported
with ``below_sea_level = True``, no altitude, and the sea-level speed (the iteration holds
the speed there). One below ``(gamma/2) p(86 km) M^2`` lies above the model's top:
``above_model_top = True``, the speed at 86 km.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np

from servoelastic.flight.matched import (
    MAX_ITERATIONS,
    QBAR_RTOL,
    MatchedCrossing,
    MatchedPoint,
    fixed_speed_crossings,
    matched_point,
)
from servoelastic.vehicle import CHANNELS, Flight, FloatArray, Vehicle

if TYPE_CHECKING:
    from servoelastic.aero.result import AeroResult
    from servoelastic.analysis.fins import FinSetAnalysis
    from servoelastic.model.channel import ChannelModel
    from servoelastic.structure.modes import ModalResult

#: Points of the per-Mach sweep when ``[analysis.envelope] altitude`` sets its range.
BAND_POINTS = 201

#: Most points of the case's grid an envelope sweeps (every k-th point beyond it,
#: :func:`servoelastic.stability.sweep.thinned_grid`); the crossings are refined anyway.
GRID_POINTS = 401


@dataclass(frozen=True)
class EnvelopeMach:
    """The envelope at one Mach number.

    Attributes
    ----------
    mach : float
    aero : AeroResult
        The aerodynamics at this Mach (per unit dynamic pressure).
    dynamic_pressure : FloatArray
        The sweep grid, Pa.
    channels : mapping of str to tuple of MatchedCrossing
        Crossings per channel, by dynamic pressure.
    warnings : tuple of str
        The aerodynamics' range warnings at this Mach (a fin method outside its range).
    fins : mapping of str to tuple of MatchedCrossing or None
        Each flexible fin set's isolated matched crossings (:mod:`.envelope_fins`); None
        where nothing is analysed at this Mach (below 1.2).
    """

    mach: float
    aero: AeroResult
    dynamic_pressure: FloatArray
    channels: Mapping[str, tuple[MatchedCrossing, ...]]
    warnings: tuple[str, ...] = ()
    fins: Mapping[str, tuple[MatchedCrossing, ...] | None] = field(
        default_factory=lambda: MappingProxyType({})
    )

    def crossings(self) -> dict[str, tuple[MatchedCrossing, ...]]:
        """The channels' crossings, then each fin set analysed at this Mach as ``fin-<name>``
        (its isolated matched crossings; a fin set not analysed here is left out): what
        ``envelope.csv`` and the envelope figure show."""
        out = dict(self.channels)
        out.update({f"fin-{n}": found for n, found in self.fins.items() if found is not None})
        return out

    def to_dict(self) -> dict[str, Any]:
        """``{mach, channels: {channel: {instabilities: [...]}}}``."""
        return {
            "mach": self.mach,
            "warnings": list(self.warnings),
            "channels": {
                name: {"instabilities": [c.to_dict() for c in crossings]}
                for name, crossings in self.channels.items()
            },
            "fins": {
                name: None if found is None else {"instabilities": [c.to_dict() for c in found]}
                for name, found in self.fins.items()
            },
        }


@dataclass(frozen=True)
class Envelope:
    """A matched-point envelope: one :class:`EnvelopeMach` per Mach, ascending."""

    points: tuple[EnvelopeMach, ...]
    temperature_offset: float = 0.0

    def to_list(self) -> list[dict[str, Any]]:
        """JSON-ready list, one entry per Mach."""
        return [p.to_dict() for p in self.points]

    def lowest(self, kind: str) -> dict[str, tuple[float, MatchedCrossing] | None]:
        """Per channel, ``(mach, crossing)`` of the lowest-``qbar`` onset of ``kind``."""
        names = [c for c in CHANNELS if any(c in p.channels for p in self.points)]
        out: dict[str, tuple[float, MatchedCrossing] | None] = {}
        for name in names:
            onsets = [
                (p.mach, c)
                for p in self.points
                for c in p.channels.get(name, ())
                if c.kind == kind and c.onset
            ]
            out[name] = min(onsets, key=lambda mc: mc[1].dynamic_pressure, default=None)
        return out


def envelope_grid(vehicle: Vehicle, mach: float) -> FloatArray:
    """The dynamic-pressure sweep (Pa) at ``mach``: the altitude band's, else the case's
    (thinned to :data:`GRID_POINTS`)."""
    from servoelastic.atmosphere import matched_dynamic_pressure

    spec = vehicle.analysis.envelope
    if spec is not None and spec.altitude is not None:
        low, high = spec.altitude
        q = matched_dynamic_pressure(np.array([high, low]), mach, vehicle.temperature_offset)
        return np.linspace(float(q[0]), float(q[1]), BAND_POINTS)
    assert vehicle.analysis.dynamic_pressure is not None  # check_runnable
    from servoelastic.stability.sweep import thinned_grid

    # each crossing's fixed point sweeps several times: a long grid is thinned
    return thinned_grid(vehicle.analysis.dynamic_pressure.values(), GRID_POINTS)


def envelope_analysis(
    vehicle: Vehicle,
    modes: ModalResult,
    progress: Callable[[int, int], None] | None = None,
    fins: Sequence[FinSetAnalysis] = (),
) -> Envelope:
    """Matched-point flutter and divergence onsets at every Mach of ``analysis.envelope``.

    Parameters
    ----------
    vehicle : Vehicle
        A runnable case with ``analysis.envelope``; its loops and gains are used as given.
    modes : ModalResult
        Its free-free modes (shared by every Mach).
    progress : callable(done, total), optional
        Called after each Mach number.
    fins : sequence of FinSetAnalysis
        The flexible fin sets (their modes): each is matched too
        (:func:`servoelastic.flight.envelope_fins.fin_envelope_crossings`).

    Returns
    -------
    Envelope

    Raises
    ------
    ValueError
        From the aerodynamics or model assembly at some Mach.
    """
    from servoelastic.aero.model import aerodynamics
    from servoelastic.aero.ranges import AeroRangeWarning
    from servoelastic.flight.envelope_fins import fin_envelope_crossings

    spec = vehicle.analysis.envelope
    assert spec is not None and vehicle.aerodynamics is not None
    points = []
    for done, mach in enumerate(spec.mach):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", AeroRangeWarning)
            # the aerodynamics use the Mach number only (aero.model); the speed is a placeholder
            flight = Flight(mach=mach, speed=1.0)
            aero = aerodynamics(vehicle.aerodynamics, flight, modes.cg_station)
        notes = tuple(dict.fromkeys(str(w.message) for w in caught))
        grid = envelope_grid(vehicle, mach)
        channels = _matched_channels(vehicle, modes, aero, mach, grid)
        notes += tuple(
            f"{name} {c.kind} {'onset' if c.onset else 'recovery'} ({c.branch}) near "
            f"{c.dynamic_pressure / 1e3:.4g} kPa: the fixed point on the speed did not "
            "converge (it leaves the sweep range at its matched speed); reported with "
            "converged = false, not exact"
            for name, crossings in channels.items()
            for c in crossings
            if not c.converged
        )
        found, fin_notes = fin_envelope_crossings(fins, mach, grid, vehicle.temperature_offset)
        points.append(
            EnvelopeMach(
                mach,
                aero,
                grid,
                MappingProxyType(channels),
                notes + fin_notes,
                fins=MappingProxyType(found),
            )
        )
        if progress is not None:
            progress(done + 1, len(spec.mach))
    return Envelope(tuple(points), vehicle.temperature_offset)


def _matched_channels(
    vehicle: Vehicle, modes: ModalResult, aero: AeroResult, mach: float, grid: FloatArray
) -> dict[str, tuple[MatchedCrossing, ...]]:
    from servoelastic.flight.envelope_fixed_point import matched_crossings
    from servoelastic.model.build import channel_model, channel_models

    offset = vehicle.temperature_offset
    start_speed = matched_point(mach, float(np.median(grid)), offset).speed
    # the roll rate (spin couples pitch and yaw) is the case's at every Mach
    roll_rate = 0.0 if vehicle.flight is None else vehicle.flight.roll_rate
    start = replace(vehicle, flight=Flight(mach=mach, speed=start_speed, roll_rate=roll_rate))
    models = channel_models(start, modes, aero)
    out: dict[str, tuple[MatchedCrossing, ...]] = {}
    for name, model in models.items():
        source = model.mirrored_from
        if source in out and _same_matrices(models[source], model):
            out[name] = out[source]  # the mirrored plane's matrices are its source's
            continue

        def build(speed: float, channel: str = name) -> ChannelModel:
            flight = Flight(mach=mach, speed=speed, roll_rate=roll_rate)
            return channel_model(replace(vehicle, flight=flight), modes, aero, channel)

        out[name] = matched_crossings(build, model, mach, grid, offset)
    return out


def _same_matrices(a: ChannelModel, b: ChannelModel) -> bool:
    return bool(np.array_equal(a.A0, b.A0) and np.array_equal(a.A1, b.A1))


__all__ = [
    "MAX_ITERATIONS",
    "QBAR_RTOL",
    "Envelope",
    "EnvelopeMach",
    "MatchedCrossing",
    "MatchedPoint",
    "envelope_analysis",
    "envelope_grid",
    "fixed_speed_crossings",
    "matched_point",
]

"""Where the coupled fin modes have no aerodynamics: the envelope's and the trajectory's points
below Mach 1.2 (docs/fins.md, "Why on by default, and below Mach 1.2").

A coupled plate (``plate.coupled = true``) joins the channel models with the fin's supersonic
quasi-steady pressures from Mach 1.2 up; below, the coupled channels carry its modes by inertia
and structure only (:mod:`servoelastic.model.fin_channels`), so an onset found there cannot be
a fin flutter. The case loader warns when ``[flight]`` is such a point; this module says the
same of the envelope's Mach numbers and the trajectory's analysed points, which the loader
cannot see, so every output that shows such a point carries the warning.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from servoelastic.aero.ranges import SUPERSONIC_MIN_MACH

if TYPE_CHECKING:
    from servoelastic.analysis.fins import FinSetAnalysis
    from servoelastic.flight.envelope import Envelope
    from servoelastic.flight.trajectory_result import TrajectoryResult
    from servoelastic.vehicle import Vehicle


def coupled_fin_range_warnings(
    vehicle: Vehicle, envelope: Envelope | None, trajectory: TrajectoryResult | None
) -> tuple[str, ...]:
    """One warning naming the coupled fin sets and the envelope Mach numbers and trajectory
    times below Mach 1.2 (none when there are no coupled plates or no such point).

    Parameters
    ----------
    vehicle : Vehicle
        The case (its fin sets' plates).
    envelope : Envelope or None
        The matched-point envelope, when the case has one.
    trajectory : TrajectoryResult or None
        The trajectory's analysed points, when the case has one.

    Returns
    -------
    tuple of str
    """
    aero = vehicle.aerodynamics
    names = [] if aero is None else [
        repr(fs.name) for fs in aero.fin_sets if fs.plate is not None and fs.plate.coupled
    ]  # fmt: skip
    if not names:
        return ()
    where = []
    if envelope is not None and envelope.points:
        low = [p.mach for p in envelope.points if p.mach < SUPERSONIC_MIN_MACH]
        if low:
            where.append(
                f"envelope Mach {_span(min(low), max(low), '')} ({len(low)} of "
                f"{len(envelope.points)} Mach numbers)"
            )
    if trajectory is not None and trajectory.points:
        mach, time = trajectory.column("mach"), trajectory.column("time")
        below = mach < SUPERSONIC_MIN_MACH
        if np.any(below):
            span = _span(float(time[below].min()), float(time[below].max()), " s")
            where.append(
                f"trajectory t = {span} ({int(below.sum())} of {below.size} analysed points)"
            )
    if not where:
        return ()
    sets = ", ".join(names)
    return (
        f"coupled fin set{'s' if len(names) > 1 else ''} {sets}: at the "
        f"{' and at the '.join(where)}, below Mach {SUPERSONIC_MIN_MACH:g}, the fin modes join "
        "the channel models by inertia and structure only (the coupled channels have no fin "
        "aerodynamics there, so their onsets there include no fin flutter; the isolated fin "
        "analysis has its own aerodynamics)",
    )


#: ``(p / omega_1)^2`` above which a coupled plate on a spinning vehicle is warned about: the
#: centrifugal effects on the plate itself, of that relative order on its ``omega^2``, are not
#: modelled (docs/theory.md, "Flexible fins on a spinning vehicle").
SPIN_RATIO_WARNING = 0.01


def coupled_fin_spin_warnings(
    vehicle: Vehicle, fins: tuple[FinSetAnalysis, ...], trajectory: TrajectoryResult | None
) -> tuple[str, ...]:
    """One warning per coupled fin set whose first mode is slow against the spin:
    ``(p / omega_1)^2`` above :data:`SPIN_RATIO_WARNING`, ``p`` the largest roll rate of
    ``[flight]`` and of the trajectory's analysed points (rad/s), ``omega_1`` the plate's
    first in-vacuo mode (rad/s)."""
    rates = [0.0 if vehicle.flight is None else abs(vehicle.flight.roll_rate)]
    if trajectory is not None and trajectory.points and trajectory.history.roll_rate is not None:
        rates.append(float(np.max(np.abs(trajectory.column("roll_rate")))))
    p = max(rates)
    out = []
    for item in fins:
        plate = item.fin_set.plate
        if p == 0.0 or plate is None or not plate.coupled or not item.modes.frequencies.size:
            continue
        first = float(item.modes.frequencies[0])
        ratio = (p / first) ** 2
        if ratio > SPIN_RATIO_WARNING:
            out.append(
                f"coupled fin set {item.fin_set.name!r} spinning at up to {p:.4g} rad/s: the "
                "centrifugal effects on the plates themselves (the softening of their "
                "tangential motion, the stiffening by their radial tension) are not modelled; "
                f"they are of order (p/omega_1)^2 = {100 * ratio:.3g} % of the first fin "
                f"mode's omega^2 ({first / (2 * np.pi):.4g} Hz)"
            )
    return tuple(out)


def _span(low: float, high: float, unit: str) -> str:
    """``"0.9 to 1.1"`` (with ``unit``), or one value when both ends are the same."""
    if f"{low:.4g}" == f"{high:.4g}":
        return f"{low:.4g}{unit}"
    return f"{low:.4g}{unit} to {high:.4g}{unit}"


__all__ = ["SPIN_RATIO_WARNING", "coupled_fin_range_warnings", "coupled_fin_spin_warnings"]

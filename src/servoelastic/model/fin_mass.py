"""The rigid inertia of a fin set's plates, and what the structure tables hold at the fins
(docs/fins.md, "Coupled with the body": the ``[structure]`` tables are the whole vehicle,
fins included).

The coupled channels take the body's mass, inertia and generalised masses as including the
plates carried rigidly, of which the fin modes' participation ``n_p G^T m^-1 G`` is a part
(by Bessel's inequality in the plate's mass-orthonormal modes it never exceeds the plates'
own rigid inertia along the same carried motion). When a case's tables lack the plates the
coupled mass matrix can be indefinite; the refusal then gives the numbers to add.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from servoelastic.fins.modes import FinGeometry
from servoelastic.fins.plate_ritz import gauss_trapezoid, thickness
from servoelastic.vehicle import FinSet, Structure, Vehicle

#: Gauss points per direction over the planform (the integrands are polynomials of degree
#: 3 at most with a linear thickness: exact).
POINTS = 6


@dataclass(frozen=True)
class PlateInertia:
    """The rigid inertia of all the panels of one fin set.

    Attributes
    ----------
    station : float
        The plates' centre of mass along the body, m.
    mass : float
        ``N int rho h dA``, kg.
    pitch_inertia : float
        About a lateral axis through ``station``: ``N int rho h (s - s_c)^2 dA + (N/2) int
        rho h (r + y)^2 dA``, the second term the panels' reach off the plane (``sum_k
        sin^2 phi_k = N/2`` for ``N >= 3`` evenly spaced panels; for a pair the mean of
        pitch and yaw, the beam being axisymmetric), as ``import-ork`` writes it, kg m^2.
    roll_inertia : float
        About the body's axis: ``N int rho h (r + y)^2 dA``, ``r`` the body radius at the
        mid-root chord, kg m^2.
    """

    station: float
    mass: float
    pitch_inertia: float
    roll_inertia: float


def plate_inertia(fin_set: FinSet, radius: float) -> PlateInertia:
    """The rigid inertia of ``fin_set``'s plates (it must have a plate) on a body of radius
    ``radius`` (m) at the fins."""
    plate = fin_set.plate
    if plate is None:
        raise ValueError(f"fin set {fin_set.name!r} has no plate: its fins are rigid")
    geometry = FinGeometry.of(fin_set)
    x, y, weight = gauss_trapezoid(geometry.trapezoid(), POINTS, POINTS)
    rho_h = plate.density * thickness(plate, y / geometry.span) * weight
    n = fin_set.panels
    one = float(np.sum(rho_h))
    station = fin_set.root_leading_edge + float(np.sum(rho_h * x)) / one
    s = fin_set.root_leading_edge + x
    radial = float(np.sum(rho_h * (radius + y) ** 2))
    return PlateInertia(
        station=station,
        mass=n * one,
        pitch_inertia=n * float(np.sum(rho_h * (s - station) ** 2)) + 0.5 * n * radial,
        roll_inertia=n * radial,
    )


def tables_roll_inertia(structure: Structure, start: float, end: float) -> float:
    """The roll inertia (kg m^2) the structure tables hold between stations ``start`` and
    ``end`` (m): ``structure.roll_inertia_per_length`` integrated (linear between its
    stations) and the ``[[structure.point_mass]]`` there (grains not counted)."""
    total = sum(p.roll_inertia for p in structure.point_masses if start <= p.station <= end)
    per_length = structure.roll_inertia_per_length
    if per_length is not None:
        s = np.asarray(structure.station, dtype=float)
        inside = s[(s > start) & (s < end)]
        grid = np.concatenate([[start], inside, [end]])
        values = np.interp(grid, s, np.asarray(per_length, dtype=float))
        total += float(np.sum(0.5 * (values[1:] + values[:-1]) * np.diff(grid)))
    return total


def missing_plates(vehicle: Vehicle, index: int) -> str:
    """The end of the refusal of an indefinite coupled mass matrix for fin set ``index``:
    its plates' rigid inertia and the roll inertia the tables hold over its root chord, as
    a ``[[structure.point_mass]]`` to add (``""`` when the fin set is not known)."""
    from servoelastic.aero.body import body_radius_at

    aero = vehicle.aerodynamics
    if aero is None or not 0 <= index < len(aero.fin_sets) or aero.fin_sets[index].plate is None:
        return ""
    fs = aero.fin_sets[index]
    mid = fs.root_leading_edge + 0.5 * fs.root_chord
    radius = 0.0 if aero.body is None else body_radius_at(aero.body, mid)
    own = plate_inertia(fs, radius)
    start, end = fs.root_leading_edge, fs.root_leading_edge + fs.root_chord
    held = tables_roll_inertia(vehicle.structure, start, end)
    return (
        f": the {fs.panels} plates of {fs.name!r} weigh {own.mass:.4g} kg with a roll "
        f"inertia of {own.roll_inertia:.4g} kg m^2 about the axis, the tables hold "
        f"{held:.4g} kg m^2 over their root chord ({start:.4g} .. {end:.4g} m); if they lack "
        f"the plates, add [[structure.point_mass]] station = {own.station:.4g} (m), mass = "
        f"{own.mass:.4g} (kg), pitch_inertia = {own.pitch_inertia:.4g}, roll_inertia = "
        f"{own.roll_inertia:.4g} (kg m^2)"
    )


__all__ = ["PlateInertia", "missing_plates", "plate_inertia", "tables_roll_inertia"]

"""The vehicle's aerodynamic model: body, fin sets and the user's own data, added up.

Public API: ``aerodynamics(aero, flight, cg_station) -> AeroResult`` (see ``result.py``).
"""

from __future__ import annotations

import math

from servoelastic.aero.body import (
    body_lift_distribution,
    body_radius_at,
    nose_face_lift,
    reference_diameter,
)
from servoelastic.aero.failures import check_fin_set, fin_set_failure
from servoelastic.aero.fin_set import fin_set_aero, projection_factor
from servoelastic.aero.piecewise import from_table, sum_piecewise
from servoelastic.aero.result import (
    AeroResult,
    ControlInput,
    PiecewiseLinear,
    PointLift,
    RollDamper,
)
from servoelastic.vehicle import Aerodynamics, Flight


def _moments(
    distributed: PiecewiseLinear, points: tuple[PointLift, ...], cg_station: float
) -> tuple[float, float, float]:
    """``L_alpha, M_alpha, I_alpha`` (m^2, m^3, m^4 per rad) about the CG, ``x = s_cg - s``."""
    total = [distributed.integrate(lambda s, k=k: (cg_station - s) ** k) for k in range(3)]
    for p in points:
        arm = cg_station - p.station
        total = [t + arm**k * p.normal_force_slope for k, t in enumerate(total)]
    return total[0], total[1], total[2]


def _ratio(num: float, den: float) -> float:
    return num / den if den != 0.0 else math.nan


def aerodynamics(aero: Aerodynamics, flight: Flight, cg_station: float) -> AeroResult:
    """Aerodynamic model per unit dynamic pressure, about the CG.

    Parameters
    ----------
    aero : Aerodynamics
        Body shape, fin sets, the user's distributed/point/control data (SI).
    flight : Flight
        Only ``mach`` is used.
    cg_station : float
        Centre of mass, m aft of the nose tip.

    Returns
    -------
    AeroResult
        ``l(s)`` (body plus user tables), point lifts (blunt-nose face, fin sets, user
        points), control inputs, roll dampers, and the Table 1 integrals. Without a body
        the reference diameter and the static margin are NaN; a zero total slope makes the
        centres of pressure NaN.

    Warns
    -----
    AeroRangeWarning
        When a fin method is used outside its range (the message names it).
    """
    parts: list[PiecewiseLinear] = []
    points: list[PointLift] = []
    controls: list[ControlInput] = []
    dampers: list[RollDamper] = []
    body_points: list[PointLift] = []
    body = aero.body
    if body is not None:
        parts.append(body_lift_distribution(body))
        face = nose_face_lift(body)
        if face > 0.0:
            body_points.append(PointLift("nose face", float(body.station[0]), face))
    body_l = sum_piecewise(parts)
    body_slope, body_moment, _ = _moments(body_l, tuple(body_points), cg_station)
    points.extend(body_points)
    parts.extend(from_table(d.station, d.normal_force_slope_per_length) for d in aero.distributed)

    fin_summaries = []
    for i, fin in enumerate(aero.fin_sets):
        mid_root = fin.root_leading_edge + 0.5 * fin.root_chord
        radius = 0.0 if body is None else body_radius_at(body, mid_root)
        try:
            contribution = fin_set_aero(fin, flight.mach, radius)
        except (ValueError, ArithmeticError) as exc:  # named in the case's terms
            raise fin_set_failure(i, fin, flight.mach, radius, exc) from None
        check_fin_set(i, fin, flight.mach, contribution)
        fin_summaries.append(contribution.summary)
        points.append(contribution.point)
        controls.extend(contribution.controls)
        dampers.append(contribution.roll_damper)

    for i, p in enumerate(aero.points):
        name = f"point[{i}]"
        points.append(PointLift(name, p.station, p.normal_force_slope))
        if p.roll_arm is not None and p.panels is not None:
            # the same projection as a fin set's (vehicle.PointAero): c is the lift in one
            # plane, so each panel carries c / projection_factor(N)
            per_panel = p.normal_force_slope / projection_factor(p.panels)
            dampers.append(RollDamper(name, p.station, p.panels * per_panel * p.roll_arm**2))
    for i, c in enumerate(aero.control_surfaces):
        for channel in c.channels:
            controls.append(
                ControlInput(f"control_surface[{i}]", channel, c.station, c.effectiveness)
            )

    distributed = sum_piecewise(parts)
    point_tuple = tuple(points)
    slope, moment, inertia = _moments(distributed, point_tuple, cg_station)
    cp = cg_station - _ratio(moment, slope)
    diameter = math.nan if body is None else reference_diameter(body)
    margin = (cp - cg_station) / diameter if diameter > 0.0 else math.nan
    return AeroResult(
        mach=flight.mach,
        cg_station=cg_station,
        reference_diameter=diameter,
        distributed=distributed,
        points=point_tuple,
        controls=tuple(controls),
        roll_dampers=tuple(dampers),
        fin_sets=tuple(fin_summaries),
        normal_force_slope=slope,
        M_alpha=moment,
        I_alpha=inertia,
        center_of_pressure_station=cp,
        static_margin_calibers=margin,
        body_normal_force_slope=body_slope,
        body_center_of_pressure_station=cg_station - _ratio(body_moment, body_slope),
    )


__all__ = ["aerodynamics"]

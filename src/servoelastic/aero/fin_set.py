"""A fin set on the body: isolated panels, slender-body interference, projection, roll.

Conventions (one fin set of ``N`` identical panels equally spaced in roll, radius ``r`` of
the body at the root chord's mid-point, exposed span ``b``, ``tau = r/(r + b)``):

- *Normal force in one plane* (m^2/rad): ``c = P CN_p S_p (K_W(B) + K_B(W))`` with the
  projection factor ``P = N/2`` for ``N >= 3`` (a panel at roll angle ``phi`` sees
  ``alpha cos phi`` and its force projects by ``cos phi``; ``sum cos^2 = N/2``), and
  ``P = 2`` for ``N = 2``: the pair acting in its own plane (it gives nothing in the
  other plane; the result has one plane, see docs/aerodynamics.md).
- It acts at the panel's centre of pressure; the body carryover ``K_B(W)`` is put there
  too (slender-body theory carries it over the root chord; the supersonic afterbody
  spreading of NACA Rep. 1307 is not modelled).
- *Control* (all-moving panels, deflection ``delta``): pitch/yaw force
  ``P CN_p S_p (k_W(B) + k_B(W))`` per rad of ``delta`` (m^2/rad), at the same station:
  for ``N >= 3`` the channel's command is mixed onto every panel as ``delta cos phi``.
- *Roll* (docs/theory.md, "Roll aerodynamics"): each panel's force acts at the roll arm
  ``r_j = r + y_cp`` (body radius plus the panel's spanwise centre of pressure). The
  per-panel slope used for roll is ``CN_p S_p k_W(B)``: a roll rate or a roll deflection
  changes the panels' own incidence without body upwash (like a deflection), and the
  carryover pressure on a circular body acts through its axis, so it has no roll moment.
  Roll damping ``sum_j CN_p S_p k_W(B) r_j^2 = N CN_p S_p k_W(B) r_j^2`` (m^4/rad);
  aileron effectiveness ``N CN_p S_p k_W(B) r_j`` (m^3/rad), positive: a positive roll
  deflection gives a positive roll moment.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

from servoelastic.aero.interference import Interference, interference, radius_ratio
from servoelastic.aero.panel import PanelGeometry, PanelLift, panel_lift
from servoelastic.aero.panel_subsonic import subsonic_panel
from servoelastic.aero.ranges import SUBSONIC_MAX_MACH, AeroRangeWarning
from servoelastic.aero.result import ControlInput, FinSetAero, PointLift, RollDamper
from servoelastic.vehicle import FinSet


@dataclass(frozen=True)
class FinSetContribution:
    """What one fin set adds to the vehicle's aerodynamics."""

    summary: FinSetAero
    point: PointLift
    controls: tuple[ControlInput, ...]
    roll_damper: RollDamper


def projection_factor(panels: int) -> float:
    """Panels' lift in one plane in units of one panel's: ``N/2`` (``N >= 3``), 2 for a pair."""
    return 2.0 if panels == 2 else panels / 2.0


def panel_geometry(fin_set: FinSet) -> PanelGeometry:
    """The exposed panel of a fin set."""
    return PanelGeometry(
        root_chord=fin_set.root_chord,
        tip_chord=fin_set.tip_chord,
        span=fin_set.span,
        tip_leading_edge_offset=fin_set.tip_leading_edge_offset,
    )


def _isolated_panel(panel: PanelGeometry, mach: float, overridden: bool) -> PanelLift:
    if not overridden:
        return panel_lift(panel, mach)
    # With the user's slope only the centre of pressure is taken from the theory, so its
    # warnings about the slope do not apply; where no theory applies, the subsonic
    # (planform) centre of pressure is used.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AeroRangeWarning)
        try:
            return panel_lift(panel, mach)
        except ValueError:
            return subsonic_panel(panel, min(mach, SUBSONIC_MAX_MACH))


def fin_set_aero(fin_set: FinSet, mach: float, body_radius: float) -> FinSetContribution:
    """Point lift, control inputs and roll damping of one fin set.

    Parameters
    ----------
    fin_set : FinSet
        Geometry in m; ``lift_slope`` (per rad, panel area) overrides the panel theory's
        slope (its centre of pressure still comes from the theory, without warnings, or
        from the planform formula of the subsonic method where no theory applies).
    mach : float
        Free-stream Mach number.
    body_radius : float
        Body radius at the fin root, m (0 without a body).

    Returns
    -------
    FinSetContribution
        Everything per unit dynamic pressure, SI (see the module docstring).
    """
    panel = panel_geometry(fin_set)
    isolated = _isolated_panel(panel, mach, overridden=fin_set.lift_slope is not None)
    slope = isolated.lift_slope if fin_set.lift_slope is None else fin_set.lift_slope
    method = isolated.method if fin_set.lift_slope is None else "user lift_slope override"
    factors: Interference = interference(radius_ratio(body_radius, fin_set.span))
    panel_force = slope * panel.area  # m^2/rad, isolated panel
    projection = projection_factor(fin_set.panels)
    station = fin_set.root_leading_edge + isolated.chordwise_cp
    normal_force_slope = projection * panel_force * (factors.K_WB + factors.K_BW)
    control_force = projection * panel_force * (factors.k_WB + factors.k_BW)
    roll_arm = body_radius + isolated.spanwise_cp
    roll_panel = panel_force * factors.k_WB
    damping = fin_set.panels * roll_panel * roll_arm**2
    roll_effectiveness = fin_set.panels * roll_panel * roll_arm
    controls = []
    for channel in fin_set.control:
        effectiveness = roll_effectiveness if channel == "roll" else control_force
        controls.append(ControlInput(fin_set.name, channel, station, effectiveness))
    summary = FinSetAero(
        name=fin_set.name,
        station=station,
        normal_force_slope=normal_force_slope,
        panel_lift_slope=slope,
        panel_area=panel.area,
        K_WB=factors.K_WB,
        K_BW=factors.K_BW,
        k_WB=factors.k_WB,
        k_BW=factors.k_BW,
        roll_arm=roll_arm,
        roll_damping=damping,
        roll_effectiveness=roll_effectiveness if "roll" in fin_set.control else 0.0,
        pitch_effectiveness=control_force if "pitch" in fin_set.control else 0.0,
        method=method,
    )
    return FinSetContribution(
        summary=summary,
        point=PointLift(fin_set.name, station, normal_force_slope),
        controls=tuple(controls),
        roll_damper=RollDamper(fin_set.name, station, damping),
    )

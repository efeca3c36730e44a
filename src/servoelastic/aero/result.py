"""The aerodynamic model's result: per unit dynamic pressure, SI, data only.

Built by ``servoelastic.aero.model.aerodynamics(aero, flight, cg_station) -> AeroResult``.
Normal force is positive in the lift sense (docs/theory.md, "Quasi-steady aerodynamics"); ``N(s) =
qbar * l(s) * alpha_loc``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from servoelastic.aero.gauss import gauss_legendre
from servoelastic.vehicle import FloatArray


@dataclass(frozen=True)
class PiecewiseLinear:
    """A function linear on each segment ``[start[k], end[k]]`` (may jump between segments).

    Segments do not overlap and are ordered; outside every segment the value is zero.
    Used for ``l(s)``, m^2/(m rad).
    """

    start: FloatArray
    end: FloatArray
    value_start: FloatArray
    value_end: FloatArray

    def __call__(self, station: FloatArray | float) -> FloatArray:
        """Value at stations (right-continuous at jumps)."""
        s = np.atleast_1d(np.asarray(station, dtype=float))
        out = np.zeros_like(s)
        if self.start.size == 0:
            return out
        k = np.searchsorted(self.start, s, side="right") - 1
        kc = np.clip(k, 0, self.start.size - 1)
        inside = (k >= 0) & (s < self.end[kc])
        a, b = self.start[kc], self.end[kc]
        va, vb = self.value_start[kc], self.value_end[kc]
        out[inside] = (va + (vb - va) * (s - a) / (b - a))[inside]
        return out

    def integrate(self, weight: object = None, order: int = 8) -> float:
        """``int l(s) w(s) ds`` by Gauss-Legendre on each segment (exact for polynomial w
        of degree < 2*order - 1 within a segment); ``weight`` is a vectorised callable or None
        (called once, with a 1-D array of all quadrature stations)."""
        if self.start.size == 0:
            return 0.0
        x, wq = gauss_legendre(order)
        a, b = self.start[:, None], self.end[:, None]
        s = 0.5 * (b - a) * x + 0.5 * (a + b)
        val = self.value_start[:, None] + (self.value_end - self.value_start)[:, None] * (s - a) / (
            b - a
        )
        w: FloatArray = np.ones_like(s)
        if weight is not None:
            values = weight(s.ravel())  # type: ignore[operator]
            w = np.broadcast_to(np.asarray(values, dtype=float), (s.size,)).reshape(s.shape)
        return float(np.sum(0.5 * (b - a) * wq * val * w))


@dataclass(frozen=True)
class PointLift:
    """A concentrated normal-force slope (a fin set, or the user's point data).

    Attributes
    ----------
    name : str
    station : float
        Centre of pressure, m aft of the nose tip.
    normal_force_slope : float
        Normal force per unit dynamic pressure per radian of angle of attack in one
        plane, body interference included, m^2/rad.
    """

    name: str
    station: float
    normal_force_slope: float


@dataclass(frozen=True)
class ControlInput:
    """Force (pitch/yaw: m^2/rad) or roll moment (roll: m^3/rad) per unit qbar per rad of
    deflection of one channel's surface, acting at ``station`` (m)."""

    name: str
    channel: str
    station: float
    effectiveness: float


@dataclass(frozen=True)
class RollDamper:
    """Roll damping of one fin set: roll moment ``-qbar * damping * p_local / u``.

    ``damping = sum_panels c_panel r_panel^2``, m^4/rad, with ``p_local`` the roll rate
    (rigid plus twist rate) at ``station`` (docs/theory.md, "Roll aerodynamics").
    """

    name: str
    station: float
    damping: float


@dataclass(frozen=True)
class FinSetAero:
    """Derived quantities of one fin set, for reports."""

    name: str
    station: float  # centre of pressure, m
    normal_force_slope: float  # m^2/rad, in one plane, interference included
    panel_lift_slope: float  # per rad, isolated panel on its own area
    panel_area: float  # m^2
    K_WB: float
    K_BW: float
    k_WB: float
    k_BW: float
    roll_arm: float  # m, from the body axis
    roll_damping: float  # m^4/rad
    roll_effectiveness: float  # m^3/rad (0 if not a roll control)
    pitch_effectiveness: float  # m^2/rad (0 if not a pitch control)
    method: str  # name of the panel lift-slope method used


@dataclass(frozen=True)
class AeroResult:
    """Everything aerodynamic, per unit dynamic pressure, about the CG ``cg_station``.

    The Table 1 integrals use the paper's ``x = s_cg - s`` (positive forward):
    ``normal_force_slope = L_alpha = int l ds + sum c_j`` (m^2/rad),
    ``M_alpha = int x l ds + sum x_j c_j`` (m^3/rad),
    ``I_alpha = int x^2 l ds + sum x_j^2 c_j`` (m^4/rad).
    """

    mach: float
    cg_station: float
    reference_diameter: float  # m, maximum body diameter
    distributed: PiecewiseLinear  # l(s), m^2/(m rad): body plus user tables
    points: tuple[PointLift, ...]
    controls: tuple[ControlInput, ...]
    roll_dampers: tuple[RollDamper, ...]
    fin_sets: tuple[FinSetAero, ...]
    normal_force_slope: float
    M_alpha: float
    I_alpha: float
    center_of_pressure_station: float
    static_margin_calibers: float
    body_normal_force_slope: float
    body_center_of_pressure_station: float

    def control_inputs(self, channel: str) -> tuple[ControlInput, ...]:
        """The control inputs of one channel."""
        return tuple(c for c in self.controls if c.channel == channel)

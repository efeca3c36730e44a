"""Wing-body interference factors of slender-body theory.

Pitts, W. C., Nielsen, J. N., and Kaattari, G. E., "Lift and Center of Pressure of
Wing-Body-Tail Combinations at Subsonic, Transonic, and Supersonic Speeds", NACA
Report 1307, 1957 (the slender-body closed forms; also Nielsen, *Missile Aerodynamics*,
1960, ch. 5). All factors are ratios to the lift of the *wing alone*: the two exposed
panels joined at their roots, without the body.

``tau = r / s`` is the body radius over the semispan measured from the body axis to the
panel tip (``s = r + span``), ``0 <= tau < 1``.

- ``K_W(B)``: lift on the panels, body and panels at angle of attack ``alpha``;
- ``K_B(W)``: lift carried over onto the body by the panels in that case;
- ``k_W(B)``: lift on the panels deflected by ``delta``, body at zero incidence;
- ``k_B(W)``: body carryover of the deflected panels.

Slender-body theory gives ``K_W(B) + K_B(W) = (1 + tau)^2`` and, by the reverse-flow
theorem, ``k_W(B) + k_B(W) = K_W(B)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: ``k_W(B)`` sums terms of order ``1/tau^2`` that cancel to order one: below this tau it
#: is interpolated linearly to its limit 1 at tau = 0 (cancellation error ~ eps/tau^2).
_TAU_SMALL = 1e-4


@dataclass(frozen=True)
class Interference:
    """The four slender-body interference factors at one ``tau`` (dimensionless)."""

    tau: float
    K_WB: float
    K_BW: float
    k_WB: float
    k_BW: float


def radius_ratio(body_radius: float, span: float) -> float:
    """``tau = r / (r + span)``: body radius (m) over semispan from the axis (m)."""
    return body_radius / (body_radius + span)


def K_wing_body(tau: float) -> float:
    """``K_W(B)``, panel lift with the body at angle of attack (NACA Rep. 1307, eq. 20)."""
    _check_tau(tau)
    if tau == 0.0:
        return 1.0  # no body: the panels are the wing alone
    # atan(0.5 (1/tau - tau)) = atan2(1 - tau^2, 2 tau) and tau^2 (1/tau - tau) = tau - tau^3
    # keep tiny tau free of overflow
    bracket = (
        (1.0 + tau**4) * (0.5 * math.atan2(1.0 - tau * tau, 2.0 * tau) + math.pi / 4.0)
        - (tau - tau**3)
        - 2.0 * tau * tau * math.atan(tau)
    )
    return 2.0 / math.pi * bracket / (1.0 - tau) ** 2


def K_body_wing(tau: float) -> float:
    """``K_B(W) = (1 + tau)^2 - K_W(B)``, body carryover at angle of attack."""
    return (1.0 + tau) ** 2 - K_wing_body(tau)


def k_wing_body(tau: float) -> float:
    """``k_W(B)``, panel lift of deflected panels, body at zero incidence.

    NACA Rep. 1307 (eq. 23) writes it in ``t = s / r = 1 / tau``:
    ``pi^2 k = pi^2 (t+1)^2/(4 t^2) + pi (t^2+1)^2/(t^2 (t-1)^2) asin(g)
    - 2 pi (t+1)/(t (t-1)) + (t^2+1)^2/(t^2 (t-1)^2) asin(g)^2
    - 4 (t+1)/(t (t-1)) asin(g) + 8/(t-1)^2 ln((t^2+1)/(2 t))``,
    ``g = (t^2-1)/(t^2+1)``.
    """
    _check_tau(tau)
    if tau < _TAU_SMALL:
        return 1.0 + (_k_wing_body(_TAU_SMALL) - 1.0) * tau / _TAU_SMALL
    return _k_wing_body(tau)


def _k_wing_body(tau: float) -> float:
    t = 1.0 / tau
    g = math.asin((t * t - 1.0) / (t * t + 1.0))
    a = (t * t + 1.0) ** 2 / (t * t * (t - 1.0) ** 2)
    b = (t + 1.0) / (t * (t - 1.0))
    total = (
        math.pi**2 / 4.0 * (t + 1.0) ** 2 / t**2
        + math.pi * a * g
        - 2.0 * math.pi * b
        + a * g * g
        - 4.0 * b * g
        + 8.0 / (t - 1.0) ** 2 * math.log((t * t + 1.0) / (2.0 * t))
    )
    return total / math.pi**2


def k_body_wing(tau: float) -> float:
    """``k_B(W) = K_W(B) - k_W(B)`` (reverse-flow theorem), body carryover of deflection."""
    return K_wing_body(tau) - k_wing_body(tau)


def interference(tau: float) -> Interference:
    """All four factors at ``tau`` (see the module docstring)."""
    K_WB = K_wing_body(tau)
    k_WB = k_wing_body(tau)
    # K_B(W) vanishes as tau -> 0; the difference of two O(1) numbers can round to -2e-16
    # there, and a carryover lift is never negative
    return Interference(
        tau=tau, K_WB=K_WB, K_BW=max((1.0 + tau) ** 2 - K_WB, 0.0), k_WB=k_WB, k_BW=K_WB - k_WB
    )


def _check_tau(tau: float) -> None:
    if not 0.0 <= tau < 1.0:
        raise ValueError(f"tau = r/s = {tau!r} must lie in [0, 1)")

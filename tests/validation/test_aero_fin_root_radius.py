"""The body radius a fin set's interference uses, on a body that flares or tapers under it.

Source: slender-body interference theory (Pitts, Nielsen & Kaattari, NACA Report 1307,
1957) is derived for a cylindrical body under the panel; for a body whose radius changes
under the root chord servoelastic documents (docs/aerodynamics.md, section "Body
interference: slender-body theory"; ``servoelastic.aero.fin_set``) that ``r`` is the body
radius at the **root chord's mid-point**, linear in the body table, and that it sets
``tau = r/(r + b)``, hence ``K_W(B)``, ``K_B(W)``, ``k_W(B)``, and the roll arm ``r + y_cp``.

The radius is computed here by hand from the table (the root chord contains a kink of the
body outline, so the mid-chord radius differs from the radius at either end of the root
and from the mean over the root chord), and ``K_W(B)`` from the report's closed form
written out below, independent of ``servoelastic.aero.interference``. The panel is flown
at Mach 0.5, where its spanwise cp is Barrowman's ``y_MAC`` (closed form). Tolerance
1e-12 relative: both sides are the same closed forms in double precision; taking the radius
at the root leading edge, trailing edge or the chord mean changes ``K_W(B)`` by more than
1e-3 here (asserted).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from servoelastic.aero.model import aerodynamics
from servoelastic.vehicle import Aerodynamics, Body, FinSet, Flight

FLIGHT = Flight(mach=0.5, speed=170.0)
ROOT_LE, ROOT_CHORD, TIP_CHORD, SPAN, TIP_OFFSET = 3.0, 0.4, 0.2, 0.25, 0.2
#: body tables: (station m, radius m); each has a kink at 3.1 m, inside the root chord
#: 3.0 .. 3.4 m, so the radius is piecewise linear under the fin.
FLARE = (np.array([0.0, 0.6, 3.1, 3.4]), np.array([0.0, 0.1, 0.1, 0.2]))
BOATTAIL = (np.array([0.0, 0.6, 3.1, 3.4]), np.array([0.0, 0.15, 0.15, 0.09]))


def _radius_by_hand(stations: np.ndarray, radii: np.ndarray, s: float) -> float:
    """Linear interpolation in the table, written out (the segment containing ``s``)."""
    k = int(np.searchsorted(stations, s)) - 1
    f = (s - stations[k]) / (stations[k + 1] - stations[k])
    return float(radii[k] + f * (radii[k + 1] - radii[k]))


def _k_wing_body(tau: float) -> float:
    """NACA Report 1307, ``K_W(B)`` (docs/aerodynamics.md)."""
    t = 1.0 / tau - tau
    bracket = (1.0 + tau**4) * (math.atan(0.5 * t) / 2.0 + math.pi / 4.0) - tau**2 * (
        t + 2.0 * math.atan(tau)
    )
    return 2.0 / math.pi * bracket / (1.0 - tau) ** 2


def _fin_set() -> FinSet:
    return FinSet(
        "tail", 4, ROOT_LE, ROOT_CHORD, TIP_CHORD, SPAN, TIP_OFFSET, control=("pitch", "roll")
    )


@pytest.mark.parametrize("table", [FLARE, BOATTAIL], ids=["flare", "boattail"])
def test_interference_uses_the_radius_at_the_root_mid_chord(
    table: tuple[np.ndarray, np.ndarray],
) -> None:
    stations, radii = table
    result = aerodynamics(
        Aerodynamics(body=Body(stations, radii), fin_sets=(_fin_set(),)), FLIGHT, 1.8
    )
    fin = result.fin_sets[0]
    r_mid = _radius_by_hand(stations, radii, ROOT_LE + 0.5 * ROOT_CHORD)
    expected = _k_wing_body(r_mid / (r_mid + SPAN))
    assert fin.K_WB == pytest.approx(expected, rel=1e-12)
    # slender-body identity K_W(B) + K_B(W) = (1 + tau)^2 with the same radius
    tau = r_mid / (r_mid + SPAN)
    assert fin.K_WB + fin.K_BW == pytest.approx((1.0 + tau) ** 2, rel=1e-12)
    # roll arm: body radius at the root plus Barrowman's spanwise cp
    y_mac = SPAN / 3.0 * (ROOT_CHORD + 2.0 * TIP_CHORD) / (ROOT_CHORD + TIP_CHORD)
    assert fin.roll_arm == pytest.approx(r_mid + y_mac, rel=1e-12)


@pytest.mark.parametrize("table", [FLARE, BOATTAIL], ids=["flare", "boattail"])
def test_the_other_candidate_radii_would_be_told_apart(
    table: tuple[np.ndarray, np.ndarray],
) -> None:
    """The body shapes discriminate: the radius at the root leading edge, at its trailing
    edge and the mean over the root chord each give a ``K_W(B)`` more than 1e-3 away
    from the mid-chord one, so the test above fails for any of them."""
    stations, radii = table
    chord = np.linspace(ROOT_LE, ROOT_LE + ROOT_CHORD, 4001)
    profile = np.array([_radius_by_hand(stations, radii, s) for s in chord])
    mean = float(np.sum(0.5 * (profile[1:] + profile[:-1]) * np.diff(chord)) / ROOT_CHORD)
    candidates = [profile[0], profile[-1], mean]
    r_mid = _radius_by_hand(stations, radii, ROOT_LE + 0.5 * ROOT_CHORD)
    k_mid = _k_wing_body(r_mid / (r_mid + SPAN))
    for r in candidates:
        assert abs(_k_wing_body(r / (r + SPAN)) / k_mid - 1.0) > 1e-3

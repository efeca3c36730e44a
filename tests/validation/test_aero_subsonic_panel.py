"""The subsonic fin panel against the closed forms it documents, on swept, tapered panels.

Sources, written out here from the textbook formulas rather than from the code:

- Lift slope: Diederich's lifting-surface interpolation (NACA TN 2335, 1951) in Helmbold's
  form, as Barrowman (1967) uses it for fins, "The practical calculation of the aerodynamic
  characteristics of slender finned vehicles":
  ``CN_alpha = 2 pi A / (2 + sqrt(4 + (beta A / cos(Lambda_c/2))^2))`` per rad on the
  area of one panel, ``beta = sqrt(1 - M^2)``, ``A = (2 b)^2 / (2 S_p)`` the aspect ratio of
  the two panels joined at the root (the isolated panel is half of that wing), and
  ``Lambda_c/2`` the sweep of the mid-chord line. This is the form the code implements
  (``servoelastic.aero.panel_subsonic``, docs/aerodynamics.md).
- Centre of pressure: Barrowman (1967), trapezoidal fin, chordwise from the root leading
  edge ``X_f = (X_R/3) (C_R + 2 C_T)/(C_R + C_T) + (1/6) [C_R + C_T - C_R C_T/(C_R + C_T)]``
  (``X_R`` the tip leading-edge offset); spanwise at the mean aerodynamic chord,
  ``y_MAC = (b/3) (C_R + 2 C_T)/(C_R + C_T)``.

The geometry here is given by its sweep angle and taper, and the mid-chord sweep is derived
by trigonometry from the leading-edge sweep, so the test does not share the code's
``midchord_slope`` arithmetic. Tolerance 1e-12 relative: both sides evaluate the same closed
form in double precision (a few operations, round-off ~1e-15); any wrong factor, sign or
term is an O(1e-2) or larger change at these geometries (see the mutation notes in the
docstrings).
"""

from __future__ import annotations

import math

import pytest

from servoelastic.aero.panel import PanelGeometry, panel_lift

#: (root chord m, taper ratio, span m, leading-edge sweep deg): a low-aspect-ratio swept
#: tail fin, a moderately swept trapezoid and a clipped delta (both strongly tapered and
#: swept, so the sweep, taper and tip terms all carry weight).
GEOMETRIES = [
    (0.30, 0.50, 0.20, 45.0),
    (0.50, 0.30, 0.45, 30.0),
    (0.40, 0.10, 0.25, 58.0),
]
MACHS = [0.2, 0.5, 0.8]


def _panel(root: float, taper: float, span: float, sweep_le_deg: float) -> PanelGeometry:
    tip = taper * root
    return PanelGeometry(root, tip, span, span * math.tan(math.radians(sweep_le_deg)))


def _helmbold(root: float, taper: float, span: float, sweep_le_deg: float, mach: float) -> float:
    tip = taper * root
    area = 0.5 * span * (root + tip)
    aspect = (2.0 * span) ** 2 / (2.0 * area)
    # mid-chord line: from the root's mid-chord to the tip's, over the span
    x_tip_le = span * math.tan(math.radians(sweep_le_deg))
    sweep_mid = math.atan2(x_tip_le + tip / 2.0 - root / 2.0, span)
    beta = math.sqrt(1.0 - mach**2)
    return (
        2.0 * math.pi * aspect / (2.0 + math.sqrt(4.0 + (beta * aspect / math.cos(sweep_mid)) ** 2))
    )


def _barrowman_cp(
    root: float, taper: float, span: float, sweep_le_deg: float
) -> tuple[float, float]:
    tip = taper * root
    x_r = span * math.tan(math.radians(sweep_le_deg))
    x_f = (
        x_r / 3.0 * (root + 2.0 * tip) / (root + tip)
        + (root + tip - root * tip / (root + tip)) / 6.0
    )
    y_mac = span / 3.0 * (root + 2.0 * tip) / (root + tip)
    return x_f, y_mac


@pytest.mark.parametrize("mach", MACHS)
@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_lift_slope_is_the_diederich_helmbold_formula(
    geometry: tuple[float, float, float, float], mach: float
) -> None:
    """Catches a dropped ``beta``, ``cos`` instead of ``1/cos`` of the sweep, the leading-edge
    sweep in place of the mid-chord sweep, ``pi`` for ``2 pi`` or ``A`` of one panel."""
    lift = panel_lift(_panel(*geometry), mach)
    assert lift.lift_slope == pytest.approx(_helmbold(*geometry, mach), rel=1e-12)


@pytest.mark.parametrize("mach", MACHS)
@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_centre_of_pressure_is_barrowmans(
    geometry: tuple[float, float, float, float], mach: float
) -> None:
    """Chordwise (m aft of the root leading edge) and spanwise (m from the root chord): catches
    a flipped sign of the ``C_R C_T`` term, ``1/3`` for ``1/6``, or the tip/root weights
    swapped."""
    lift = panel_lift(_panel(*geometry), mach)
    x_f, y_mac = _barrowman_cp(*geometry)
    assert lift.chordwise_cp == pytest.approx(x_f, rel=1e-12)
    assert lift.spanwise_cp == pytest.approx(y_mac, rel=1e-12)


def test_the_geometries_discriminate() -> None:
    """The checks above have teeth: at these geometries the compressibility and sweep terms
    each move the slope by more than 1 % and the tip-offset term moves the cp by more than
    10 % of the root chord, far above the 1e-12 tolerance."""
    for root, taper, span, sweep in GEOMETRIES:
        slow = _helmbold(root, taper, span, sweep, 0.01)
        fast = _helmbold(root, taper, span, sweep, 0.8)
        unswept = _helmbold(root, taper, span, 0.0, 0.8)
        assert fast / slow - 1.0 > 0.01
        assert abs(unswept / fast - 1.0) > 0.01
        x_f, _ = _barrowman_cp(root, taper, span, sweep)
        x_f0, _ = _barrowman_cp(root, taper, span, 0.0)
        assert x_f - x_f0 > 0.1 * root

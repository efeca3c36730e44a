"""Invariants of the aerodynamic model over random geometry (Hypothesis)."""

from __future__ import annotations

import math
import warnings

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

from servoelastic.aero.interference import interference
from servoelastic.aero.model import aerodynamics
from servoelastic.aero.panel import PanelGeometry, panel_lift
from servoelastic.aero.piecewise import from_table, sum_piecewise
from servoelastic.aero.ranges import AeroRangeWarning
from servoelastic.vehicle import Aerodynamics, Body, FinSet, Flight

lengths = st.floats(0.05, 2.0)
SETTINGS = settings(max_examples=30, deadline=None)


@SETTINGS
@example(1e-16)  # regression: K_B(W) once rounded to -2.2e-16 here
@given(st.floats(0.0, 0.95))
def test_interference_identities(tau: float) -> None:
    """K_W(B) + K_B(W) = (1 + tau)^2, k_W(B) + k_B(W) = K_W(B), all factors positive."""
    f = interference(tau)
    assert math.isclose(f.K_WB + f.K_BW, (1 + tau) ** 2, rel_tol=1e-12)
    assert math.isclose(f.k_WB + f.k_BW, f.K_WB, rel_tol=1e-12)
    assert min(f.K_WB, f.k_WB) >= 0.9 and min(f.K_BW, f.k_BW) >= 0.0


@SETTINGS
@given(lengths, st.floats(0.0, 1.0), lengths, st.floats(-0.3, 1.5), st.floats(0.3, 4.0))
def test_panel_cp_on_planform(
    root: float, taper: float, span: float, sweep: float, mach: float
) -> None:
    """Panel slope positive; centre of pressure inside the panel's chordwise and spanwise
    extent (a positive loading's centroid lies in the planform's bounding box)."""
    offset = sweep * span
    panel = PanelGeometry(root, taper * root, span, offset)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AeroRangeWarning)
        try:
            result = panel_lift(panel, mach)
        except ValueError:
            return  # forward-swept subsonic leading edge: no method (checked elsewhere)
    assert result.lift_slope > 0.0
    assert min(0.0, offset) - 1e-9 <= result.chordwise_cp <= max(root, offset + taper * root) + 1e-9
    assert 0.0 < result.spanwise_cp < span


@SETTINGS
@given(st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=8), st.floats(0.0, 3.0))
def test_sum_piecewise_matches_pointwise(values: list[float], shift: float) -> None:
    """The merged sum equals the pointwise sum everywhere and integrates additively."""
    n = len(values)
    f = from_table(np.linspace(0.0, 2.0, n), np.array(values))
    g = from_table(np.linspace(shift, shift + 1.0, n), np.array(values[::-1]))
    total = sum_piecewise([f, g])
    s = np.linspace(-0.5, 4.5, 97)
    np.testing.assert_allclose(total(s), f(s) + g(s), atol=1e-12)
    assert math.isclose(total.integrate(), f.integrate() + g.integrate(), abs_tol=1e-12)


@SETTINGS
@given(st.floats(0.3, 5.0), st.floats(0.5, 4.0))
def test_geometric_scaling(scale: float, mach: float) -> None:
    """Scaling every length by lambda scales L_alpha by lambda^2, M_alpha by lambda^3,
    I_alpha by lambda^4 and stations by lambda; the static margin is unchanged. Tolerance
    1e-6 relative: rounding moves the quadrature's kink splits (its accuracy is ~1e-5)."""

    def vehicle(k: float) -> Aerodynamics:
        body = Body(k * np.array([0.0, 0.5, 3.0]), k * np.array([0.0, 0.08, 0.08]))
        fin = FinSet("tail", 4, k * 2.6, k * 0.3, k * 0.15, k * 0.2, k * 0.15, control=("roll",))
        return Aerodynamics(body=body, fin_sets=(fin,))

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AeroRangeWarning)
        one = aerodynamics(vehicle(1.0), Flight(mach, 600.0), 1.5)
        big = aerodynamics(vehicle(scale), Flight(mach, 600.0), 1.5 * scale)
    assert math.isclose(big.normal_force_slope, scale**2 * one.normal_force_slope, rel_tol=1e-6)
    assert math.isclose(big.M_alpha, scale**3 * one.M_alpha, rel_tol=1e-6)
    assert math.isclose(big.I_alpha, scale**4 * one.I_alpha, rel_tol=1e-6)
    assert math.isclose(big.static_margin_calibers, one.static_margin_calibers, rel_tol=1e-6)
    assert math.isclose(
        big.roll_dampers[0].damping, scale**4 * one.roll_dampers[0].damping, rel_tol=1e-6
    )

"""The fin's supersonic pressure law on its modes (servoelastic.fins.aero).

Sources: Ackeret's 2-D supersonic lift slope ``C_L = 4 alpha / beta`` (the issue's sign
convention: a rigid nose-up pitch ``alpha`` is ``w = -alpha x``); the project's panel theory
(:mod:`servoelastic.aero.panel_supersonic`, Evvard's source integral) for the 3-D panel with
its tip, whose rectangular-wing closed form is ``(4/beta)(1 - 1/(2 A beta))`` (Jones and
Cohen, *High Speed Wing Theory*, 1960); first-order piston theory ``4/M`` (Ashley and
Zartarian 1956, DOI 10.2514/8.3740). docs/theory.md, "Flexible fins: aerodynamics and
flutter".
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from fin_fixtures import Trapezoid, rigid_modes
from servoelastic.aero.panel_geometry import PanelGeometry
from servoelastic.aero.panel_supersonic import supersonic_panel
from servoelastic.fins.aero import fin_aero, pressure_factors, range_warnings

RECTANGLE = Trapezoid(root_chord=0.2, tip_chord=0.2, span=0.3, sweep=0.0)
#: the bundled example's tail fin (src/servoelastic/cases/example.toml)
EXAMPLE_FIN = Trapezoid(root_chord=0.42, tip_chord=0.19, span=0.36, sweep=0.23)


def _lift_slope(g: Trapezoid, mach: float, theory: str = "quasi-steady") -> float:
    """Normal-force slope per rad on the panel's area of a rigid nose-up pitch."""
    aero = fin_aero(rigid_modes(g), mach, theory)
    # pitch coordinate q = -alpha (w = x q); the lift is the plunge mode's force
    return -float(aero.stiffness[0, 1]) / g.area


@pytest.mark.parametrize("mach", [1.3, 2.0, 4.7])
def test_rigid_pitch_gives_ackerets_lift_slope(mach: float) -> None:
    beta = math.sqrt(mach * mach - 1.0)
    for g in (RECTANGLE, EXAMPLE_FIN):
        assert _lift_slope(g, mach) == pytest.approx(4.0 / beta, rel=1e-12)


@pytest.mark.parametrize("mach", [1.5, 2.0, 3.0])
def test_rectangle_exceeds_the_panel_theory_by_its_tip_loss(mach: float) -> None:
    # the pressure law is local (strip theory): no tip relief, so it exceeds the 3-D panel
    # by exactly the rectangle's tip loss 1/(2 A beta), A the joined wing's aspect ratio
    beta = math.sqrt(mach * mach - 1.0)
    panel = PanelGeometry(0.2, 0.2, 0.3, 0.0)
    lift = supersonic_panel(panel, mach)
    tip_loss = 1.0 / (2.0 * panel.wing_aspect_ratio * beta)
    # 5e-5: the panel code's quadrature, as in tests/validation/test_aero_panel.py
    assert lift.lift_slope / _lift_slope(RECTANGLE, mach) == pytest.approx(1.0 - tip_loss, rel=5e-5)


def test_example_fin_against_the_panel_theory_within_the_documented_difference() -> None:
    # docs/fins.md: the example's tail panel (Evvard, tip relief) carries less lift than the
    # strip law: 13.6 % at Mach 1.5, 6.7 % at 2, 2.0 % at 4.7 (regression of the measured
    # ratios 0.8644, 0.9334, 0.9800); the loss shrinks as the tip's Mach cone narrows
    g = EXAMPLE_FIN
    panel = PanelGeometry(g.root_chord, g.tip_chord, g.span, g.sweep)
    ratios = [
        supersonic_panel(panel, mach).lift_slope / _lift_slope(g, mach) for mach in (1.5, 2.0, 4.7)
    ]
    assert ratios == pytest.approx([0.8644, 0.9334, 0.9800], abs=1e-4)


def test_the_pitch_moment_acts_at_the_area_centroid() -> None:
    # uniform loading of a rigid pitch: centre of pressure at the planform's centroid
    g = EXAMPLE_FIN
    aero = fin_aero(rigid_modes(g), 2.0)
    x, _, w = rigid_modes(g).quadrature()
    centroid = float(np.sum(w * x) / np.sum(w))
    assert aero.stiffness[1, 1] / aero.stiffness[0, 1] == pytest.approx(centroid, rel=1e-12)


def test_damping_is_dissipative_above_root_two_and_feeds_energy_below() -> None:
    modes = rigid_modes(EXAMPLE_FIN, pivot=0.1)
    for mach, sign in ((1.3, -1.0), (1.5, 1.0), (3.0, 1.0)):
        aero = fin_aero(modes, mach)
        # the aerodynamic damping matrix is -qbar C / u: dissipative when -C is PSD
        eig = np.linalg.eigvalsh(-0.5 * (aero.damping + aero.damping.T))
        assert np.all(sign * eig > 0.0)
    # exactly at sqrt 2 the quasi-steady damping vanishes
    assert pressure_factors(math.sqrt(2.0))[1] == pytest.approx(0.0, abs=1e-14)


def test_quasi_steady_damping_factor() -> None:
    mach = 2.0
    a_k, a_c = pressure_factors(mach)
    assert a_k == pytest.approx(4.0 / math.sqrt(3.0), rel=1e-15)
    assert a_c == pytest.approx(4.0 / math.sqrt(3.0) * 2.0 / 3.0, rel=1e-15)
    gram = fin_aero(rigid_modes(RECTANGLE), mach).damping[0, 0]
    assert gram == pytest.approx(-a_c * RECTANGLE.area, rel=1e-12)


def test_piston_theory_is_the_high_mach_limit() -> None:
    assert pressure_factors(3.0, "piston") == (4.0 / 3.0, 4.0 / 3.0)
    for mach, rel in ((5.0, 0.05), (20.0, 0.003)):
        qs, piston = pressure_factors(mach), pressure_factors(mach, "piston")
        assert piston[0] == pytest.approx(qs[0], rel=rel)
        assert piston[1] == pytest.approx(qs[1], rel=rel)
    assert _lift_slope(RECTANGLE, 3.0, "piston") == pytest.approx(4.0 / 3.0, rel=1e-12)


def test_range_warnings() -> None:
    assert range_warnings(2.0) == ()
    assert range_warnings(0.5) == ()  # the doublet-lattice method's range
    assert "transonic" in range_warnings(1.0)[0] and "interpolated" in range_warnings(1.0)[0]
    assert "negative" in range_warnings(1.3)[0]
    assert range_warnings(1.5) == ()
    assert "piston" in range_warnings(1.5, "piston")[0]
    with pytest.raises(ValueError, match=r"Mach >= 1\.2"):
        pressure_factors(1.1)
    with pytest.raises(ValueError, match="theory"):
        pressure_factors(2.0, "strip")


def test_modal_integrals_are_cached_per_mode_set() -> None:
    """The integrals are computed once per mode set object and Gauss order (the matched
    envelope rebuilds the fin's aerodynamics at every speed): a second call gives the same
    read-only arrays; another mode set or order its own, equal to a fresh computation."""
    from servoelastic.fins.aero import modal_integrals
    from servoelastic.fins.modes import FinGeometry, fin_modes
    from servoelastic.vehicle.fins import FinPlate

    geometry = FinGeometry(0.42, 0.19, 0.36, 0.23)
    thin, thick = (  # a uniform and a tapered plate: different mode shapes
        fin_modes(geometry, FinPlate.isotropic(0.006, 18.6e9, 0.12, 1850.0, tip_thickness=t), 4)
        for t in (0.006, 0.002)
    )
    first = modal_integrals(thin)
    assert all(a is b for a, b in zip(first, modal_integrals(thin), strict=True))
    assert not first[0].flags.writeable
    x, y, weight = thick.quadrature(12)
    w, dwdx, _ = thick.shapes(x, y)
    other = modal_integrals(thick, 12)
    assert np.allclose(other[0], (w * weight) @ dwdx.T, rtol=0, atol=1e-15)
    assert not np.allclose(modal_integrals(thick)[0], first[0])

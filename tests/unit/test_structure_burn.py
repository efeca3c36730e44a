"""Mass properties and modes through the burn: exact for a uniform grain."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from servoelastic.structure.massprops import mass_properties
from servoelastic.structure.modes import free_free_modes
from servoelastic.vehicle import PointMass, Propellant, Structure

# dry rod: 10 kg/m over 0..4 m (40 kg) with a 5 kg point mass at 3.5 m; grain 1..3 m, 24 kg
DRY = Structure(
    station=np.array([0.0, 4.0]),
    mass_per_length=np.array([10.0, 10.0]),
    bending_stiffness=np.array([2e5, 2e5]),
    torsional_stiffness=np.array([1e5, 1e5]),
    roll_inertia_per_length=np.array([0.1, 0.1]),
    point_masses=(PointMass(3.5, 5.0),),
)
GRAIN = Propellant(start=1.0, end=3.0, mass=24.0, roll_inertia_per_length=0.3)
WITH_GRAIN = replace(DRY, propellant=(GRAIN,))


def _hand(fraction: float) -> tuple[float, float, float, float]:
    """Hand formulas: rod (40 kg, centre 2 m, L 4 m), point (5 kg at 3.5 m), grain
    (24 f kg, centre 2 m, L 2 m): mass, CG, pitch inertia sum m (d^2 + L^2/12), roll."""
    g = 24.0 * fraction
    mass = 40.0 + 5.0 + g
    cg = (40.0 * 2.0 + 5.0 * 3.5 + g * 2.0) / mass
    pitch = (
        40.0 * ((2.0 - cg) ** 2 + 16.0 / 12.0)
        + 5.0 * (3.5 - cg) ** 2
        + g * ((2.0 - cg) ** 2 + 4.0 / 12.0)
    )
    roll = 0.1 * 4.0 + 0.3 * fraction * 2.0
    return mass, cg, pitch, roll


@pytest.mark.parametrize("fraction", [0.0, 0.3, 1.0])
def test_mass_properties_of_a_uniform_grain_match_hand_formulas(fraction: float) -> None:
    props = mass_properties(replace(WITH_GRAIN, propellant_fraction=fraction))
    mass, cg, pitch, roll = _hand(fraction)
    assert props.mass == pytest.approx(mass, rel=1e-14)
    assert props.cg_station == pytest.approx(cg, rel=1e-14)
    assert props.pitch_inertia == pytest.approx(pitch, rel=1e-13)
    assert props.roll_inertia == pytest.approx(roll, rel=1e-14)


def test_burn_out_equals_dry_and_ignition_equals_dry_plus_grain() -> None:
    dry = mass_properties(DRY)
    assert mass_properties(replace(WITH_GRAIN, propellant_fraction=0.0)) == pytest.approx(dry)
    loaded = mass_properties(WITH_GRAIN)
    assert loaded.mass == pytest.approx(dry.mass + 24.0, rel=1e-14)


def test_modes_at_burn_out_equal_the_dry_modes_and_the_grain_lowers_them() -> None:
    dry = free_free_modes(DRY, 3, 2)
    # the grain ends are nodes, so the burnt-out mesh differs from the dry one: same
    # frequencies to the mesh's convergence (1e-7, docs/structure.md), not bitwise
    out = free_free_modes(replace(WITH_GRAIN, propellant_fraction=0.0), 3, 2)
    np.testing.assert_allclose(out.bending_frequency, dry.bending_frequency, rtol=1e-7)
    np.testing.assert_allclose(out.torsion_frequency, dry.torsion_frequency, rtol=1e-7)
    loaded = free_free_modes(WITH_GRAIN, 3, 2)
    assert np.all(loaded.bending_frequency < dry.bending_frequency)
    assert np.all(loaded.torsion_frequency < dry.torsion_frequency)
    assert loaded.mass == pytest.approx(69.0)


def test_grain_equals_the_same_mass_in_the_tables() -> None:
    # a grain over the whole rod is the same as a heavier table: same modes
    whole = replace(DRY, propellant=(Propellant(0.0, 4.0, 20.0, 0.05),), propellant_fraction=0.5)
    table = replace(
        DRY,
        mass_per_length=np.array([12.5, 12.5]),
        roll_inertia_per_length=np.array([0.125, 0.125]),
    )
    a, b = free_free_modes(whole, 3, 2), free_free_modes(table, 3, 2)
    np.testing.assert_allclose(a.bending_frequency, b.bending_frequency, rtol=1e-12)
    np.testing.assert_allclose(a.torsion_frequency, b.torsion_frequency, rtol=1e-12)

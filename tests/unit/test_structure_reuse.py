"""Modes of a structure that differs from a solved one only in bending, without a new solve.

Independent computation: :func:`servoelastic.structure.modes.free_free_modes` solved again
for the changed structure.

- A stiffness table scaled by one factor ``c``: the eigenproblem ``(cK) x = w^2 M x`` has
  the solved shapes and ``w^2`` times ``c`` (the closed form), so the bending frequencies
  must agree with a new solve to rounding (1e-12 relative: the subspace iteration stops at
  a 1e-10 change of its Ritz values per pass, and the values converge as the square of the
  vectors). The shapes and generalised masses of two solves agree only to the iteration's
  own convergence (1.6e-10 measured at c = 0.9): 1e-9 relative.
- Any other bending-only change: the bending modes are solved again and the torsion modes
  kept, which is what a new solve computes (bending and torsion are solved independently):
  equal bit for bit.
"""

from __future__ import annotations

from dataclasses import fields, replace

import numpy as np
import pytest

from servoelastic.case.load import load_case
from servoelastic.structure.modes import free_free_modes
from servoelastic.structure.reuse import (
    bending_only_change,
    modes_from_solved,
    stiffness_factor,
)


@pytest.fixture(scope="module")
def solved():
    vehicle = load_case(None)
    structure, analysis = vehicle.structure, vehicle.analysis
    counts = (analysis.bending_modes, analysis.torsion_modes)
    assert counts[1] > 0  # the bundled example has torsion modes to keep
    return structure, counts, free_free_modes(structure, *counts)


@pytest.mark.parametrize("factor", [0.9, 1.05, 2.0])
def test_a_scaled_stiffness_scales_the_frequencies_only(solved, factor) -> None:
    structure, counts, modes = solved
    new = replace(
        structure, bending_stiffness=np.array([v * factor for v in structure.bending_stiffness])
    )
    assert stiffness_factor(structure, new) == pytest.approx(factor, rel=1e-15)
    fast, how = modes_from_solved(structure, modes, new, *counts)
    assert how == "scaled"
    fresh = free_free_modes(new, *counts)
    np.testing.assert_allclose(fast.bending_frequency, fresh.bending_frequency, rtol=1e-12)
    np.testing.assert_allclose(
        fast.bending_frequency, modes.bending_frequency * np.sqrt(factor), rtol=1e-15
    )
    scale = np.max(np.abs(fresh.bending_dofs))
    np.testing.assert_allclose(fast.bending_dofs, fresh.bending_dofs, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(
        fast.bending_generalized_mass, fresh.bending_generalized_mass, rtol=1e-9
    )
    for name in ("mass", "cg_station", "pitch_inertia", "roll_inertia"):
        assert getattr(fast, name) == getattr(fresh, name)
    np.testing.assert_array_equal(fast.torsion_frequency, fresh.torsion_frequency)


def test_another_bending_change_keeps_the_torsion_modes_exactly(solved) -> None:
    structure, counts, modes = solved
    taper = np.linspace(0.9, 1.1, structure.bending_stiffness.size)
    new = replace(
        structure, bending_stiffness=structure.bending_stiffness * taper, bending_damping_ratio=0.03
    )
    assert bending_only_change(structure, new) and stiffness_factor(structure, new) is None
    fast, how = modes_from_solved(structure, modes, new, *counts)
    assert how == "bending"
    fresh = free_free_modes(new, *counts)
    for f in fields(fresh):
        a, b = getattr(fast, f.name), getattr(fresh, f.name)
        if b is None:
            assert a is None
        else:
            np.testing.assert_array_equal(np.asarray(a), np.asarray(b), err_msg=f.name)


def test_a_mass_change_is_solved_again(solved) -> None:
    structure, counts, modes = solved
    heavier = replace(structure, mass_per_length=structure.mass_per_length * 1.1)
    assert not bending_only_change(structure, heavier)
    assert stiffness_factor(structure, heavier) is None
    got, how = modes_from_solved(structure, modes, heavier, *counts)
    assert how == "solved"
    fresh = free_free_modes(heavier, *counts)
    np.testing.assert_array_equal(got.bending_frequency, fresh.bending_frequency)
    assert got.mass == fresh.mass != modes.mass
    # also a scaled stiffness with a mass change: not a factor of the solved structure
    both = replace(heavier, bending_stiffness=structure.bending_stiffness * 1.2)
    assert stiffness_factor(structure, both) is None


def test_a_torsion_change_is_not_bending_only(solved) -> None:
    structure, _, _ = solved
    assert structure.torsional_stiffness is not None
    stiffer = replace(structure, torsional_stiffness=structure.torsional_stiffness * 1.1)
    assert not bending_only_change(structure, stiffer)


def test_equal_data_in_other_bytes_is_still_bending_only(solved) -> None:
    # the pickles' comparison is a shortcut for equal bytes; equal data in other bytes (a
    # zero of the other sign, an int for a float) is found equal by the field-by-field walk
    structure, _, _ = solved
    stations = np.array(structure.station, dtype=float)
    assert stations[0] == 0.0
    stations[0] = -0.0
    signed = replace(structure, station=stations, bending_stiffness=structure.bending_stiffness * 2)
    assert bending_only_change(structure, signed)
    assert stiffness_factor(structure, signed) == pytest.approx(2.0)
    assert bending_only_change(structure, replace(structure))


def test_same_data_walks_what_does_not_pickle_or_pickles_otherwise() -> None:
    """``same_data`` compares pickles first; data that does not pickle (a read-only mapping)
    and equal data in other bytes are walked field by field, and a difference anywhere is
    found either way."""
    from types import MappingProxyType

    from servoelastic.structure.reuse import same_data
    from servoelastic.vehicle import PointMass

    a = PointMass(station=1.0, mass=2.0, pitch_inertia=0.0, roll_inertia=0.1)
    assert same_data(a, replace(a))
    assert same_data(a, replace(a, pitch_inertia=-0.0))  # other bytes, equal data
    assert not same_data(a, replace(a, mass=2.5))
    unpicklable = (MappingProxyType({"k": 1.0}), np.array([0.0, 1.0]))
    assert same_data(unpicklable, (unpicklable[0], np.array([-0.0, 1.0])))
    assert not same_data(unpicklable, (unpicklable[0], np.array([0.0, 2.0])))

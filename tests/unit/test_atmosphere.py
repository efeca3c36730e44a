"""Standard atmosphere: layer continuity, inversion, offsets, range errors, dynamic pressure."""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.atmosphere import (
    EARTH_RADIUS,
    MAX_ALTITUDE,
    MIN_PRESSURE,
    SEA_LEVEL_PRESSURE,
    altitude_at_pressure,
    matched_dynamic_pressure,
    standard_atmosphere,
)

BOUNDARIES_GEOPOTENTIAL = [11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0]


@pytest.mark.parametrize("height", BOUNDARIES_GEOPOTENTIAL)
def test_layers_continuous_at_boundaries(height: float) -> None:
    """Each quantity 1 mm below and above a boundary agrees to 1e-6 relative: a wrong base
    pressure or lapse rate in either layer would jump by far more."""
    z = EARTH_RADIUS * height / (EARTH_RADIUS - height)
    below, above = standard_atmosphere(z - 1e-3), standard_atmosphere(z + 1e-3)
    for name in ("temperature", "pressure", "density", "speed_of_sound"):
        assert float(getattr(below, name)) == pytest.approx(float(getattr(above, name)), rel=1e-6)


def test_shapes_follow_input() -> None:
    assert standard_atmosphere(1000.0).pressure.shape == ()
    assert standard_atmosphere(np.zeros((2, 3))).density.shape == (2, 3)


def test_pressure_decreases_monotonically() -> None:
    p = standard_atmosphere(np.linspace(0.0, MAX_ALTITUDE, 2001)).pressure
    assert np.all(np.diff(p) < 0.0)


def test_altitude_at_pressure_inverts() -> None:
    """Round trip altitude -> pressure -> altitude to 1 micrometre across all layers."""
    z = np.linspace(0.0, MAX_ALTITUDE, 517)
    back = altitude_at_pressure(standard_atmosphere(z).pressure)
    np.testing.assert_allclose(back, z, atol=1e-6)
    assert altitude_at_pressure(SEA_LEVEL_PRESSURE) == pytest.approx(0.0, abs=1e-9)
    assert altitude_at_pressure(MIN_PRESSURE) == pytest.approx(MAX_ALTITUDE, abs=1e-6)


def test_offset_keeps_pressure_and_changes_density() -> None:
    """Hot day (+15 K): pressure unchanged, density scales by T/(T+15), sound speed by sqrt."""
    cold, hot = standard_atmosphere(5000.0), standard_atmosphere(5000.0, temperature_offset=15.0)
    assert float(hot.pressure) == float(cold.pressure)
    assert float(hot.temperature) == pytest.approx(float(cold.temperature) + 15.0, rel=1e-12)
    ratio = float(cold.temperature) / float(hot.temperature)
    assert float(hot.density) == pytest.approx(float(cold.density) * ratio, rel=1e-12)
    assert float(hot.speed_of_sound) == pytest.approx(
        float(cold.speed_of_sound) / np.sqrt(ratio), rel=1e-12
    )


def test_matched_dynamic_pressure_equals_half_rho_u_squared() -> None:
    """0.7 p M^2 is 0.5 rho (M a)^2 at the same altitude, on a standard and a hot day."""
    for offset in (0.0, 25.0):
        state = standard_atmosphere(12000.0, offset)
        q = matched_dynamic_pressure(12000.0, 3.0, offset)
        expected = 0.5 * state.density * (3.0 * state.speed_of_sound) ** 2
        assert float(q) == pytest.approx(float(expected), rel=1e-12)
    assert float(matched_dynamic_pressure(0.0, 2.0)) == pytest.approx(0.7 * 101325.0 * 4.0)


@pytest.mark.parametrize("altitude", [-1.0, 86000.5, float("nan"), 1e6])
def test_outside_range_names_the_value(altitude: float) -> None:
    with pytest.raises(ValueError, match=r"altitude .* m is outside"):
        standard_atmosphere(np.array([1000.0, altitude]))


@pytest.mark.parametrize("pressure", [0.1, 101400.0, -5.0])
def test_pressure_outside_range(pressure: float) -> None:
    with pytest.raises(ValueError, match=r"pressure .* Pa is outside"):
        altitude_at_pressure(pressure)

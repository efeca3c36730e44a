"""The standard atmosphere against the standard's own table and an independent implementation.

Sources: U.S. Standard Atmosphere 1976, NOAA-S/T 76-1562 (NOAA, NASA, USAF), Table I (the
values below, at the geometric altitudes of the geopotential layer boundaries); and
``fluids.atmosphere.ATMOSPHERE_1976`` (Caleb Bell's ``fluids``), written independently from
the same defining constants.
"""

from __future__ import annotations

import fluids.atmosphere as fluids_atmosphere
import numpy as np
import pytest

from servoelastic.atmosphere import (
    EARTH_RADIUS,
    MAX_ALTITUDE,
    molecular_weight_ratio,
    standard_atmosphere,
)


def _geometric(geopotential_m: float) -> float:
    return EARTH_RADIUS * geopotential_m / (EARTH_RADIUS - geopotential_m)


# (geometric altitude m, quantity, table value, printed digits' half unit as a tolerance)
TABLE_I = [
    (0.0, "temperature", 288.15, 0.005),
    (0.0, "pressure", 101325.0, 0.5),
    (0.0, "density", 1.2250, 0.00005),
    (0.0, "speed_of_sound", 340.294, 0.0005),
    (_geometric(11000.0), "temperature", 216.65, 0.005),
    (_geometric(11000.0), "pressure", 22632.0, 0.5),
    (_geometric(20000.0), "pressure", 5474.9, 0.05),
    (_geometric(32000.0), "temperature", 228.65, 0.005),
    (_geometric(32000.0), "pressure", 868.02, 0.005),
    (_geometric(47000.0), "temperature", 270.65, 0.005),
    (_geometric(47000.0), "pressure", 110.91, 0.005),
    (_geometric(51000.0), "pressure", 66.939, 0.0005),
    (_geometric(71000.0), "temperature", 214.65, 0.005),
    (_geometric(71000.0), "pressure", 3.9564, 0.00005),
    (86000.0, "temperature", 186.87, 0.005),
    (86000.0, "pressure", 0.37338, 0.000005),
    (86000.0, "density", 6.958e-6, 0.0005e-6),
]


@pytest.mark.parametrize(("altitude", "quantity", "value", "half_unit"), TABLE_I)
def test_table_i_values(altitude: float, quantity: str, value: float, half_unit: float) -> None:
    """Table I values to half a unit of their last printed digit (the table's rounding), at
    the layer boundaries and 86 km; 86 km checks the kinetic temperature with M/M0 = 0.999579."""
    state = standard_atmosphere(altitude)
    assert float(getattr(state, quantity)) == pytest.approx(value, abs=half_unit * 1.0001)


ALTITUDES = np.concatenate([np.linspace(0.0, MAX_ALTITUDE, 173), [11019.0, 50000.0, 79999.0]])


@pytest.mark.parametrize("offset", [0.0, 15.0, -20.0])
def test_against_fluids(offset: float) -> None:
    """Pressure, density, speed of sound at 176 altitudes to 1e-6 relative against ``fluids``
    (both compute the same closed forms from the same constants, so only rounding differs);
    the offset convention (standard pressure, temperature + dT) is the same in both.
    ``fluids`` reports the molecular-scale temperature, so the comparison divides ours by
    the standard's M/M0 (1 below 80 km)."""
    ours = standard_atmosphere(ALTITUDES, temperature_offset=offset)
    ratio = molecular_weight_ratio(ALTITUDES)
    for i, z in enumerate(ALTITUDES):
        theirs = fluids_atmosphere.ATMOSPHERE_1976(float(z), dT=offset)
        assert ours.pressure[i] == pytest.approx(theirs.P, rel=1e-6)
        assert ours.density[i] == pytest.approx(theirs.rho, rel=1e-6)
        assert ours.speed_of_sound[i] == pytest.approx(theirs.v_sonic, rel=1e-6)
        assert ours.temperature[i] / ratio[i] == pytest.approx(theirs.T, rel=1e-6)


def test_kinetic_temperature_equals_molecular_below_80_km() -> None:
    """Below 80 km M/M0 = 1 (the standard): our temperature is ``fluids``' own to 1e-6."""
    z = np.linspace(0.0, 80000.0, 41)
    ours = standard_atmosphere(z)
    theirs = [fluids_atmosphere.ATMOSPHERE_1976(float(h)).T for h in z]
    np.testing.assert_allclose(ours.temperature, theirs, rtol=1e-6)

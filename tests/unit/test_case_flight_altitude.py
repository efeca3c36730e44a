"""``[flight]`` by altitude, ``[atmosphere]`` offset, the default operating point, and
``[analysis.envelope]`` parsing (through the case loader)."""

from __future__ import annotations

import tomllib

import pytest

from servoelastic.atmosphere import standard_atmosphere
from servoelastic.case import CaseError
from servoelastic.case.load import bundled_case_path, load_case_document


def _example(**flight: float) -> dict:
    doc = tomllib.loads(bundled_case_path().read_text())
    doc["flight"] = dict(flight)
    return doc


def test_altitude_with_mach_derives_speed_and_dynamic_pressure() -> None:
    vehicle = load_case_document(_example(mach=4.7, altitude=22000.0))
    state = standard_atmosphere(22000.0)
    flight = vehicle.flight
    assert flight is not None
    assert flight.speed == pytest.approx(4.7 * float(state.speed_of_sound), rel=1e-12)
    assert flight.dynamic_pressure == pytest.approx(
        0.5 * float(state.density) * flight.speed**2, rel=1e-12
    )
    # equivalently 0.7 p M^2: a wrong gamma or a dropped factor 1/2 fails one of the two
    assert flight.dynamic_pressure == pytest.approx(0.7 * float(state.pressure) * 4.7**2)


def test_altitude_with_speed_derives_mach() -> None:
    vehicle = load_case_document(_example(speed=1400.0, altitude=15000.0))
    assert vehicle.flight is not None
    sound = float(standard_atmosphere(15000.0).speed_of_sound)
    assert vehicle.flight.mach == pytest.approx(1400.0 / sound, rel=1e-12)


def test_mach_and_speed_keep_no_altitude() -> None:
    vehicle = load_case_document(_example(mach=4.7, speed=1400.0))
    assert vehicle.flight is not None
    assert vehicle.flight.altitude is None and vehicle.flight.dynamic_pressure is None
    assert vehicle.requirements is not None
    assert vehicle.requirements.operating_dynamic_pressure == 6.0e4  # the case's own


def test_flight_dynamic_pressure_is_the_default_operating_point() -> None:
    doc = _example(mach=4.7, altitude=22000.0)
    del doc["requirements"]["operating_dynamic_pressure"]
    vehicle = load_case_document(doc)
    assert vehicle.requirements is not None and vehicle.flight is not None
    assert vehicle.requirements.operating_dynamic_pressure == vehicle.flight.dynamic_pressure


def test_no_operating_point_without_altitude_is_an_error() -> None:
    doc = _example(mach=4.7, speed=1400.0)
    del doc["requirements"]["operating_dynamic_pressure"]
    with pytest.raises(CaseError, match=r"requirements\.operating_dynamic_pressure = None"):
        load_case_document(doc)


def test_hot_day_changes_speed_at_same_mach_not_dynamic_pressure() -> None:
    """With the pressure kept, qbar = 0.7 p M^2 is the same; u = M a grows as sqrt(T)."""
    cold = load_case_document(_example(mach=3.0, altitude=10000.0)).flight
    doc = _example(mach=3.0, altitude=10000.0)
    doc["atmosphere"] = {"temperature_offset": 20.0}
    hot_vehicle = load_case_document(doc)
    hot = hot_vehicle.flight
    assert cold is not None and hot is not None
    assert hot_vehicle.temperature_offset == 20.0
    t = float(standard_atmosphere(10000.0).temperature)
    assert hot.speed / cold.speed == pytest.approx(((t + 20.0) / t) ** 0.5, rel=1e-12)
    assert hot.dynamic_pressure == pytest.approx(cold.dynamic_pressure, rel=1e-12)


@pytest.mark.parametrize(
    ("flight", "fragment"),
    [
        ({"mach": 4.7, "speed": 1400.0, "altitude": 1000.0}, "flight.altitude = 1000.0"),
        ({"altitude": 1000.0}, "flight.mach: required key is missing"),
        ({"mach": 4.7}, "flight.speed: required key is missing"),
        ({"mach": 4.7, "altitude": 90000.0}, "flight.altitude = 90000.0: above 86000 m"),
    ],
)
def test_flight_errors_name_the_field(flight: dict, fragment: str) -> None:
    with pytest.raises(CaseError) as info:
        load_case_document(_example(**flight))
    assert fragment in str(info.value)


def test_envelope_range_and_list() -> None:
    doc = _example(mach=4.7, speed=1400.0)
    doc["analysis"]["envelope"] = {"mach": {"start": 2.0, "stop": 5.0, "points": 4}}
    spec = load_case_document(doc).analysis.envelope
    assert spec is not None and spec.mach == pytest.approx((2.0, 3.0, 4.0, 5.0))
    doc["analysis"]["envelope"] = {"mach": [2.0, 3.5], "altitude": {"min": 0.0, "max": 3e4}}
    spec = load_case_document(doc).analysis.envelope
    assert spec is not None and spec.mach == (2.0, 3.5) and spec.altitude == (0.0, 3e4)


@pytest.mark.parametrize(
    ("envelope", "fragment"),
    [
        ({"mach": []}, "analysis.envelope.mach = []: give at least one Mach number"),
        ({"mach": [0.0, 2.0]}, "analysis.envelope.mach[0]"),
        ({"mach": [3.0, 2.0]}, "analysis.envelope.mach[1] = 2.0: Mach numbers must increase"),
        ({"mach": [2.0], "altitude": {"max": 9e4}}, "analysis.envelope.altitude.max = 90000.0"),
    ],
)
def test_envelope_errors(envelope: dict, fragment: str) -> None:
    doc = _example(mach=4.7, speed=1400.0)
    doc["analysis"]["envelope"] = envelope
    with pytest.raises(CaseError) as info:
        load_case_document(doc)
    assert fragment in str(info.value)


def test_the_speed_of_sound_range_is_cached_per_day() -> None:
    # cached (a pure function of the offset): each day's own range, the computed one
    import numpy as np

    from servoelastic.atmosphere import MAX_ALTITUDE, MIN_ALTITUDE
    from servoelastic.case.checks_aero import speed_of_sound_range

    for offset in (0.0, 15.0, 0.0, -20.0, 15.0):
        altitude = np.linspace(MIN_ALTITUDE, MAX_ALTITUDE, 861)
        sound = np.asarray(standard_atmosphere(altitude, offset).speed_of_sound)
        assert speed_of_sound_range(offset) == (float(sound.min()), float(sound.max()))
    assert speed_of_sound_range(15.0)[0] > speed_of_sound_range(0.0)[0]

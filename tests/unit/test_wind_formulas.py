"""The wind module's pure formulas on hand-made inputs (``response/wind.py``, docs/loads.md,
"Wind along the trajectory").

Sources of the expected values, all by hand in the tests:

- the profile's ends: ``h`` at the first and last altitude is inside (``outside`` only
  strictly beyond), the end speeds held beyond (exact);
- ``gamma = asin((dh/dt) / V)`` on a constant climb rate, and a zero speed read as a vertical
  path (the docstring's rule: the ratio defaults to 1), to 1e-15;
- the air-relative dynamic pressure ratio by the law of cosines, ``|V + w|^2 = V^2 + w^2 +
  2 V w cos gamma`` for a headwind ``w`` at ``pi - gamma`` from the flight direction, an
  independent formulation of the code's components (1e-14, rounding);
- ``q alpha`` signed, the signed peak of largest magnitude, and the margin ``C / max |M| - 1``
  on a three-time, two-station set of loads whose largest magnitudes are negative (exact
  arithmetic on a few numbers, 1e-14).
"""

from __future__ import annotations

import math
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from servoelastic.response.wind import (
    airspeed_ratio,
    flight_path_angle,
    gust_on_top,
    signed_peaks,
    wind_loads,
    wind_speed_at,
)
from servoelastic.vehicle.response import WindProfile


def test_the_profile_ends_are_inside_and_the_end_speeds_are_held_beyond():
    profile = WindProfile(altitude=np.array([100.0, 1100.0]), speed=np.array([5.0, 15.0]))
    speed, outside = wind_speed_at(profile, np.array([100.0, 600.0, 1100.0, 50.0, 2000.0]))
    np.testing.assert_array_equal(speed, [5.0, 10.0, 15.0, 5.0, 15.0])
    np.testing.assert_array_equal(outside, [False, False, False, True, True])


def test_the_flight_path_angle_is_asin_of_the_climb_rate_over_the_speed():
    # a constant 5 m/s climb: the central (and one-sided) differences are exact
    time = np.array([0.0, 1.0, 2.0, 3.0])
    altitude = np.array([0.0, 5.0, 10.0, 15.0])
    speed = np.array([0.0, 10.0, 5.0, 5.0 / math.sin(0.3)])
    gamma = flight_path_angle(time, altitude, speed)
    # a zero speed is taken as the vertical (the ratio defaults to 1)
    np.testing.assert_allclose(gamma, [0.5 * np.pi, np.pi / 6, 0.5 * np.pi, 0.3], atol=1e-15)


@pytest.mark.parametrize(
    ("wind", "speed", "gamma"),
    [(10.0, 100.0, 0.0), (10.0, 100.0, np.pi / 3), (-30.0, 200.0, 1.2), (25.0, 250.0, 0.5 * np.pi)],
)  # fmt: skip
def test_the_air_relative_dynamic_pressure_ratio_is_the_law_of_cosines(wind, speed, gamma):
    # the headwind meets the flight direction at pi - gamma: |V_air|^2 = V^2 + w^2 + 2 V w cos g
    by_hand = (speed**2 + wind**2 + 2.0 * speed * wind * math.cos(gamma)) / speed**2
    assert float(airspeed_ratio(wind, speed, gamma)) == pytest.approx(by_hand, rel=1e-14)
    if gamma == 0.0:  # along a horizontal path a headwind adds to the speed
        assert by_hand == pytest.approx((110.0 / 100.0) ** 2, rel=1e-14)


def _loads(alpha: float, moment: list[float], shear: list[float]) -> SimpleNamespace:
    # the fields of a StaticLoads that wind_loads reads
    return SimpleNamespace(
        angle_of_attack=alpha,
        bending_moment=np.array(moment),
        shear_force=np.array(shear),
        deflection=0.0,
        normal_acceleration=0.0,
        pitch_acceleration=0.0,
        stations=np.array([1.0, 2.0]),
        rigid=True,
    )


def _three_times(capacity=None):
    # q alpha: 2000 * 0.01 = 20, 3000 * -0.02 = -60, 1000 * 0.03 = 30 (Pa rad)
    loads = [
        _loads(0.01, [10.0, -4.0], [1.0, 7.0]),
        _loads(-0.02, [-30.0, 2.0], [-9.0, -2.0]),
        _loads(0.03, [15.0, 3.0], [3.0, -8.0]),
    ]
    t = np.array([0.0, 1.0, 2.0])
    return wind_loads(
        t,
        t,
        t,
        t,
        np.array([2000.0, 3000.0, 1000.0]),
        t,
        t,
        loads,
        capacity,
        0,  # type: ignore[arg-type]
    )


def test_q_alpha_is_signed_and_its_largest_magnitude_may_be_negative():
    wind = _three_times()
    np.testing.assert_allclose(wind.q_alpha, [20.0, -60.0, 30.0], rtol=1e-14)
    assert wind.max_q_alpha_index == 1  # |-60| is the largest, not +30


def test_the_peaks_are_signed_per_quantity_and_the_margin_is_on_the_largest_magnitude():
    wind = _three_times(capacity=np.array([45.0, 8.0]))
    np.testing.assert_array_equal(wind.bending_moment_peak, [-30.0, -4.0])
    np.testing.assert_array_equal(wind.bending_moment_peak_time, [1.0, 0.0])
    np.testing.assert_array_equal(wind.shear_force_peak, [-9.0, -8.0])
    np.testing.assert_array_equal(wind.shear_force_peak_time, [1.0, 2.0])
    np.testing.assert_allclose(wind.margin_of_safety, [45.0 / 30.0 - 1.0, 8.0 / 4.0 - 1.0])
    np.testing.assert_allclose(wind.bending_utilisation, [30.0 / 45.0, 4.0 / 8.0])
    value, when = signed_peaks(np.array([[1.0], [-2.0], [2.0]]), np.array([0.0, 1.0, 2.0]))
    assert value[0] == -2.0 and when[0] == 1.0  # the first on a tie


def test_the_gust_adds_to_the_wind_moment_at_the_largest_negative_q_alpha():
    wind = _three_times(capacity=np.array([100.0, 10.0]))
    gust = gust_on_top(wind, np.array([5.0, 1.0]), np.array([-20.0, -6.0]), 3000.0, 1.0)
    assert gust.time == 1.0  # the time of q alpha = -60 Pa rad
    np.testing.assert_array_equal(gust.maximum, [-25.0, 3.0])
    np.testing.assert_array_equal(gust.minimum, [-50.0, -4.0])
    np.testing.assert_array_equal(gust.peak, [50.0, 4.0])
    np.testing.assert_allclose(gust.margin_of_safety, [100.0 / 50.0 - 1.0, 10.0 / 4.0 - 1.0])


def test_the_wind_document_names_the_max_q_alpha_point_the_peak_and_the_least_margin():
    from servoelastic.report.wind_json import wind_document

    # margins 45/30 - 1 = 0.5 at 1 m, 3/4 - 1 = -0.25 at 2 m (the least, its peak at t = 0)
    wind = _three_times(capacity=np.array([45.0, 3.0]))
    wind = replace(
        wind,
        gust=gust_on_top(wind, np.array([5.0, 1.0]), np.array([-20.0, -6.0]), 3000.0, 1.0),
    )
    doc = wind_document(wind)
    assert doc["max_q_alpha"] == pytest.approx(
        {"value": -60.0, "time": 1.0, "angle_of_attack": -0.02, "dynamic_pressure": 3000.0}
    )
    assert doc["peak_bending_moment"] == {"value": -30.0, "station": 1.0, "time": 1.0}
    assert doc["minimum_margin_of_safety"] == pytest.approx(
        {"value": -0.25, "station": 2.0, "time": 0.0}
    )
    # the gust: peaks 50 and 4 against 45 and 3: margins -0.1 and -0.25, the least at 2 m
    assert doc["gust"]["minimum_margin_of_safety"] == pytest.approx(
        {"value": 3.0 / 4.0 - 1.0, "station": 2.0}
    )

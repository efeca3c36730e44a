"""The one rule of the loads verdict on hand-made peaks (``job/verdict_stations.py``,
``job/verdict_wind.py``; docs/loads.md, "The verdict on the loads").

The expected margins are ``MS = C / (FS |M|) - 1`` computed by hand on a few numbers
(exact, or 1e-14 rounding); ``MS < 0`` fails, ``MS = 0`` exactly passes (the rule's strict
inequality); the worst station is the least margin, not the first failing one.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from servoelastic.job.verdict_stations import judge_stations, least_margin, stations_dict
from servoelastic.job.verdict_wind import wind_verdict
from servoelastic.response.wind import WindGust, wind_loads

STATIONS = np.array([0.0, 1.0, 2.0, 3.0])


def test_the_margin_is_the_capacity_over_the_factored_peak_and_the_least_is_named():
    peak = np.array([0.0, 100.0, 200.0, 50.0])
    capacity = np.array([1000.0, 130.0, 250.0, 1000.0])
    where = ["", " (t = 1 s)", " (t = 2 s)", ""]
    margin, reason = judge_stations(peak, capacity, 1.4, STATIONS, where)
    # FS |M| = 0, 140, 280, 70: station 1 fails by 7 %, station 2 by 11 % (the worst)
    expected = [np.inf, 130.0 / 140.0 - 1.0, 250.0 / 280.0 - 1.0, 1000.0 / 70.0 - 1.0]
    np.testing.assert_allclose(margin, expected, rtol=1e-14)
    assert reason == (
        "bending moment 200 N m at 2 m (t = 2 s) x 1.4 exceeds the capacity 250 N m "
        "(margin of safety -0.11; 2 stations fail, 1 m to 2 m)"
    )


def test_a_zero_margin_passes_and_a_single_failure_names_no_range():
    # FS |M| = 1.5 * 100 = 150 = C exactly: MS = 0, not negative
    margin, reason = judge_stations(np.array([100.0]), np.array([150.0]), 1.5, STATIONS[:1], [""])
    assert margin[0] == 0.0 and reason is None
    _, reason = judge_stations(
        np.array([100.0, 100.0]), np.array([149.0, 151.0]), 1.5, STATIONS[:2], ["", ""]
    )
    assert reason is not None and reason.endswith("(margin of safety -0.01)")


def test_the_least_margin_skips_what_is_not_finite():
    assert least_margin(np.array([np.nan, 0.5, np.inf, 0.2])) == 3
    assert least_margin(np.array([np.inf, np.inf])) is None
    assert least_margin(None) is None


def test_the_minimum_margin_row_is_the_least_margin_s_station_time_and_event():
    margin = np.array([np.inf, 0.3, -0.2, 0.1])
    doc = stations_dict(
        STATIONS,
        np.array([0.0, 10.0, 20.0, 30.0]),
        np.array([0.5, 1.5, 2.5, 3.5]),
        ("a", "b", "c", "d"),
        np.array([1.0, 2.0, 3.0, 4.0]),
        margin,
    )
    assert doc["minimum_margin_of_safety"] == {
        "value": -0.2,
        "station": 2.0,
        "time": 2.5,
        "event": "c",
        "peak_bending_moment": 20.0,
        "bending_capacity": 3.0,
    }
    assert doc["margin_of_safety"][0] is None  # inf as JSON null


def _wind(capacity, gust_peak=None, events=()):
    # two times, two stations; station 0's largest |M| is negative (-40 at t = 1 s, Mach 3)
    loads = [
        SimpleNamespace(
            angle_of_attack=a, bending_moment=np.array(m), shear_force=np.zeros(2),
            deflection=0.0, normal_acceleration=0.0, pitch_acceleration=0.0,
            stations=np.array([1.0, 2.0]), rigid=True,
        )
        for a, m in ((0.01, [30.0, 5.0]), (-0.02, [-40.0, 2.0]))
    ]  # fmt: skip
    t = np.array([0.0, 1.0])
    wind = wind_loads(
        t, t, np.array([2.0, 3.0]), t, np.array([1000.0, 1000.0]), t, t,
        loads, capacity, 0,  # type: ignore[arg-type]
    )  # fmt: skip
    if gust_peak is None:
        return wind
    gust = WindGust(1.0, 1000.0, 1.0, gust_peak, -gust_peak, gust_peak, None, None, events)
    from dataclasses import replace

    return replace(wind, gust=gust)


def test_the_wind_peak_is_judged_by_its_magnitude_at_its_own_time_and_mach():
    judged = wind_verdict(_wind(np.array([60.0, 10.0])), 1.25)
    np.testing.assert_array_equal(judged.peaks.peak_moment, [40.0, 5.0])
    np.testing.assert_allclose(judged.peaks.margin_of_safety, [60.0 / 50.0 - 1.0, 10.0 / 6.25 - 1])
    np.testing.assert_array_equal(judged.mach_of_peak, [3.0, 2.0])
    np.testing.assert_allclose(judged.q_alpha_of_peak, [-20.0, 10.0], rtol=1e-14)
    assert judged.passed is True


def test_a_failing_gust_on_top_fails_the_wind_verdict_and_is_named():
    # the wind alone passes (FS |M| = 50 < 60); wind + gust 70 * 1.25 > 60 fails
    judged = wind_verdict(_wind(np.array([60.0, 10.0]), np.array([70.0, 1.0]), ()), 1.25)
    assert judged.peaks.passed is True and judged.gust is not None
    assert judged.gust.passed is False and judged.passed is False
    assert judged.gust.event_of_peak == ("wind + gusts", "wind + gusts")
    assert judged.reasons[0].startswith("wind + gusts at max q alpha (t = 1 s): bending moment 70")
    named = wind_verdict(
        _wind(np.array([60.0, 10.0]), np.array([70.0, 1.0]), ("gust 2", "none")), 1
    )
    assert named.gust is not None and named.gust.event_of_peak == ("wind + gust 2", "wind + gusts")


@pytest.mark.parametrize("factor", [1.0, 1.4])
def test_without_a_capacity_nothing_is_judged(factor):
    judged = wind_verdict(_wind(None), factor)
    assert judged.passed is None and judged.peaks.margin_of_safety is None

"""The verdict on the wind (q-alpha) loads (``job/verdict_wind.py``, docs/loads.md, "The
verdict on the loads"): the q-alpha envelope's peak ``|M|`` at every station, and with
``gust = true`` the wind-plus-gust peak at max ``q alpha``, times the factor of safety
against the capacity, ``MS = C / (FS |M|) - 1`` recomputed here from the wind document's
peaks (``results.json["response"]["wind"]``); a capacity 0.1 % below ``FS |M|`` at one
station fails there and nowhere else, 0.1 % above passes; no capacity, no judgement."""

from __future__ import annotations

import math
from dataclasses import replace

import jsonschema
import numpy as np
import pytest

from servoelastic.case.load import bundled_case_path, load_case
from servoelastic.flight.wind_loads import analyse_wind
from servoelastic.job.verdict_loads import NO_CAPACITY, loads_verdict
from servoelastic.report.response_json import full_document
from servoelastic.report.results import results_schema
from servoelastic.report.verdict import loads_verdict_blocks

BOOST = bundled_case_path("boost.toml")

#: Plumbing, not physics: three modes, eight trajectory points, one short gust.
CASE = [
    "analysis.bending_modes=3",
    "trajectory.every=4",
    "response.wind={altitude=[0.0, 10000.0, 20000.0, 30000.0], speed=[5.0, 40.0, 60.0, 20.0], "
    "gust=true}",
    "response.gust=[{velocity=10.0, gradient_length=30.0, start=0.05}]",
    "response.duration=0.3",
    "response.stations=9",
]


@pytest.fixture(scope="module")
def case():
    vehicle = load_case(BOOST, CASE)
    assert vehicle.requirements is not None and vehicle.bending_capacity is None
    return vehicle.requirements, analyse_wind(vehicle)


def _peaks(wind):
    # the peaks as results.json["response"]["wind"] holds them (plain lists)
    doc = full_document(None, None, wind)["wind"]
    peak = np.abs(np.asarray(doc["bending_moment_peak"], dtype=float))
    gust = np.asarray(doc["gust"]["bending_moment_peak"], dtype=float)
    return doc, peak, gust


def _judge(requirements, wind, capacity):
    return loads_verdict(None, None, requirements, replace(wind, bending_capacity=capacity))


def test_the_wind_margin_is_the_capacity_over_the_factored_envelope_peak(case):
    requirements, wind = case
    assert requirements.load_factor_of_safety == 1.4  # the documented default
    doc, peak, gust = _peaks(wind)
    capacity = np.full(9, 5000.0)
    judged = _judge(requirements, wind, capacity).wind
    inside = slice(1, -1)  # the free ends carry no moment: no margin there
    np.testing.assert_allclose(judged.peaks.peak_moment, peak, rtol=0, atol=0)
    expected = 5000.0 / (1.4 * peak[inside]) - 1.0
    np.testing.assert_allclose(judged.peaks.margin_of_safety[inside], expected, rtol=1e-14)
    assert np.isinf(judged.peaks.margin_of_safety[0])
    expected = 5000.0 / (1.4 * gust[inside]) - 1.0
    np.testing.assert_allclose(judged.gust.margin_of_safety[inside], expected, rtol=1e-14)
    np.testing.assert_array_equal(judged.peaks.time_of_peak, doc["bending_moment_peak_time"])
    k = [doc["time"].index(t) for t in doc["bending_moment_peak_time"]]
    np.testing.assert_array_equal(judged.mach_of_peak, np.asarray(doc["mach"])[k])
    np.testing.assert_array_equal(judged.q_alpha_of_peak, np.asarray(doc["q_alpha"])[k])
    assert judged.passed is True and judged.reasons == ()


@pytest.mark.parametrize("station", [4, 6])
def test_a_capacity_just_below_the_factored_wind_peak_fails_at_that_station_only(case, station):
    # 0.1 % above FS |M| (wind and wind + gust) everywhere but at one station, 0.1 % below
    # the wind's there: dropping the factor passes it, a shifted station names another
    requirements, wind = case
    doc, peak, gust = _peaks(wind)
    capacity = 1.4 * np.maximum(peak, gust) * 1.001 + 1.0
    capacity[station] = 1.4 * peak[station] * 0.999
    assert gust[station] * 1.4 < capacity[station]  # the gust on top passes there
    judged = _judge(requirements, wind, capacity)
    assert judged.passed is False and judged.wind.passed is False
    margin = judged.wind.peaks.margin_of_safety
    np.testing.assert_array_equal(np.flatnonzero(margin < 0.0), [station])
    assert margin[station] == pytest.approx(-0.001, rel=1e-9)
    (reason,) = judged.reasons
    j = doc["time"].index(doc["bending_moment_peak_time"][station])
    s, t = doc["stations"][station], doc["time"][j]
    q_alpha = math.degrees(doc["q_alpha"][j]) / 1e3
    assert reason == (
        f"wind: bending moment {peak[station]:.3g} N m at {s:.3g} m (t = {t:.3g} s, Mach "
        f"{doc['mach'][j]:.3g}, q alpha {q_alpha:.3g} kPa deg) x 1.4 exceeds the capacity "
        f"{capacity[station]:.3g} N m (margin of safety -0.00)"
    )
    worst = judged.to_dict()["wind"]["minimum_margin_of_safety"]
    assert worst["station"] == s and worst["time"] == t and worst["event"] == "wind"
    assert worst["value"] == pytest.approx(capacity[station] / (1.4 * peak[station]) - 1.0)


def test_a_capacity_just_above_the_factored_peaks_passes_and_the_factor_is_the_case_s(case):
    requirements, wind = case
    _, peak, gust = _peaks(wind)
    above = 1.4 * np.maximum(peak, gust) * 1.001 + 1e-6
    judged = _judge(requirements, wind, above)
    assert judged.passed is True and judged.wind.gust.passed is True
    # 0.1 % below 1.4 |M| everywhere fails under 1.4, passes under a factor of 1
    below = np.maximum(1.4 * np.maximum(peak, gust) * 0.999, 1.0)
    assert _judge(requirements, wind, below).passed is False
    one = replace(requirements, load_factor_of_safety=1.0)
    assert _judge(one, wind, below).passed is True


def test_the_gust_on_top_fails_on_its_own_named_with_the_gust_and_the_time(case):
    requirements, wind = case
    doc, peak, gust = _peaks(wind)
    station = int(np.argmax(gust - peak))  # where the gust adds most over the wind's peak
    assert gust[station] > peak[station]
    capacity = 1.4 * np.maximum(peak, gust) * 1.001 + 1.0
    capacity[station] = 1.4 * gust[station] * 0.999
    judged = _judge(requirements, wind, capacity)
    assert judged.passed is False and judged.wind.peaks.passed is True
    assert judged.wind.gust.passed is False
    np.testing.assert_array_equal(
        np.flatnonzero(judged.wind.gust.margin_of_safety < 0.0), [station]
    )
    (reason,) = judged.reasons
    t = doc["gust"]["time"]
    assert t == doc["max_q_alpha"]["time"]
    assert reason.startswith(
        f"wind + gust 1 at max q alpha (t = {t:.3g} s): bending moment {gust[station]:.3g} "
        f"N m at {doc['stations'][station]:.3g} m x 1.4 exceeds"
    )
    worst = judged.to_dict()["wind"]["gust"]["minimum_margin_of_safety"]
    assert worst["event"] == "wind + gust 1" and worst["time"] == t
    assert worst["value"] == pytest.approx(capacity[station] / (1.4 * gust[station]) - 1.0)
    text = loads_verdict_blocks(judged.to_dict())[0].text
    assert f"Wind + gust 1 at max q alpha (t = {t:.4g} s): the least margin" in text


def test_without_a_capacity_the_wind_is_not_judged(case):
    requirements, wind = case
    judged = loads_verdict(None, None, requirements, wind)
    assert judged.passed is None and judged.wind.passed is None
    assert judged.notes == (NO_CAPACITY,) and judged.reasons == ()
    plain = judged.to_dict()
    assert plain["wind"]["minimum_margin_of_safety"] is None
    assert plain["wind"]["gust"]["margin_of_safety"] is None
    (block,) = loads_verdict_blocks(plain)
    assert block.text == f"Loads: {NO_CAPACITY}."


def test_the_verdict_entry_satisfies_the_schema_and_the_schema_checks_it(case):
    requirements, wind = case
    _, peak, _ = _peaks(wind)
    judged = _judge(requirements, wind, 1.4 * peak * 0.9 + 1.0).to_dict()
    schema = {"$ref": "#/$defs/loads_verdict", "$defs": results_schema()["$defs"]}
    jsonschema.validate(judged, schema)
    for key in ("mach_of_peak", "gust", "minimum_margin_of_safety"):
        bad = {**judged, "wind": {k: v for k, v in judged["wind"].items() if k != key}}
        with pytest.raises(jsonschema.ValidationError, match=key):
            jsonschema.validate(bad, schema)
    bad = {**judged, "wind": {**judged["wind"], "gust": {**judged["wind"]["gust"], "pass": 1}}}
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(bad, schema)
    with pytest.raises(jsonschema.ValidationError, match="wind"):
        jsonschema.validate({k: v for k, v in judged.items() if k != "wind"}, schema)


def test_the_report_gives_the_responses_and_the_winds_results_apart(case):
    # a passing time response beside a failing wind: each sentence its own result
    requirements, wind = case
    _, peak, _ = _peaks(wind)
    judged = _judge(requirements, wind, 1.4 * peak * 0.9 + 1.0).to_dict()
    assert judged["pass"] is False
    judged["minimum_margin_of_safety"] = {
        "value": 16.1, "station": 2.7, "time": 0.24, "event": "gust 1",
        "peak_bending_moment": 41.9, "bending_capacity": 1000.0,
    }  # fmt: skip
    text = loads_verdict_blocks(judged)[0].text
    assert "over the gusts and commands is 16.1 at 2.7 m" in text
    assert "- 1, negative fails: pass. Wind: the least margin" in text
    assert text.count("negative fails: FAIL.") == 1

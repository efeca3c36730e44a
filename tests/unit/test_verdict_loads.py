"""The verdict on the response's loads (``job/verdict_loads.py``, docs/loads.md, "The verdict
on the loads"): the margin of safety ``C / (FS max_t |M|) - 1`` at every station, from the
full-rate moments; a capacity that just fails at one station fails there and nowhere else;
no capacity, no judgement; turbulence judged only against a given rate."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from servoelastic.analysis.response import analyse_response
from servoelastic.case import load_case
from servoelastic.job.verdict_loads import NO_CAPACITY, event_at, loads_verdict
from servoelastic.vehicle.response import Command, Gust, ResponseSpec

GUST = Gust("one-minus-cosine", velocity=10.0, gradient_length=30.0, start=0.05)
DOUBLET = Command("pitch", "doublet", 0.05, 0.3, 0.05)


@pytest.fixture(scope="module")
def case():
    vehicle = load_case()
    spec = ResponseSpec(station_count=9, duration=0.6, gusts=(GUST,), commands=(DOUBLET,))
    vehicle = replace(vehicle, response=spec)
    assert vehicle.requirements is not None
    return vehicle, analyse_response(vehicle)


def test_the_margin_is_the_capacity_over_the_factored_full_rate_peak(case):
    vehicle, analysis = case
    requirements = vehicle.requirements
    assert requirements.load_factor_of_safety == 1.4  # the documented default
    capacity = np.full(9, 200.0)
    judged = loads_verdict(replace(analysis, bending_capacity=capacity), None, requirements)
    # independent of the envelope: the largest |M| of every sample at each station
    peak = np.abs(analysis.events.response.bending_moment).max(axis=0)
    np.testing.assert_allclose(judged.peak_moment, peak, rtol=0, atol=0)
    r = analysis.events.response
    when = r.time[np.abs(r.bending_moment).argmax(axis=0)]
    np.testing.assert_array_equal(judged.time_of_peak[1:-1], when[1:-1])
    inside = slice(1, -1)  # the free ends carry no moment: no margin there
    expected = 200.0 / (1.4 * peak[inside]) - 1.0
    np.testing.assert_allclose(judged.margin_of_safety[inside], expected, rtol=1e-14)
    assert np.isinf(judged.margin_of_safety[0]) and np.isinf(judged.margin_of_safety[-1])
    assert judged.passed is True and judged.reasons == ()


@pytest.mark.parametrize("station", [2, 5])
def test_a_capacity_just_below_the_factored_peak_fails_at_that_station_only(case, station):
    # the capacity 0.1 % above FS |M| everywhere but at one station, 0.1 % below there:
    # dropping or inverting the factor (1.4) passes it, a shifted station names another
    vehicle, analysis = case
    peak = np.abs(analysis.events.response.bending_moment).max(axis=0)
    capacity = 1.4 * peak * 1.001 + 1.0
    capacity[station] = 1.4 * peak[station] * 0.999
    judged = loads_verdict(replace(analysis, bending_capacity=capacity), None, vehicle.requirements)
    assert judged.passed is False
    failing = np.flatnonzero(judged.margin_of_safety < 0.0)
    np.testing.assert_array_equal(failing, [station])
    assert judged.margin_of_safety[station] == pytest.approx(0.999 - 1.0, rel=1e-9)
    (reason,) = judged.reasons
    s = analysis.events.response.stations[station]
    t = judged.time_of_peak[station]
    assert f"at {s:.3g} m (t = {t:.3g} s) x 1.4 exceeds the capacity" in reason
    assert f"bending moment {peak[station]:.3g} N m" in reason
    assert f"capacity {capacity[station]:.3g} N m (margin of safety -0.00)" in reason
    assert reason.startswith(f"response: {judged.event_of_peak[station]} bending moment")
    worst = judged.to_dict()["minimum_margin_of_safety"]
    assert worst["station"] == s and worst["value"] < 0.0


def test_the_factor_of_safety_is_the_case_s(case):
    # a factor of 1 on the capacity just below 1.4 |M| passes: the requirement decides
    vehicle, analysis = case
    peak = np.abs(analysis.events.response.bending_moment).max(axis=0)
    analysis = replace(analysis, bending_capacity=np.maximum(1.4 * peak * 0.999, 1.0))
    assert loads_verdict(analysis, None, vehicle.requirements).passed is False
    one = replace(vehicle.requirements, load_factor_of_safety=1.0)
    assert loads_verdict(analysis, None, one).passed is True


def test_without_a_capacity_the_loads_are_not_judged(case):
    vehicle, analysis = case
    assert analysis.bending_capacity is None
    judged = loads_verdict(analysis, None, vehicle.requirements)
    assert judged.passed is None and judged.notes == (NO_CAPACITY,)
    assert judged.to_dict()["minimum_margin_of_safety"] is None


def test_each_peak_is_named_by_the_input_in_progress(case):
    _, analysis = case
    # the gust (0.05 s) passes the body by 0.05 + (60 + 5.4) / 1400 = 0.0967 s
    assert event_at(analysis, 0.01) == "none"
    assert event_at(analysis, 0.06) == "gust 1"
    assert event_at(analysis, 0.2) == "gust 1"  # after the gust, before the command
    assert event_at(analysis, 0.31) == "command 1"
    late = replace(analysis.events, commands=(replace(DOUBLET, start=0.07),))
    assert event_at(replace(analysis, events=late), 0.08) == "command 1 (with gust 1)"


def test_turbulence_is_judged_only_against_a_given_rate():
    from servoelastic.analysis.response import analyse_turbulence
    from servoelastic.vehicle.response import Turbulence

    vehicle = load_case()
    spec = ResponseSpec(station_count=9, turbulence=Turbulence("dryden", 3.0, 300.0, True, 100.0))
    vehicle = replace(vehicle, response=spec)
    turbulence = analyse_turbulence(vehicle)
    rate = turbulence.level_exceedance_rate
    judged = loads_verdict(None, turbulence, vehicle.requirements)
    assert judged.passed is None and "not judged" in judged.notes[0]
    strict = replace(vehicle.requirements, turbulence_exceedance_rate=0.999 * rate.max())
    loose = replace(vehicle.requirements, turbulence_exceedance_rate=1.001 * rate.max())
    failed = loads_verdict(None, turbulence, strict)
    assert failed.passed is False
    j = int(np.argmax(rate))
    assert f"at {turbulence.response.stations[j]:.3g} m" in failed.reasons[0]
    assert loads_verdict(None, turbulence, loose).passed is True
    no_level = replace(turbulence, level_exceedance_rate=None)
    assert "no bending_moment_level" in loads_verdict(None, no_level, strict).notes[0]

"""The quasi-steady wind (q-alpha) loads along a trajectory (docs/loads.md, "Wind along the
trajectory").

Sources of the expected values:

- the loads at each time are ``servoelastic loads``' quasi-static loads at that time's
  dynamic pressure, Mach number, propellant and ``alpha_w`` (an independent call path: the
  command's own case loading, modes, aerodynamics and load model; 1e-10 of the peak, both
  are the same linear algebra on the same data, rounding only);
- ``alpha_w = atan(w / V)`` by hand from the case's own trajectory speeds (1e-14);
- for a linear case (rigid, constant Mach number, no propellant: the load model does not
  change in time) ``M(t, s) = q(t) alpha_w(t) M_1(s)`` exactly, so every station's peak is
  at the time of largest ``q alpha_w`` (exact) and the moment over ``q alpha`` is the same at
  every time (1e-12, rounding);
- a linear wind profile ``w = a + b h`` is interpolated exactly (1e-12);
- with ``flight_path = "trajectory"`` the flight path angle is ``asin((dh/dt) / V)`` with
  the central difference of the case's altitudes, and ``alpha_w = atan(w sin gamma / (V +
  w cos gamma))``, the headwind's components normal to and along the path, by hand (1e-13);
- the gusts on top at the max-q-alpha point are the wind's moment there plus
  ``servoelastic response``'s envelope on the case set at that point (1e-9 of the peak);
- trimmed, the pitch acceleration vanishes at every time (the definition of the trim, 1e-9
  of the untrimmed one) and the loads are ``servoelastic loads --deflection`` at the trim
  deflection (1e-10).
"""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest
from typer.testing import CliRunner

from servoelastic.case.load import bundled_case_path, load_case
from servoelastic.cli import app as cli_app
from servoelastic.flight.wind_loads import analyse_wind
from servoelastic.response.wind import WindLoads

cli_app._register()
RUNNER = CliRunner()

BOOST = bundled_case_path("boost.toml")

#: The speeds of boost.toml's [trajectory], m/s (read here from the case file's own text).
BOOST_SPEED = [300, 458, 557, 641, 717, 787, 854, 917, 977, 1035, 1092, 1146, 1199, 1251, 1302]
BOOST_SPEED += [1351, 1400, 1392, 1385, 1378, 1370, 1362, 1355, 1348, 1340, 1332, 1325]
BOOST_SPEED += [1318, 1310]

#: The first altitudes of boost.toml's [trajectory], m, every 0.5 s.
BOOST_ALTITUDE = [15000, 15180, 15430, 15720, 16050, 16410, 16800]

#: A constant 20 m/s wind over the whole flight, 9 cuts.
CONSTANT = ["response.wind={altitude=[0.0, 40000.0], speed=[20.0, 20.0]}", "response.stations=9"]

#: The example vehicle (no propellant) at a constant Mach number 2 along a climb.
LINEAR_TRAJECTORY = (
    "trajectory={time=[0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0], altitude=[2000.0, 4000.0, 6000.0, "
    "8000.0, 10000.0, 12000.0, 14000.0], mach=[2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0], "
    "speed=[600.0, 620.0, 640.0, 660.0, 680.0, 700.0, 720.0]}"
)


def wind_of(case, overrides) -> WindLoads:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # aerodynamic validity (transonic points)
        return analyse_wind(load_case(case, overrides))


@pytest.fixture(scope="module")
def rigid_constant() -> WindLoads:
    return wind_of(BOOST, [*CONSTANT, "response.wind.rigid=true"])


def loads_command(wind: WindLoads, k: int, rigid: bool, deflection: float = 0.0) -> dict:
    """``servoelastic loads --json`` at the trajectory point ``k`` of ``wind`` (the flight
    condition and the propellant set with ``--set``; the same Mach number, speed and
    remaining propellant as the trajectory's point)."""
    from servoelastic.flight.history import flight_history

    vehicle = load_case(BOOST)
    assert vehicle.trajectory is not None
    history = flight_history(vehicle, vehicle.trajectory)
    i = int(np.flatnonzero(history.time == wind.time[k])[0])
    args = ["loads", str(BOOST), "--json", "--stations", "9"]
    args += [
        "-a",
        f"{float(wind.angle_of_attack[k])!r}rad",
        "-q",
        repr(float(wind.dynamic_pressure[k])),
    ]
    args += ["--rigid"] if rigid else []
    args += ["--deflection", f"{deflection!r}rad"]
    for key, value in (
        ("flight.mach", history.mach[i]),
        ("flight.speed", history.speed[i]),
        ("flight.propellant_fraction", history.propellant_fraction[i]),
    ):
        args += ["--set", f"{key}={float(value)!r}"]
    result = RUNNER.invoke(cli_app.app, args)
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_alpha_w_is_atan_of_the_wind_over_the_speed(rigid_constant):
    w = rigid_constant
    assert w.rigid and w.bending_modes == 0  # rigid: no modes in the static deformation
    assert w.time.size == len(BOOST_SPEED)
    np.testing.assert_allclose(w.wind_speed, 20.0, rtol=0, atol=1e-12)
    expected = np.arctan(20.0 / np.array(BOOST_SPEED, dtype=float))
    np.testing.assert_allclose(w.angle_of_attack, expected, rtol=1e-14, atol=0)
    np.testing.assert_allclose(w.q_alpha, w.dynamic_pressure * expected, rtol=1e-14)


@pytest.mark.parametrize("k", [0, 8, 16, 28])
def test_rigid_loads_at_each_time_are_servoelastic_loads_there(rigid_constant, k):
    w = rigid_constant
    doc = loads_command(w, k, rigid=True)
    scale = np.abs(doc["bending_moment"]).max()
    np.testing.assert_allclose(w.stations, doc["stations"], rtol=0, atol=1e-14)
    np.testing.assert_allclose(w.bending_moment[k], doc["bending_moment"], atol=1e-10 * scale)
    shear = np.abs(doc["shear_force"]).max()
    np.testing.assert_allclose(w.shear_force[k], doc["shear_force"], atol=1e-10 * shear)


def test_flexible_loads_at_max_q_alpha_are_servoelastic_loads_there():
    w = wind_of(BOOST, CONSTANT)
    assert not w.rigid and w.bending_modes == 5
    k = w.max_q_alpha_index
    doc = loads_command(w, k, rigid=False)
    scale = np.abs(doc["bending_moment"]).max()
    np.testing.assert_allclose(w.bending_moment[k], doc["bending_moment"], atol=1e-10 * scale)
    # ``servoelastic loads`` puts the restrained divergence far above the trajectory's
    # dynamic pressures: no point is warned unstable
    assert doc["restrained_divergence_dynamic_pressure"] > 10 * w.dynamic_pressure.max()
    assert not any("divergence" in m for m in w.warnings), w.warnings


def test_the_peak_of_a_linear_case_is_at_the_largest_q_alpha():
    w = wind_of(
        bundled_case_path("example.toml"),
        [
            LINEAR_TRAJECTORY,
            "response.wind={altitude=[0.0, 20000.0], speed=[0.0, 80.0], rigid=true}",
            "response.stations=9",
        ],
    )
    k = w.max_q_alpha_index
    assert 0 < k < w.time.size - 1  # an interior maximum: the test can tell
    per_q_alpha = w.bending_moment / w.q_alpha[:, None]
    np.testing.assert_allclose(per_q_alpha, np.broadcast_to(per_q_alpha[k], per_q_alpha.shape),
                               rtol=1e-12, atol=1e-12 * np.abs(per_q_alpha[k]).max())  # fmt: skip
    inner = slice(1, -1)  # the free ends carry no moment
    assert np.all(w.bending_moment_peak_time[inner] == w.time[k])
    np.testing.assert_array_equal(w.bending_moment_peak[inner], w.bending_moment[k, inner])


def test_a_linear_wind_profile_is_interpolated_exactly():
    profile = "response.wind={altitude=[0.0, 10000.0, 25000.0, 40000.0], "
    profile += "speed=[5.0, 25.0, 55.0, 85.0]}"  # w = 5 + 0.002 h
    w = wind_of(BOOST, [profile, "response.wind.rigid=true", "response.stations=9"])
    np.testing.assert_allclose(w.wind_speed, 5.0 + 0.002 * w.altitude, rtol=1e-12)
    assert not any("leaves the wind profile" in m for m in w.warnings)


def test_the_case_s_own_stations_are_the_loads_stations():
    stations = [0.5, 1.0, 2.5, 4.0]
    profile = "response.wind={altitude=[0.0, 40000.0], speed=[20.0, 20.0], rigid=true}"
    w = wind_of(BOOST, [profile, f"response.stations={stations!r}"])
    np.testing.assert_array_equal(w.stations, stations)
    assert w.bending_moment.shape == (w.time.size, 4)


def test_outside_the_profile_the_end_speed_is_held_with_a_warning():
    profile = "response.wind={altitude=[0.0, 20000.0], speed=[10.0, 50.0], rigid=true}"
    w = wind_of(BOOST, [profile, "response.stations=9"])
    above = w.altitude > 20000.0
    assert above.sum() == 16  # boost.toml: 20390 m at 6.5 s and above
    np.testing.assert_allclose(w.wind_speed[above], 50.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(w.wind_speed[~above], 10.0 + 0.002 * w.altitude[~above])
    (message,) = [m for m in w.warnings if "leaves the wind profile" in m]
    assert "at 16 of 29 points" in message and "held" in message


def test_a_positive_wind_raises_alpha_and_the_opposite_wind_flips_the_loads(rigid_constant):
    w = rigid_constant
    assert np.all(w.angle_of_attack > 0.0)
    back = wind_of(
        BOOST, [*CONSTANT, "response.wind.speed=[-20.0, -20.0]", "response.wind.rigid=true"]
    )
    np.testing.assert_allclose(back.angle_of_attack, -w.angle_of_attack, rtol=1e-15)
    scale = np.abs(w.bending_moment).max()
    np.testing.assert_allclose(back.bending_moment, -w.bending_moment, atol=1e-12 * scale)
    np.testing.assert_allclose(np.abs(back.bending_moment_peak), np.abs(w.bending_moment_peak))


def test_margins_are_the_capacity_over_the_peak_moment():
    capacity = "structure.bending_capacity=[300, 600, 900, 1000, 1000, 1000, 900, 600, 300]"
    w = wind_of(BOOST, [*CONSTANT, capacity, "response.wind.rigid=true"])
    assert w.bending_capacity is not None and w.margin_of_safety is not None
    inner = slice(1, -1)
    expected = w.bending_capacity[inner] / np.abs(w.bending_moment).max(axis=0)[inner] - 1.0
    np.testing.assert_allclose(w.margin_of_safety[inner], expected, rtol=1e-13)
    assert math.isinf(w.margin_of_safety[0]) and math.isinf(w.margin_of_safety[-1])


def test_gusts_on_top_add_the_response_envelope_at_the_max_q_alpha_point():
    from servoelastic.analysis.response import analyse_response
    from servoelastic.flight.history import flight_history

    gust = "response.gust=[{velocity=10.0, gradient_length=30.0, start=0.05}]"
    common = [*CONSTANT, gust, "response.duration=0.3", "analysis.bending_modes=3"]
    w = wind_of(BOOST, [*common, "response.wind.gust=true"])
    assert w.gust is not None
    k = w.max_q_alpha_index
    assert w.gust.time == w.time[k]
    vehicle = load_case(BOOST)
    assert vehicle.trajectory is not None
    history = flight_history(vehicle, vehicle.trajectory)
    i = int(np.flatnonzero(history.time == w.time[k])[0])
    point = [
        f"flight.mach={float(history.mach[i])!r}",
        f"flight.speed={float(history.speed[i])!r}",
        f"flight.propellant_fraction={float(history.propellant_fraction[i])!r}",
    ]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        there = analyse_response(load_case(BOOST, [*common, *point]), w.dynamic_pressure[k])
    env = there.moment_envelope
    scale = np.abs(w.gust.peak).max()
    np.testing.assert_allclose(w.gust.maximum, w.bending_moment[k] + env.maximum, atol=1e-9 * scale)
    np.testing.assert_allclose(w.gust.minimum, w.bending_moment[k] + env.minimum, atol=1e-9 * scale)
    np.testing.assert_allclose(
        w.gust.peak, np.maximum(np.abs(w.gust.maximum), np.abs(w.gust.minimum)), rtol=0
    )


@pytest.mark.parametrize("rigid", [True, False])
def test_trimmed_loads_have_no_pitch_acceleration_and_are_the_loads_at_that_deflection(
    rigid, rigid_constant
):
    overrides = [*CONSTANT, "response.wind.trim=true", f"response.wind.rigid={str(rigid).lower()}"]
    w = wind_of(BOOST, overrides)
    assert w.trimmed and np.all(w.deflection != 0.0)
    untrimmed = np.abs(rigid_constant.pitch_acceleration).max()
    np.testing.assert_allclose(w.pitch_acceleration, 0.0, rtol=0, atol=1e-9 * untrimmed)
    k = w.max_q_alpha_index
    doc = loads_command(w, k, rigid=rigid, deflection=float(w.deflection[k]))
    assert doc["pitch_acceleration"] == pytest.approx(0.0, abs=1e-9 * untrimmed)
    scale = np.abs(doc["bending_moment"]).max()
    np.testing.assert_allclose(w.bending_moment[k], doc["bending_moment"], atol=1e-10 * scale)
    # a tail-controlled vehicle trims at positive alpha with the tail's lift down
    assert np.all(w.deflection < 0.0)


def test_on_the_trajectory_flight_path_the_wind_splits_into_normal_and_axial_parts():
    w = wind_of(BOOST, [*CONSTANT, "response.wind.flight_path='trajectory'"])
    h, v = np.array(BOOST_ALTITUDE, dtype=float), np.array(BOOST_SPEED[:7], dtype=float)
    for i in range(1, 6):  # interior points: central differences over 1 s
        gamma = math.asin((h[i + 1] - h[i - 1]) / 1.0 / v[i])
        assert w.flight_path_angle[i] == pytest.approx(gamma, rel=1e-13)
        alpha = math.atan(20.0 * math.sin(gamma) / (v[i] + 20.0 * math.cos(gamma)))
        assert w.angle_of_attack[i] == pytest.approx(alpha, rel=1e-13)
    # boost.toml climbs at about 75 degrees (its comment): the angle is below the vertical one
    assert 60.0 < math.degrees(w.flight_path_angle[8]) < 80.0
    vertical = wind_of(BOOST, CONSTANT)
    np.testing.assert_array_equal(vertical.flight_path_angle, 0.5 * np.pi)
    assert np.all(w.angle_of_attack[1:] < vertical.angle_of_attack[1:])
    # the first point's one-sided climb rate, (15180 - 15000) / 0.5 = 360 m/s, is above its
    # 300 m/s: the ratio is clipped to a vertical path, and a warning says so
    assert w.flight_path_angle[0] == 0.5 * np.pi
    (message,) = [m for m in w.warnings if "climb rate" in m]
    assert "at 1 of 29 points (t = 0 s)" in message


def test_a_large_change_of_the_air_relative_dynamic_pressure_is_reported():
    quiet = wind_of(BOOST, CONSTANT)  # (20 / 300)^2 = 0.44 % at most
    assert not any("air-relative" in m for m in quiet.warnings)
    strong = wind_of(BOOST, ["response.wind={altitude=[0.0, 4e4], speed=[50.0, 50.0]}"])
    (message,) = [m for m in strong.warnings if "air-relative" in m]
    assert "+2.78 % (t = 0 s)" in message  # (50 / 300)^2 on the vertical path

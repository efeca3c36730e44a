"""``[response.wind]`` in the case file: inline and CSV profiles, and bad input as one line
naming the field (docs/case-file.md, docs/loads.md "Wind along the trajectory")."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from servoelastic.case.load import bundled_case_path, load_case, read_toml
from servoelastic.errors import CaseError

BOOST = bundled_case_path("boost.toml")


def with_wind(*overrides: str):
    return load_case(BOOST, list(overrides))


def test_an_inline_profile_reaches_the_core():
    v = with_wind("response.wind={altitude=[0.0, 1e4, 3e4], speed=[5.0, -40.0, 20.0], gust=false}")
    assert v.response is not None and v.response.wind is not None
    np.testing.assert_array_equal(v.response.wind.altitude, [0.0, 1e4, 3e4])
    np.testing.assert_array_equal(v.response.wind.speed, [5.0, -40.0, 20.0])
    assert not v.response.wind.gust and not v.response.wind.rigid


@pytest.mark.parametrize(
    ("override", "expected"),
    [
        (
            "response.wind={altitude=[0.0, 1e4, 1e4], speed=[1.0, 2.0, 3.0]}",
            "response.wind.altitude[2] = 10000.0: not greater than "
            "response.wind.altitude[1] = 10000.0; altitudes must increase (m)",
        ),
        (
            "response.wind={altitude=[0.0, nan], speed=[1.0, 2.0]}",
            "response.wind.altitude[1] = nan:",
        ),
        (
            "response.wind={altitude=[0.0, 1e4], speed=[1.0, 400.0]}",
            "response.wind.speed[1] = 400.0:",
        ),
        (
            "response.wind={altitude=[0.0, 1e4], speed=[1.0]}",
            "response.wind.speed: 1 values for 2 altitudes",
        ),
        ("response.wind={altitude=[0.0, 1e4]}", "response.wind.speed: required key is missing"),
        (
            "response.wind={file='w.csv', altitude=[0.0], speed=[1.0]}",
            "response.wind: give either file or altitude and speed, not both",
        ),
        (
            "response.wind={altitude=[0.0], speed=[1.0], direction=1.0}",
            "response.wind.direction: unknown key",
        ),
        (
            "response.wind={altitude=[0.0], speed=[1.0], gust=true}",
            "response.wind.gust = true: the case has no [[response.gust]]",
        ),
    ],
)
def test_bad_inline_profiles_are_one_line_naming_the_field(override, expected):
    with pytest.raises(CaseError) as info:
        with_wind(override)
    message = str(info.value)
    assert expected in message and "\n" not in message


def test_trim_needs_a_pitch_control_surface():
    with pytest.raises(CaseError, match=r"^response.wind.trim = true: the case has no pitch "):
        with_wind(
            "aerodynamics.fin_set.0.control=[]",
            "control.pitch.enabled=false",
            "control.roll.enabled=false",
            "response.wind={altitude=[0.0], speed=[1.0], trim=true}",
        )


def test_a_staged_vehicle_is_refused_at_load():
    two_stage = Path(__file__).resolve().parents[1] / "data" / "two_stage.toml"
    with pytest.raises(CaseError, match=r"^response.wind: the wind loads of a staged vehicle"):
        load_case(two_stage, ["response.wind={altitude=[0.0], speed=[1.0]}"])


def test_a_wind_profile_needs_a_trajectory():
    with pytest.raises(CaseError, match=r"^response.wind: .*needs a \[trajectory\] section"):
        load_case(None, ["response.wind={altitude=[0.0], speed=[1.0]}"])


def write_case(tmp_path: Path, csv_text: str) -> Path:
    (tmp_path / "wind.csv").write_text(csv_text)
    text = BOOST.read_text() + '\n[response.wind]\nfile = "wind.csv"\n'
    case = tmp_path / "case.toml"
    case.write_text(text)
    read_toml(case)  # a valid TOML document
    return case


def test_a_csv_profile_is_read_relative_to_the_case_with_units(tmp_path):
    case = write_case(tmp_path, "# winds aloft\nAltitude (km),Wind speed (kn)\n0,10\n12.5,80\n")
    wind = load_case(case).response.wind  # type: ignore[union-attr]
    assert wind is not None and "wind.csv" in wind.source
    np.testing.assert_allclose(wind.altitude, [0.0, 12500.0])
    # the limits themselves are allowed: -1 km and 100 km, +-300 m/s
    case = write_case(tmp_path, "altitude (m),speed (m/s)\n-1000,-300\n100000,300\n")
    edge = load_case(case).response.wind  # type: ignore[union-attr]
    assert edge is not None
    np.testing.assert_array_equal(edge.altitude, [-1000.0, 100000.0])
    np.testing.assert_array_equal(edge.speed, [-300.0, 300.0])
    np.testing.assert_allclose(wind.speed, [10 * 1852 / 3600, 80 * 1852 / 3600], rtol=1e-15)


@pytest.mark.parametrize(
    ("csv_text", "expected"),
    [
        ("altitude,speed\n0,1\n0,2\n", "row 3: altitude 0.0 m is not greater than the row before"),
        ("altitude,speed\n0,1\n100,abc\n", "row 3, column 'speed': 'abc' is not a finite number"),
        ("altitude,speed\n0,1\n100,inf\n", "row 3, column 'speed': 'inf' is not a finite number"),
        ("altitude (mi),speed\n0,1\n", "row 1, column 'altitude (mi)': unit 'mi' not understood"),
        ("height,gust\n0,1\n", "no speed column"),
        ("altitude,speed\n0,1\n100,500\n", "row 3: wind speed 500.0 m/s is beyond +-300 m/s"),
        ("altitude,speed\n0,1\n100,-301\n", "row 3: wind speed -301.0 m/s is beyond +-300 m/s"),
        (
            "altitude,speed\n0,1\n100000.5,2\n",
            "row 3: altitude 100000.5 m is outside -1000 .. 100000 m",
        ),
        (
            "altitude,speed\n-1000.5,1\n0,2\n",
            "row 2: altitude -1000.5 m is outside -1000 .. 100000 m",
        ),
        ("altitude,speed\n0,1\n100\n", "row 3, column 'speed': '' is not a finite number"),
        (
            "altitude,speed\n0,1\n100,2\n50,3\n",
            "row 4: altitude 50.0 m is not greater than the row",
        ),
    ],
)
def test_bad_csv_profiles_are_one_line_naming_file_row_and_column(tmp_path, csv_text, expected):
    case = write_case(tmp_path, csv_text)
    with pytest.raises(CaseError) as info:
        load_case(case)
    message = str(info.value)
    assert message.startswith("response.wind.file = ") and expected in message, message
    assert "\n" not in message


def test_a_missing_csv_file_names_the_key(tmp_path):
    case = write_case(tmp_path, "altitude,speed\n0,1\n")
    (tmp_path / "wind.csv").unlink()
    with pytest.raises(CaseError, match=r"^response.wind.file = .*the file does not exist"):
        load_case(case)

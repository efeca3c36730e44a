"""``[response.wind]`` through the real CLI: ``run`` on the bundled boost writes
``results.json["response"]["wind"]`` (schema-valid, equal to ``servoelastic response
--json``), the report's "Wind (q-alpha) loads" subsection, ``wind_loads.csv`` and
``wind_loads.png``; bad input is one line, exit status 2, nothing written."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import jsonschema
import numpy as np
import pytest
from typer.testing import CliRunner

from servoelastic.case.load import bundled_case_path
from servoelastic.cli import app as cli_app
from servoelastic.report.results import results_schema

cli_app._register()
RUNNER = CliRunner()

BOOST = str(bundled_case_path("boost.toml"))

#: Plumbing, not physics: fewer modes, a coarser grid, one gain, eight trajectory points.
FAST = [
    "--set", "analysis.dynamic_pressure.points=61",
    "--set", "analysis.gain_sweep={channel='pitch', values=[0.025]}",
    "--set", "analysis.bending_modes=3",
    "--set", "analysis.torsion_modes=1",
    "--set", "trajectory.every=4",
]  # fmt: skip

PROFILE = "altitude=[0.0, 10000.0, 20000.0, 30000.0], speed=[5.0, 40.0, 60.0, 20.0]"
WIND = [
    "--set", f"response.wind={{{PROFILE}}}",
    "--set", "response.stations=9",
    "--set", "structure.bending_capacity=[300, 600, 900, 1000, 1000, 1000, 900, 600, 300]",
]  # fmt: skip


@pytest.fixture(scope="module")
def run_out(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("wind") / "out"
    result = RUNNER.invoke(cli_app.app, ["run", BOOST, "--out", str(out), "--quiet", *FAST, *WIND])
    assert result.exit_code in (0, 1), result.output  # the verdict is not this test's concern
    return out


def test_results_json_has_the_wind_loads_and_is_schema_valid(run_out):
    data = json.loads((run_out / "results.json").read_text())
    jsonschema.validate(data, results_schema())
    assert set(data["response"]) == {"wind"}  # no gust, command or turbulence in the case
    wind = data["response"]["wind"]
    assert wind["time"] == [0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 14.0]  # every 4th, the last
    assert np.array(wind["bending_moment"]).shape == (8, 9)
    k = int(np.argmax(np.abs(wind["q_alpha"])))
    assert wind["max_q_alpha"]["time"] == wind["time"][k]
    # the hand check of one point: 14 s is above the profile (30160 m): 20 m/s held
    assert wind["wind_speed"][-1] == 20.0
    assert wind["angle_of_attack"][-1] == pytest.approx(math.atan(20.0 / 1310.0), rel=1e-14)
    assert any("leaves the wind profile" in w for w in wind["warnings"])
    peak = np.abs(wind["bending_moment"]).max(axis=0)
    np.testing.assert_allclose(np.abs(wind["bending_moment_peak"]), peak, rtol=0)
    worst = wind["minimum_margin_of_safety"]
    j = wind["stations"].index(worst["station"])
    assert worst["value"] == pytest.approx(wind["bending_capacity"][j] / peak[j] - 1.0, rel=1e-12)
    assert wind["gust"] is None


def test_the_response_command_gives_the_same_wind_document(run_out):
    data = json.loads((run_out / "results.json").read_text())
    result = RUNNER.invoke(cli_app.app, ["response", BOOST, "--json", *FAST, *WIND])
    assert result.exit_code == 0, result.output
    alone = json.loads(result.stdout)
    assert set(alone) == {"wind"}
    a, b = data["response"]["wind"], alone["wind"]
    assert list(a) == list(b)
    for key in ("time", "q_alpha", "bending_moment_peak", "margin_of_safety"):
        np.testing.assert_allclose(np.array(b[key], dtype=float), np.array(a[key], dtype=float),
                                   rtol=1e-12)  # fmt: skip


def test_the_csv_report_and_figure_are_written_and_listed(run_out):
    data = json.loads((run_out / "results.json").read_text())
    wind = data["response"]["wind"]
    for name in ("wind_loads.csv", "wind_loads.png"):
        assert name in data["files"] and (run_out / name).is_file()
    rows = list(csv.reader((run_out / "wind_loads.csv").open()))
    assert rows[0][:9] == [
        "time (s)", "altitude (m)", "mach", "speed (m/s)", "dynamic_pressure (Pa)",
        "wind_speed (m/s)", "angle_of_attack (rad)", "q_alpha (Pa rad)", "deflection (rad)",
    ]  # fmt: skip
    table = np.array(rows[1:], dtype=float)
    np.testing.assert_array_equal(table[:, 0], wind["time"])
    np.testing.assert_array_equal(table[:, 7], wind["q_alpha"])
    np.testing.assert_array_equal(table[:, 8], 0.0)  # untrimmed
    np.testing.assert_array_equal(table[:, 9:], wind["bending_moment"])
    report = (run_out / "report.md").read_text()
    assert "### Wind (q-alpha) loads" in report
    top = wind["max_q_alpha"]["value"] * 180.0 / math.pi / 1e3
    assert f"| max \\|q alpha_w\\| | {top:.5g} | kPa deg |" in report
    assert "wind_loads.png" in report


def test_trim_and_gusts_on_top_are_schema_valid():
    gust = "response.gust=[{velocity=10.0, gradient_length=30.0, start=0.05}]"
    args = ["response", BOOST, "--json", *FAST, *WIND, "--set", gust]
    args += ["--set", "response.duration=0.3", "--set", "response.wind.gust=true"]
    args += ["--set", "response.wind.trim=true"]
    result = RUNNER.invoke(cli_app.app, args)
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    jsonschema.validate(doc, results_schema()["properties"]["response"])
    wind = doc["wind"]
    assert wind["trim"] and wind["gust"]["time"] == wind["max_q_alpha"]["time"]
    assert wind["gust"]["minimum_margin_of_safety"]["value"] == pytest.approx(
        min(m for m in wind["gust"]["margin_of_safety"] if m is not None), rel=1e-12
    )


def test_the_response_command_prints_the_q_alpha_table():
    result = RUNNER.invoke(cli_app.app, ["response", BOOST, *FAST, *WIND], env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    assert "max |q alpha_w|" in result.stdout and "peak |bending moment|" in result.stdout
    assert "minimum margin of safety (wind)" in result.stdout


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (
            ["response", BOOST, "--set", "response.wind={altitude=[0.0, 0.0], speed=[1.0, 2.0]}"],
            "response.wind.altitude[1] = 0.0: not greater than",
        ),
        (
            ["response", "--set", "response.wind={altitude=[0.0], speed=[1.0]}"],
            "response.wind: a wind profile is applied along the flight: the case needs a "
            "[trajectory] section",
        ),
        (
            ["run", "--set", "response.wind={altitude=[0.0], speed=[1.0]}"],
            "needs a [trajectory] section",
        ),
    ],
)
def test_bad_wind_input_is_one_line_exit_2_nothing_written(tmp_path, args, expected):
    out = tmp_path / "out"
    result = RUNNER.invoke(cli_app.app, [*args, "--out", str(out)])
    assert result.exit_code == 2, result.output
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1 and expected in lines[0], result.output
    assert "Traceback" not in result.output
    assert not out.exists()

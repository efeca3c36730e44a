"""``servoelastic atmosphere`` and the atmosphere/envelope inputs through the real CLI."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest
from typer.testing import CliRunner

from servoelastic.cli import app as cli_app
from servoelastic.report.results import results_schema

cli_app._register()
RUNNER = CliRunner()


def _invoke(*args: str):
    return RUNNER.invoke(cli_app.app, list(args))


def test_json_lists_with_units_and_suffixes() -> None:
    """0, 11 km and 36089.24 ft (= 11 km) as the same state; sea level is Table I's."""
    result = _invoke("atmosphere", "0", "11km", "36089.24ft", "--json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["altitude"] == pytest.approx([0.0, 11000.0, 11000.0], abs=1e-3)
    assert data["temperature"][0] == pytest.approx(288.15)
    assert data["pressure"][0] == pytest.approx(101325.0)
    assert data["density"][0] == pytest.approx(1.225, abs=5e-5)
    assert data["speed_of_sound"][0] == pytest.approx(340.294, abs=5e-4)
    assert data["pressure"][1] == pytest.approx(data["pressure"][2], rel=1e-7)


def test_table_and_offset() -> None:
    result = _invoke("atmosphere", "5000", "--temperature-offset", "15")
    assert result.exit_code == 0, result.output
    for unit in ("(K)", "(Pa)", "(kg/m^3)", "(m/s)", "(m)"):
        assert unit in result.stdout
    assert "+15 K" in result.stdout
    hot = json.loads(_invoke("atmosphere", "5000", "--json", "--temperature-offset", "15").stdout)
    std = json.loads(_invoke("atmosphere", "5000", "--json").stdout)
    assert hot["pressure"] == std["pressure"]
    assert hot["temperature"][0] == pytest.approx(std["temperature"][0] + 15.0)


@pytest.mark.parametrize(
    ("altitude", "fragment"),
    [
        ("90km", "ALTITUDE = '90km': altitude 90000 m is outside"),
        ("86001", "ALTITUDE = '86001': altitude 86001 m is outside"),
        ("5mi", "unknown length unit 'mi'"),
        ("high", "expected a number"),
    ],
)
def test_bad_altitude_one_line_exit_2(altitude: str, fragment: str) -> None:
    if altitude != "90km":  # one through the real entry point is enough
        result = _invoke("atmosphere", altitude)
        assert result.exit_code == 2 and fragment in result.output
        assert "Traceback" not in result.output
        return
    proc = subprocess.run(
        [sys.executable, "-m", "servoelastic", "atmosphere", altitude],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and fragment in lines[0]


@pytest.mark.parametrize(
    ("override", "fragment"),
    [
        ("flight.altitude=90000.0", "flight.altitude = 90000.0"),  # and mach, speed: 3 given
        ("analysis.envelope.mach=[0.0, 2.0]", "analysis.envelope.mach[0] = 0.0"),
        ("analysis.envelope.mach=[]", "analysis.envelope.mach = []"),
        ("flight.altitude=1000.0", "give altitude (m) with mach or with speed (m/s), not both"),
    ],
)
def test_bad_case_input_through_run(override: str, fragment: str, tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = _invoke("run", "--out", str(out), "--set", override)
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert fragment in result.output
    assert not out.exists()  # nothing half-written


def test_flight_above_86_km(tmp_path: Path) -> None:
    case = tmp_path / "high.toml"
    text = (Path(__file__).parents[2] / "src/servoelastic/cases/example.toml").read_text()
    case.write_text(text.replace("speed = 1400.0   # m/s", "altitude = 87000.0"))
    result = _invoke("aero", str(case))
    assert result.exit_code == 2
    assert "flight.altitude = 87000.0: above 86000 m" in result.output


FAST = [
    "--set",
    "analysis.dynamic_pressure.points=61",
    "--set",
    "analysis.gain_sweep={channel='pitch', values=[0.025]}",
    "--set",
    "analysis.bending_modes=2",
    "--set",
    "analysis.torsion_modes=0",
    "--set",
    "control.roll.enabled=false",
    "--set",
    "analysis.envelope.mach=[2.0, 4.7]",
]


def test_run_writes_envelope(tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = _invoke("run", "--out", str(out), "--quiet", *FAST)
    assert result.exit_code == 0, result.output
    data = json.loads((out / "results.json").read_text())
    jsonschema.validate(data, results_schema())
    assert [p["mach"] for p in data["envelope"]] == [2.0, 4.7]
    crossings = data["envelope"][1]["channels"]["pitch"]["instabilities"]
    assert crossings and all(c["speed"] > 0 for c in crossings)
    assert {"envelope.csv", "envelope.png"} <= set(data["files"])
    rows = list(csv.DictReader((out / "envelope.csv").open()))
    assert len(rows) == sum(
        len(ch["instabilities"]) for p in data["envelope"] for ch in p["channels"].values()
    )
    report = (out / "report.md").read_text()
    assert "Matched-point envelope" in report and "envelope.png" in report

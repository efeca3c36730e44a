"""``run`` judges the wind (q-alpha) loads (docs/loads.md, "The verdict on the loads"): on the
bundled boost with ``[response.wind]`` and a capacity below ``1.4 x`` the q-alpha envelope's
peak, ``run --strict`` exits 1, ``results.json["verdict"]["loads"]["wind"]`` holds the margins
recomputed here from ``results.json["response"]["wind"]``, the last line and the report name
the station, the time, the Mach number and ``q alpha``; a capacity just above passes (exit
0); without a capacity the report says the loads are not judged.

The loop margins' requirements are relaxed below what the boost's pitch loop achieves with
these settings (2.47 dB and 23.7 deg at 60 kPa, 1.12 dB and 7.9 deg at 80 kPa, from
``results.json``'s clearance rows; the boost's own requirements fail) so that the loads
alone decide the exit status."""

from __future__ import annotations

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

#: Plumbing, not physics (as tests/cli/test_cli_wind.py), and margins the channels meet.
CASE = [
    "--set", "analysis.dynamic_pressure.points=61",
    "--set", "analysis.gain_sweep={channel='pitch', values=[0.025]}",
    "--set", "analysis.bending_modes=3",
    "--set", "analysis.torsion_modes=1",
    "--set", "trajectory.every=4",
    "--set", "requirements.operating_aeroelastic={gain_margin_db=1.0, phase_margin_deg=5.0}",
    "--set", "requirements.limit_aeroelastic={gain_margin_db=0.5, phase_margin_deg=5.0}",
    "--set", "response.wind={altitude=[0.0, 10000.0, 20000.0, 30000.0], "
             "speed=[5.0, 40.0, 60.0, 20.0]}",
    "--set", "response.stations=9",
]  # fmt: skip

#: docs/loads.md's allowable moment: the envelope's 810 N m at 3.375 m x 1.4 exceeds 1000.
CAPACITY = "structure.bending_capacity=[300, 600, 900, 1000, 1000, 1000, 900, 600, 300]"


def run(out: Path, *extra: str):
    args = ["run", BOOST, "--out", str(out), "--quiet", "--no-plots", "--strict", *CASE, *extra]
    return RUNNER.invoke(cli_app.app, args)


@pytest.fixture(scope="module")
def failed(tmp_path_factory):
    out = tmp_path_factory.mktemp("windverdict") / "out"
    return run(out, "--set", CAPACITY), out


def test_strict_exits_1_and_the_margins_are_recomputed_from_the_wind_peaks(failed):
    result, out = failed
    assert result.exit_code == 1, result.output
    data = json.loads((out / "results.json").read_text())
    jsonschema.validate(data, results_schema())
    verdict = data["verdict"]
    assert all(item["pass"] for item in verdict["channels"].values())  # the loads decide
    loads, wind = verdict["loads"], data["response"]["wind"]
    assert loads["pass"] is False and verdict["pass"] is False
    assert loads["stations"] is None  # no gust or command: no time response judged
    judged = loads["wind"]
    peak = np.abs(np.array(wind["bending_moment_peak"]))
    capacity = np.array(wind["bending_capacity"])
    margin = capacity[1:-1] / (1.4 * peak[1:-1]) - 1.0
    np.testing.assert_allclose(judged["margin_of_safety"][1:-1], margin, rtol=1e-12)
    j = 1 + int(np.argmin(margin))
    worst = judged["minimum_margin_of_safety"]
    assert worst["station"] == wind["stations"][j]
    assert worst["time"] == wind["bending_moment_peak_time"][j]
    assert worst["value"] == pytest.approx(margin[j - 1], rel=1e-12) and worst["value"] < 0.0
    k = wind["time"].index(worst["time"])
    assert judged["mach_of_peak"][j] == wind["mach"][k]
    q_alpha = math.degrees(wind["q_alpha"][k]) / 1e3
    line = result.output.strip().splitlines()[-1]
    assert line.startswith("verdict: FAIL: wind: bending moment"), line
    assert (
        f"at {worst['station']:.3g} m (t = {worst['time']:.3g} s, Mach {wind['mach'][k]:.3g}, "
        f"q alpha {q_alpha:.3g} kPa deg) x 1.4 exceeds" in line
    )
    verdict_section = (out / "report.md").read_text().split("## Verdict")[1].split("\n## ")[0]
    assert "FAIL: the loads does not meet the requirements." in verdict_section
    assert f"Wind: the least margin of safety along the trajectory is {worst['value']:.3g}" in (
        verdict_section
    )


@pytest.mark.parametrize(("scale", "code"), [(1.001, 0), (0.999, 1)])
def test_a_capacity_just_above_the_factored_peak_passes_just_below_fails(
    failed, tmp_path, scale, code
):
    # a uniform capacity (the table is over the structure's stations, not the loads'):
    # 0.1 % above or below 1.4 x the largest peak of the envelope
    _, out = failed
    wind = json.loads((out / "results.json").read_text())["response"]["wind"]
    largest = float(np.abs(np.array(wind["bending_moment_peak"])).max())
    capacity = ", ".join([repr(1.4 * largest * scale)] * 9)
    result = run(tmp_path / "out", "--set", f"structure.bending_capacity=[{capacity}]")
    assert result.exit_code == code, result.output
    judged = json.loads((tmp_path / "out" / "results.json").read_text())["verdict"]["loads"]
    assert judged["wind"]["pass"] is (code == 0) and judged["pass"] is (code == 0)
    worst = judged["wind"]["minimum_margin_of_safety"]
    assert worst["value"] == pytest.approx(scale - 1.0, rel=1e-9)


def test_without_a_capacity_the_wind_is_not_judged(tmp_path):
    result = run(tmp_path / "out")
    assert result.exit_code == 0, result.output
    data = json.loads((tmp_path / "out" / "results.json").read_text())
    loads = data["verdict"]["loads"]
    assert loads["pass"] is None and loads["wind"]["pass"] is None
    report = (tmp_path / "out" / "report.md").read_text()
    assert "Loads: no capacity given: loads not judged" in report

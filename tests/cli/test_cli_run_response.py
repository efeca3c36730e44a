"""``servoelastic run`` with ``[response]`` gusts and commands: ``results.json["response"]``
equals ``servoelastic response --json`` and is schema-valid, the report's "Response and
loads" section and the CSVs and figures are written; without inputs the key is null."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import jsonschema
import numpy as np
import pytest

from servoelastic.report.results import results_schema

CASE = [
    "--set", "response.gust=[{velocity=10.0, gradient_length=30.0, start=0.05}]",
    "--set", "response.command=[{kind='doublet', amplitude=0.05, start=0.2, width=0.05}]",
    "--set", "structure.bending_capacity=[100, 200, 300, 400, 500, 500, 400, 300, 100]",
    "--set", "response.stations=9",
    "--set", "response.duration=0.5",
    "--set", "response.turbulence={model='dryden', intensity=2.0, scale_length=300.0}",
    "--set", "analysis.dynamic_pressure={start=0.0, stop=2.0e5, points=41}",
]  # fmt: skip


def servoelastic(*args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "COLUMNS": "120"}
    return subprocess.run(
        [sys.executable, "-m", "servoelastic", *args],
        capture_output=True, text=True, timeout=300, check=False, env=env,
    )  # fmt: skip


def assert_same(a, b, path="response"):
    """``a == b`` through dicts and lists, numbers to 1e-12 of their array's largest
    magnitude (run and the command use different BLAS thread counts: rounding differs)."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and list(a) == list(b), path
        for key in a:
            assert_same(a[key], b[key], f"{path}.{key}")
    elif isinstance(a, list) and a and all(isinstance(v, float | int | list | None) for v in a):
        x = np.array(a, dtype=float)  # None (a margin where M = 0) is nan in both
        y = np.array(b, dtype=float)
        assert x.shape == y.shape, path
        scale = np.nanmax(np.abs(x)) if x.size else 0.0
        np.testing.assert_allclose(y, x, rtol=1e-12, atol=1e-12 * scale, err_msg=path)
    elif isinstance(a, float):
        assert b == pytest.approx(a, rel=1e-12), path
    else:
        assert a == b, path


@pytest.fixture(scope="module")
def run_out(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("run") / "out"
    done = servoelastic("run", "--out", str(out), *CASE)
    assert done.returncode in (0, 1), done.stderr  # the verdict is not this test's concern
    return out


def test_results_response_equals_the_response_command_and_is_schema_valid(run_out):
    results = json.loads((run_out / "results.json").read_text())
    jsonschema.validate(results, results_schema())
    done = servoelastic("response", "--json", *CASE)
    assert done.returncode == 0, done.stderr
    alone = json.loads(done.stdout)
    assert_same(results["response"], alone)
    assert set(results["response"]) == {"time", "inputs", "outputs", "loads", "peaks", "turbulence"}


def test_the_report_has_the_section_and_the_files_are_listed(run_out):
    results = json.loads((run_out / "results.json").read_text())
    for name in (
        "response.csv", "response_bending_moment.csv", "response_shear_force.csv",
        "response_envelope.csv", "response_time_histories.png", "response_moment_envelope.png",
        "response_turbulence.csv", "response_turbulence_psd.png",
    ):  # fmt: skip
        assert name in results["files"] and (run_out / name).is_file(), name
    report = (run_out / "report.md").read_text()
    assert "## Response and loads" in report
    peak = results["response"]["peaks"]["bending_moment"]
    assert f"| bending moment | {peak['value']:.5g} | N m |" in report
    worst = results["response"]["loads"]["minimum_margin_of_safety"]
    assert f"Minimum margin of safety {worst['value']:.3g}" in report
    assert "(response_moment_envelope.png)" in report
    assert "### Turbulence" in report and "(response_turbulence_psd.png)" in report


def test_without_inputs_the_response_is_null(tmp_path):
    out = tmp_path / "out"
    done = servoelastic(
        "run", "--out", str(out), "--no-plots",
        "--set", "analysis.dynamic_pressure={start=0.0, stop=2.0e5, points=21}",
    )  # fmt: skip
    assert done.returncode in (0, 1), done.stderr
    results = json.loads((out / "results.json").read_text())
    assert results["response"] is None
    assert "Response and loads" not in (out / "report.md").read_text()
    assert not (out / "response.csv").exists()


def test_the_verdict_judges_the_loads_with_the_factor_of_safety(run_out):
    # results.json's verdict recomputed from its own response section: the envelope's
    # largest |M| per station, capacity / (1.4 |M|) - 1 (NASA-STD-5001's ultimate factor)
    results = json.loads((run_out / "results.json").read_text())
    loads = results["verdict"]["loads"]
    response = results["response"]["loads"]
    env = response["bending_moment_envelope"]
    peak = np.maximum(np.abs(env["maximum"]), np.abs(env["minimum"]))
    capacity = np.array(response["bending_capacity"])
    assert loads["factor_of_safety"] == 1.4
    margin = np.array(loads["margin_of_safety"][1:-1], dtype=float)
    np.testing.assert_allclose(margin, capacity[1:-1] / (1.4 * peak[1:-1]) - 1.0, rtol=1e-12)
    assert loads["pass"] is True and loads["reasons"] == []
    report = (run_out / "report.md").read_text()
    assert "Loads: the least margin of safety over the gusts and commands is" in report


def test_a_failing_load_fails_the_run_under_strict_and_the_line_says_where(tmp_path):
    out = tmp_path / "out"
    small = [
        "--set", "structure.bending_capacity=[10, 20, 30, 40, 50, 50, 40, 30, 10]",
        "--set", "requirements.load_factor_of_safety=1.25",
    ]  # fmt: skip
    done = servoelastic("run", "--out", str(out), "--no-plots", "--strict", *CASE, *small)
    assert done.returncode == 1, done.stderr
    results = json.loads((out / "results.json").read_text())
    jsonschema.validate(results, results_schema())
    loads = results["verdict"]["loads"]
    assert loads["pass"] is False and results["verdict"]["pass"] is False
    worst = loads["minimum_margin_of_safety"]
    assert worst["value"] == pytest.approx(
        worst["bending_capacity"] / (1.25 * worst["peak_bending_moment"]) - 1.0, rel=1e-12
    )
    line = done.stdout.strip().splitlines()[-1]
    assert line.startswith("verdict: FAIL") and "response: " in line, line
    assert f"at {worst['station']:.3g} m (t = {worst['time']:.3g} s) x 1.25 exceeds" in line
    assert "FAIL" in (out / "report.md").read_text().split("## Verdict")[1].split("##")[0]


def test_without_a_capacity_the_report_says_the_loads_are_not_judged(tmp_path):
    out = tmp_path / "out"
    case = [a for a in CASE if not a.startswith("structure.bending_capacity")]
    case = [a for i, a in enumerate(case) if not (a == "--set" and case[i + 1] == "--set")]
    done = servoelastic("run", "--out", str(out), "--no-plots", *case)
    assert done.returncode in (0, 1), done.stderr
    results = json.loads((out / "results.json").read_text())
    assert results["verdict"]["loads"]["pass"] is None
    assert "no capacity given: loads not judged" in (out / "report.md").read_text()


@pytest.mark.parametrize(
    ("setting", "expected"),
    [
        ("requirements.load_factor_of_safety=0.5", "requirements.load_factor_of_safety = 0.5:"),
        ("requirements.turbulence_exceedance_rate=-1", "requirements.turbulence_exceedance_rate"),
    ],
)
def test_a_bad_load_requirement_is_one_line_and_exit_2(setting, expected, tmp_path):
    out = tmp_path / "out"
    done = servoelastic("run", "--out", str(out), "--set", setting)
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0] and "Traceback" not in done.stderr
    assert not out.exists()

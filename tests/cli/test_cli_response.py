"""The real ``servoelastic response`` command: the JSON document's keys, shapes and peaks,
the envelope and margins, the CSV files and figures, and bad input (one line, exit 2)."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys

import numpy as np
import pytest

GUST = "response.gust=[{velocity=10.0, gradient_length=30.0, start=0.05}]"
DOUBLET = "response.command=[{kind='doublet', amplitude=0.05, start=0.1, width=0.05}]"
CAPACITY = "structure.bending_capacity=[100, 200, 300, 400, 500, 500, 400, 300, 100]"
SHORT = ["--set", "response.duration=0.6", "--set", "response.stations=11"]


def run(*args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "COLUMNS": "120"}
    return subprocess.run(
        [sys.executable, "-m", "servoelastic", "response", *args],
        capture_output=True, text=True, timeout=180, check=False, env=env,
    )  # fmt: skip


@pytest.fixture(scope="module")
def gust_and_doublet(tmp_path_factory):
    base = tmp_path_factory.mktemp("response")
    out, plot = base / "csv", base / "figures"
    done = run(
        "--json", "--set", GUST, "--set", DOUBLET, "--set", CAPACITY, *SHORT,
        "--out", str(out), "--plot", str(plot),
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout), out, plot


def full_rate(out):
    """The CSVs' full-rate histories: ``(time, {column: values}, moment (T, S))``."""
    with (out / "response.csv").open() as stream:
        rows = list(csv.reader(stream))
    table = np.array(rows[1:], dtype=float)
    columns = {name.split(" (")[0]: table[:, k] for k, name in enumerate(rows[0])}
    with (out / "response_bending_moment.csv").open() as stream:
        moment = np.array(list(csv.reader(stream))[1:], dtype=float)[:, 1:]
    return table[:, 0], columns, moment


def test_json_has_exactly_the_issue_keys_and_consistent_peaks(gust_and_doublet):
    doc, out, _ = gust_and_doublet
    assert set(doc) == {"time", "inputs", "outputs", "loads", "peaks"}
    assert np.array(doc["loads"]["bending_moment"]).shape == (len(doc["time"]), 11)
    time, columns, moment = full_rate(out)  # every sample: the peaks are of these
    assert time.size == doc["inputs"]["samples"]
    assert time[-1] == pytest.approx(0.6, abs=doc["inputs"]["time_step"])
    assert doc["inputs"]["automatic_time_step"] and not doc["inputs"]["automatic_duration"]
    assert doc["inputs"]["dynamic_pressure"] == 6.0e4  # the operating one
    # the peak is the sample of largest |M| over time and stations, with its time and place
    k, j = np.unravel_index(np.argmax(np.abs(moment)), moment.shape)
    peak = doc["peaks"]["bending_moment"]
    assert peak["value"] == moment[k, j] and peak["time"] == time[k]
    assert peak["station"] == doc["loads"]["stations"][j]
    deflection = columns["deflection"]
    assert doc["peaks"]["deflection"]["value"] == deflection[np.argmax(np.abs(deflection))]
    # both inputs are there: the gust at the nose, the doublet's +-0.05 rad/s
    assert max(columns["gust_velocity"]) == pytest.approx(10.0, rel=1e-3)
    assert max(columns["reference"]) == 0.05 and min(columns["reference"]) == -0.05
    assert doc["outputs"]["units"]["deflection"] == "rad"


def test_json_histories_are_every_k_th_full_rate_sample(gust_and_doublet):
    # results.json stays small (docs/results.md): at most 401 samples, every k-th of the
    # CSVs' rows from the first, k = ceil((T - 1) / 400); the peaks are of every sample
    doc, out, _ = gust_and_doublet
    time, columns, moment = full_rate(out)
    k = doc["inputs"]["stored_every"]
    assert time.size > 401 and k == -(-(time.size - 1) // 400)
    assert len(doc["time"]) <= 401 and len(doc["time"]) == len(time[::k])
    np.testing.assert_array_equal(doc["time"], time[::k])
    np.testing.assert_array_equal(doc["loads"]["bending_moment"], moment[::k])
    np.testing.assert_array_equal(doc["outputs"]["deflection"], columns["deflection"][::k])
    np.testing.assert_array_equal(doc["inputs"]["reference"], columns["reference"][::k])
    stored = np.array(doc["loads"]["bending_moment"])
    assert abs(doc["peaks"]["bending_moment"]["value"]) == np.max(np.abs(moment))
    assert np.max(np.abs(stored)) < np.max(np.abs(moment))  # the stored rows miss the peak


def test_envelope_and_margins_follow_the_moments(gust_and_doublet):
    doc, out, _ = gust_and_doublet
    loads = doc["loads"]
    _, _, moment = full_rate(out)
    env = loads["bending_moment_envelope"]
    np.testing.assert_array_equal(env["maximum"], moment.max(axis=0))
    np.testing.assert_array_equal(env["minimum"], moment.min(axis=0))
    worst = np.max(np.abs(moment), axis=0)
    j = 5
    assert loads["margin_of_safety"][j] == pytest.approx(
        loads["bending_capacity"][j] / worst[j] - 1.0, rel=1e-12
    )
    assert loads["margin_of_safety"][0] is None  # no load at the nose tip: no margin
    least = min(m for m in loads["margin_of_safety"] if m is not None)
    assert loads["minimum_margin_of_safety"]["value"] == pytest.approx(least)


def test_csv_files_hold_the_time_histories(gust_and_doublet):
    doc, out, plot = gust_and_doublet
    names = sorted(p.name for p in out.iterdir())
    assert names == [
        "response.csv",
        "response_bending_moment.csv",
        "response_envelope.csv",
        "response_shear_force.csv",
    ]
    with (out / "response.csv").open() as stream:
        rows = list(csv.reader(stream))
    header = rows[0]
    assert header[:3] == ["time (s)", "gust_velocity (m/s)", "reference (rad/s)"]
    assert "deflection (rad)" in header and "sensed_rate (rad/s)" in header
    assert len(rows) - 1 == doc["inputs"]["samples"]
    k = doc["inputs"]["stored_every"]
    column = header.index("deflection (rad)")
    np.testing.assert_array_equal(
        [float(r[column]) for r in rows[1::k]], doc["outputs"]["deflection"]
    )
    with (out / "response_bending_moment.csv").open() as stream:
        moments = list(csv.reader(stream))
    np.testing.assert_array_equal(
        np.array(moments[1::k], dtype=float)[:, 1:], doc["loads"]["bending_moment"]
    )
    figures = sorted(p.name for p in plot.iterdir())
    assert figures == ["response_moment_envelope.png", "response_time_histories.png"]
    assert all((plot / f).stat().st_size > 10_000 for f in figures)


def test_human_output_names_the_peak_and_the_margin():
    done = run("--set", GUST, "--set", CAPACITY, *SHORT)
    assert done.returncode == 0, done.stderr
    assert "bending moment envelope over time" in done.stdout
    assert "minimum margin of safety" in done.stdout and "the structure holds" in done.stdout
    assert "time step" in done.stdout and "(automatic)" in done.stdout


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (
            (),
            "response: the case has no [[response.gust]], [[response.command]], "
            "[response.turbulence] or [response.wind]",
        ),
        (
            ("--set", GUST, "--set", "response.command=[{channel='roll', amplitude=0.1}]"),
            "response.command[0].channel = 'roll': one loop per response: the gusts",
        ),
        (
            ("--set", GUST, "--set", "response.time_step=1e-6", "--set", "response.duration=5"),
            "response.time_step = 1e-06: 5000001 time samples",
        ),
        (("--set", GUST, "-q", "0"), "--dynamic-pressure = '0': must be > 0 Pa"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(args, expected, tmp_path):
    out = tmp_path / "out"
    done = run(*args, "--out", str(out))
    assert done.returncode == 2, done.stdout + done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0], done.stderr
    assert "Traceback" not in done.stderr
    assert not out.exists()  # nothing half-written


TURBULENCE = (
    "response.turbulence={model='von_karman', intensity=3.0, scale_length=300.0, "
    "bending_moment_level=200.0}"
)


def test_turbulence_only_document_psd_rms_and_rice(tmp_path):
    out, plot = tmp_path / "csv", tmp_path / "figures"
    done = run(
        "--json", "--set", TURBULENCE, "--set", CAPACITY, "--set", "response.stations=9",
        "--out", str(out), "--plot", str(plot),
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    doc = json.loads(done.stdout)
    assert set(doc) == {"turbulence"}  # no time response without gusts or commands
    t = doc["turbulence"]
    assert t["model"] == "von_karman" and t["penetration"] is True
    omega = np.array(t["frequency"])
    loads = t["loads"]
    psd = np.array(loads["bending_moment_psd"])  # (W, S)
    rms = np.array(loads["bending_moment_rms"])
    # the rms is the PSD's area (plus the small tail beyond the grid)
    j = int(np.argmax(rms))
    assert rms[j] > 10.0  # N m
    assert np.sqrt(np.trapezoid(psd[:, j], omega)) == pytest.approx(rms[j], rel=1e-3)
    # Rice: N(a) = N0 exp(-a^2 / 2 sigma^2), at the capacity and at the given level
    n0 = np.array(loads["bending_moment_zero_crossing_rate"])
    capacity = np.array(loads["bending_capacity"])
    expected = n0[j] * np.exp(-(capacity[j] ** 2) / (2 * rms[j] ** 2))
    assert loads["capacity_exceedance_rate"][j] == pytest.approx(expected, rel=1e-12)
    level = n0[j] * np.exp(-(200.0**2) / (2 * rms[j] ** 2))
    assert loads["level_exceedance_rate"][j] == pytest.approx(level, rel=1e-12)
    assert (out / "response_turbulence.csv").is_file()
    assert (plot / "response_turbulence_psd.png").stat().st_size > 10_000
    with (out / "response_turbulence.csv").open() as stream:
        assert sum(1 for _ in stream) == omega.size + 1


def test_turbulence_human_output():
    done = run("--set", TURBULENCE, "--set", "response.stations=5")
    assert done.returncode == 0, done.stderr
    assert "von_karman turbulence, 3 m/s rms, L = 300 m" in done.stdout
    assert "exceedances of 200 N m (1/s)" in done.stdout


@pytest.mark.parametrize(
    ("command", "states"),
    [
        ("{channel='yaw', kind='doublet', amplitude=0.05, start=0.05, width=0.05}", "beta"),
        ("{channel='roll', amplitude=0.05, start=0.05}", "p"),
    ],
)
def test_yaw_and_roll_commands_are_computed_and_schema_valid(command, states, tmp_path):
    import jsonschema

    from servoelastic.report.results import results_schema

    out = tmp_path / "out"
    done = run(
        "--json", "--set", f"response.command=[{command}]", "--set", CAPACITY, *SHORT,
        "--out", str(out),
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    doc = json.loads(done.stdout)
    schema = results_schema()
    jsonschema.validate(doc, {**schema["properties"]["response"], "$defs": schema["$defs"]})
    channel = "yaw" if states == "beta" else "roll"
    assert doc["inputs"]["channel"] == channel and states in doc["outputs"]
    with (out / "response.csv").open() as stream:
        header = next(csv.reader(stream))
    assert f"{states} (rad{'/s' if states == 'p' else ''})" in header
    moment = np.array(doc["loads"]["bending_moment"])
    if channel == "roll":  # no bending: zero loads, no margins, a warning says so
        assert not np.any(moment) and doc["loads"]["margin_of_safety"] is None
        assert any("does not bend the body" in w for w in doc["outputs"]["warnings"])
        assert "roll_acceleration" in doc["outputs"] and "alpha" not in doc["outputs"]
    else:
        assert np.abs(moment).max() > 0.0 and doc["loads"]["minimum_margin_of_safety"]

"""One definition of a root's frequency, ``|Im lambda| / 2 pi`` (the damped frequency, 0 for
a real root), in every output: ``model --json``, ``roots.csv`` and ``results.json``."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import pytest
from typer.testing import CliRunner

from servoelastic.cli import app as cli

cli._register()


@pytest.fixture(scope="module")
def bundled_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("run") / "out"
    result = CliRunner().invoke(cli.app, ["run", "--quiet", "--out", str(out)])
    assert result.exit_code == 0, result.output
    return out


def model_poles(qbar: str) -> list[dict]:
    result = CliRunner().invoke(cli.app, ["model", "-q", qbar, "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)["channels"]["pitch"]["poles"]


def test_model_json_and_roots_csv_agree_on_a_damped_root(bundled_run: Path) -> None:
    """At qbar = 0 every pitch root of ``model --json`` has the ``frequency_hz`` of the
    ``roots.csv`` row with the same root (1e-9 relative). The well-damped roots (the rate
    gyro's zeta = 0.7 pair) would differ by a factor 1/sqrt(1 - zeta^2) = 1.4 under the
    undamped definition ``|lambda| / 2 pi``, so this test fails if either output uses it."""
    with open(bundled_run / "roots.csv", newline="") as stream:
        rows = [
            r
            for r in csv.DictReader(stream)
            if r["channel"] == "pitch" and float(r["dynamic_pressure"]) == 0.0
        ]
    poles = model_poles("0")
    checked = 0
    for pole in poles:
        if pole["imag"] < 0.0:
            continue
        row = min(
            rows,
            key=lambda r: abs(
                complex(float(r["real"]), float(r["imag"])) - complex(pole["real"], pole["imag"])
            ),
        )
        assert float(row["imag"]) == pytest.approx(pole["imag"], rel=1e-7, abs=1e-9)
        assert pole["frequency_hz"] == pytest.approx(
            float(row["frequency_hz"]), rel=1e-7, abs=1e-12
        )
        assert pole["frequency_hz"] == pytest.approx(abs(pole["imag"]) / (2 * math.pi), rel=1e-12)
        checked += 1
    damped = [p for p in poles if p["imag"] > 0 and p["damping_ratio"] > 0.5]
    assert damped, "the bundled example has a well-damped pair (the rate gyro)"
    reals = [p for p in poles if p["imag"] == 0.0]
    assert reals and all(p["frequency_hz"] == 0.0 for p in reals)
    assert checked >= 5


def test_model_json_and_results_json_agree_on_the_flutter_root(bundled_run: Path) -> None:
    """At the flutter onset of ``results.json`` (pitch), ``model -q <onset> --json`` has a
    root on the axis (|real| below 1e-4 of its size) of the same branch whose frequency
    equals ``flutter_frequency_hz`` (1e-5 relative: the onset is refined to 1e-6)."""
    pitch = json.loads((bundled_run / "results.json").read_text())["channels"]["pitch"]
    onset = pitch["flutter_dynamic_pressure"]
    poles = model_poles(repr(onset))
    on_axis = min((p for p in poles if p["imag"] > 0), key=lambda p: abs(p["real"]))
    assert abs(on_axis["real"]) < 1e-4 * math.hypot(on_axis["real"], on_axis["imag"])
    assert on_axis["label"] == pitch["flutter_branch"]
    assert on_axis["frequency_hz"] == pytest.approx(pitch["flutter_frequency_hz"], rel=1e-5)

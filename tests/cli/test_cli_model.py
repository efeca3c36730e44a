"""The real ``servoelastic model`` command: output, export and bad input."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from servoelastic.cli import app

app._register()

CASE = Path(__file__).parents[1] / "data" / "model_basic.toml"


def run(*args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "COLUMNS": "120"}
    return subprocess.run(
        [sys.executable, "-m", "servoelastic", "model", *args],
        capture_output=True, text=True, timeout=120, check=False, env=env,
    )  # fmt: skip


def aero_available() -> bool:
    try:
        import servoelastic.aero.model  # noqa: F401
    except ImportError:
        return False
    return True


needs_aero = pytest.mark.skipif(not aero_available(), reason="servoelastic.aero.model not built")


@pytest.mark.parametrize(
    ("override", "field", "reason"),
    [
        ("control.pitch.actuator.numerator=[1.0, 0.0, 0.0, 0.0]", "numerator", "improper"),
        ("control.pitch.sensor.denominator=[0.0, 1.0]", "denominator", "leading coefficient"),
        ("control.pitch.sensor.numerator=[]", "control.pitch.sensor.numerator", ""),
        ("control.pitch.gain=nan", "control.pitch.gain", "finite"),
        ("control.pitch.sensor_station=7.5", "control.pitch.sensor_station", "off the body"),
        ("control.roll.sensor_station=-0.5", "control.roll.sensor_station", "off the body"),
        ('aerodynamics.fin_set.0.control=["pitch", "yaw"]', "control.roll", "cannot actuate"),
        ('aerodynamics.fin_set.0.control=["pitch", "roll"]', "control.yaw", "by symmetry"),
        ("control.pitch.actuator.numerator=[1.0, 0.0, 1.0]", "actuator", "strictly proper"),
        ("control.pitch.gain=inf", "control.pitch.gain", "finite"),
        ('control.pitch.gain="0.1"', "control.pitch.gain", ""),
        ("control.pitch.compensator.0.denominator=[0.0]", "compensator[0].denominator", ""),
        (
            'aerodynamics.control_surface=[{channels=["pitch"], station=9.0, effectiveness=0.1}]',
            "aerodynamics.control_surface[0].station",
            "off the body",
        ),
        ("control.yaw.enabled=false", "", ""),
        # documented maximum orders (issue 18: 20,000 coefficients ran out of memory)
        (
            f"control.pitch.sensor.denominator=[{', '.join(['1.0'] * 21)}]",
            "denominator",
            "at most 20",
        ),
        (
            f"control.pitch.sensor.denominator=[{', '.join(['1.0'] * 20000)}]",
            "sensor.denominator",
            "20000 coefficients",
        ),
        (
            "control.pitch.compensator=["
            + ", ".join(["{numerator=[1.0], denominator=[1.0]}"] * 21)
            + "]",
            "control.pitch.compensator",
            "at most 20 compensators",
        ),
    ],
)
def test_bad_input_names_the_field(override: str, field: str, reason: str) -> None:
    """In process through typer's CliRunner on the real app (fast); one bad input also
    runs as a subprocess below."""
    result = CliRunner().invoke(
        app.app, ["model", str(CASE), "--dynamic-pressure", "1e5", "--set", override]
    )
    if override == "control.yaw.enabled=false":  # a disabled loop needs no other keys
        assert result.exit_code == 0, result.stderr
        return
    assert result.exit_code == 2, result.stderr
    assert field in result.stderr and reason in result.stderr
    assert "Traceback" not in result.stderr
    assert result.stdout == ""


def test_bad_input_through_a_subprocess() -> None:
    result = run(str(CASE), "--dynamic-pressure", "1e5", "--set", "control.pitch.gain=nan")
    assert result.returncode == 2
    assert "control.pitch.gain = nan" in result.stderr and "Traceback" not in result.stderr
    assert result.stdout == ""


def test_negative_dynamic_pressure_is_rejected() -> None:
    result = run(str(CASE), "--dynamic-pressure", "-5")
    assert result.returncode == 2
    assert "--dynamic-pressure" in result.stderr and ">= 0" in result.stderr
    assert "Traceback" not in result.stderr


def test_missing_case_and_bad_export_name(tmp_path: Path) -> None:
    result = run(str(tmp_path / "nope.toml"), "--dynamic-pressure", "0")
    assert result.returncode == 2 and "does not exist" in result.stderr
    result = run(str(CASE), "--dynamic-pressure", "0", "--export", str(tmp_path / "m.txt"))
    assert result.returncode == 2 and ".npz" in result.stderr
    assert not (tmp_path / "m.txt").exists()


@needs_aero
def test_json_lists_states_and_labelled_poles(tmp_path: Path) -> None:
    """End to end: modes, aerodynamics, model; JSON on stdout only; the .npz export holds
    the same state matrix."""
    target = tmp_path / "model.npz"
    result = run(str(CASE), "--dynamic-pressure", "2e5", "--json", "--export", str(target))
    assert result.returncode == 0, result.stderr
    doc = json.loads(result.stdout)
    pitch = doc["channels"]["pitch"]
    assert pitch["states"][:2] == ["alpha", "q"]
    assert "compensator_1_1" in pitch["states"]
    assert len(pitch["poles"]) == len(pitch["states"])
    assert {"real", "imag", "label"} <= set(pitch["poles"][0])
    labels = {p["label"] for p in pitch["poles"]}
    assert {"rigid", "bending-1", "actuator"} <= labels
    assert doc["channels"]["yaw"]["mirrored_from"] == "pitch"
    assert doc["channels"]["yaw"]["states"][:2] == ["beta", "r"]
    roll = doc["channels"]["roll"]
    assert roll["states"][:2] == ["p", "gamma_1"]
    with np.load(target) as archive:
        A = archive["pitch/A"]
        assert list(archive["pitch/state_names"]) == pitch["states"]
    poles = np.array([complex(p["real"], p["imag"]) for p in pitch["poles"]])
    assert np.allclose(np.sort_complex(np.linalg.eigvals(A)), np.sort_complex(poles),
                       rtol=1e-8, atol=1e-8)  # fmt: skip


@needs_aero
def test_human_table_and_open_airframe() -> None:
    result = run(str(CASE), "--dynamic-pressure", "1e5", "--set", "control.enabled=false")
    assert result.returncode == 0, result.stderr
    assert "pitch channel" in result.stdout and "open airframe" in result.stdout
    assert "frequency (Hz)" in result.stdout and "damping ratio" in result.stdout


def test_help_names_the_options() -> None:
    result = run("--help")
    assert result.returncode == 0
    for option in ("--dynamic-pressure", "--json", "--export", "--set"):
        assert option in result.stdout

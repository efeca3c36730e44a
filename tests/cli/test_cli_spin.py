"""``[flight] roll_rate`` through the real commands: the coupled ``pitch_yaw`` channel in
``servoelastic run`` and ``servoelastic model``, zero spin unchanged, bad input exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
from typer.testing import CliRunner

from servoelastic.cli import app as cli
from servoelastic.report.results import results_schema

cli._register()
runner = CliRunner()

BASIC = Path(__file__).parents[1] / "data" / "model_basic.toml"
SMALL = [
    "--set",
    "analysis.dynamic_pressure={start=0.0, stop=2.0e5, points=41}",
    "--set",
    "analysis.bending_modes=2",
    "--quiet",
]


def _run(tmp_path: Path, name: str, *extra: str) -> dict:
    out = tmp_path / name
    result = runner.invoke(cli.app, ["run", str(BASIC), "--out", str(out), *SMALL, *extra])
    assert result.exit_code == 0, result.output
    return json.loads((out / "results.json").read_text())


def test_spinning_run_reports_pitch_yaw_and_zero_spin_is_unchanged(tmp_path: Path) -> None:
    plain = _run(tmp_path, "plain")
    zero = _run(tmp_path, "zero", "--set", "flight.roll_rate=0.0")
    spin = _run(tmp_path, "spin", "--set", "flight.roll_rate=30.0")
    assert zero["channels"] == plain["channels"]
    assert zero["spin"] is None and zero["flight"]["roll_rate"] == 0.0
    assert list(spin["channels"]) == ["pitch_yaw", "roll"]
    coupled = spin["channels"]["pitch_yaw"]
    assert coupled["states"][:2] == ["alpha", "q"] and "r" in coupled["states"]
    assert set(coupled["loop_margins"]) == {"pitch", "yaw"}
    verdict = spin["spin"]
    assert verdict["roll_rate"] == 30.0
    assert verdict["gyroscopic_ratio"] > 0.0
    assert verdict["aerodynamic_pitch_frequency"] is not None  # finned: statically stable
    assert {w["branch"] for w in verdict["whirl"]} == {"bending-1 forward", "bending-2 forward"}
    at_zero = [w for w in verdict["whirl"] if w["dynamic_pressure"] == 0.0]
    for w in at_zero:  # no aerodynamic force at qbar = 0: the onset is the mode frequency
        assert abs(w["ratio_to_mode_frequency"] - 1.0) < 1e-6
    jsonschema.validate(spin, results_schema())
    jsonschema.validate(plain, results_schema())


def test_model_command_lists_the_coupled_channel(tmp_path: Path) -> None:
    result = runner.invoke(
        cli.app, ["model", str(BASIC), "-q", "5e4", "--set", "flight.roll_rate=30", "--json"]
    )
    assert result.exit_code == 0, result.output
    channels = json.loads(result.stdout)["channels"]
    assert "pitch_yaw" in channels and "pitch" not in channels


def _fail(tmp_path: Path, text: str, *extra: str):
    case = tmp_path / "case.toml"
    case.write_text(text)
    return runner.invoke(cli.app, ["run", str(case), "--out", str(tmp_path / "o"), *extra])


def test_two_panel_fins_are_rejected_when_spinning(tmp_path: Path) -> None:
    text = BASIC.read_text().replace("panels = 4", "panels = 2")
    result = _fail(tmp_path, text, "--set", "flight.roll_rate=10")
    assert result.exit_code == 2
    assert "error: aerodynamics.fin_set[0].panels = 2:" in result.stderr
    assert "3 or more panels" in result.stderr and "Traceback" not in result.output
    assert not (tmp_path / "o").exists()


NO_ROLL_INERTIA = """
[structure]
station = [0.0, 2.0]
mass_per_length = [3.0, 3.0]
bending_stiffness = [5.0e4, 5.0e4]
bending_damping_ratio = 0.02

[flight]
mach = 2.0
speed = 600.0
roll_rate = 10.0

[aerodynamics.body]
station = [0.0, 0.5, 2.0]
radius = [0.0, 0.05, 0.05]

[analysis]
bending_modes = 1
dynamic_pressure = { stop = 1.0e5, points = 11 }
"""


def test_spin_without_roll_inertia_is_rejected(tmp_path: Path) -> None:
    result = _fail(tmp_path, NO_ROLL_INERTIA)
    assert result.exit_code == 2, result.output
    assert result.stderr.strip().startswith(
        "error: flight.roll_rate = 10.0: a spinning vehicle needs its roll inertia"
    )
    assert not (tmp_path / "o").exists()


def test_non_number_roll_rate_is_rejected(tmp_path: Path) -> None:
    result = _fail(tmp_path, BASIC.read_text(), "--set", "flight.roll_rate=fast")
    assert result.exit_code == 2
    assert "flight.roll_rate" in result.stderr and "Traceback" not in result.output

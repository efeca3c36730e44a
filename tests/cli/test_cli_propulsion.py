"""`servoelastic modes` with [propulsion]: loaded frequencies beside the unloaded ones, and
bad propulsion input (one line naming the field, exit status 2)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from servoelastic.cli import app as cli

DATA = Path(__file__).parents[1] / "data"
UNIFORM = DATA / "structure_uniform.toml"  # L = 2 m, EI = 5e4 N m^2: EI / L^2 = 12500 N
MODEL = DATA / "model_basic.toml"

cli._register()
runner = CliRunner()


def _json(case: Path, *sets: str) -> dict:
    args = [sys.executable, "-m", "servoelastic", "modes", str(case), "--json"]
    for s in sets:
        args += ["--set", s]
    done = subprocess.run(args, capture_output=True, text=True, check=True)
    return json.loads(done.stdout)


def test_uniform_beam_flutters_past_beals_thrust_in_the_modes_table() -> None:
    """Beal's follower flutter at T L^2/EI = 109.69 (1.371 MN here; 5 modes put it at
    about 109.9): 104 is stable with every mode softened, 116 has the first two modes
    coalesced with equal frequency and a growth rate."""
    below = _json(UNIFORM, "propulsion.thrust=1.30e6")["thrust"]["modes"]
    assert all(row["stable"] for row in below)
    assert all(row["loaded_frequency_hz"] < row["unloaded_frequency_hz"] for row in below[:2])
    above = _json(UNIFORM, "propulsion.thrust=1.45e6")["thrust"]["modes"]
    assert [row["stable"] for row in above[:3]] == [False, False, True]
    assert above[0]["loaded_frequency_hz"] == pytest.approx(above[1]["loaded_frequency_hz"])
    assert above[0]["loaded_growth_rate_1_s"] > 0.0


def test_human_table_lists_loaded_and_unloaded_frequencies_with_units() -> None:
    result = runner.invoke(cli.app, ["modes", str(MODEL), "--set", "propulsion.thrust=20000"])
    assert result.exit_code == 0, result.output
    for text in ("under thrust 20000 N (follower)", "unloaded (Hz)", "loaded (Hz)", "1/s"):
        assert text in result.output
    result = runner.invoke(
        cli.app, ["modes", str(MODEL), "--set", "propulsion.thrust=20000",
                  "--set", "propulsion.follower=false"],
    )  # fmt: skip
    assert "(along the body axis)" in result.output


def test_thrust_curve_is_read_at_the_given_time() -> None:
    thrust = _json(
        MODEL,
        "propulsion.curve=[[0.0, 0.0], [1.0, 30000.0], [3.0, 10000.0]]",
        "propulsion.time=2.0",
    )["thrust"]
    assert thrust["thrust_n"] == pytest.approx(20000.0)


@pytest.mark.parametrize(
    ("sets", "message"),
    [
        (["propulsion.thrust=-5.0"], "error: propulsion.thrust = -5.0: must be >= 0 (N)"),
        (
            ["propulsion.thrust=1.0", "propulsion.nozzle_station=5.5"],
            "error: propulsion.nozzle_station = 5.5: station lies off the body",
        ),
        (
            ["propulsion.thrust=0.0", 'propulsion.gimbal=[{channels=["pitch"]}]'],
            "error: propulsion.gimbal = [['pitch']]: a gimbal steers with the thrust",
        ),
        (
            ["propulsion.curve=[[0.0, 10.0], [1.0, 0.0]]"],
            "error: propulsion.time: required with a thrust curve",
        ),
        (
            ["propulsion.thrust=1.0", "propulsion.curve=[[0.0, 10.0]]"],
            "error: propulsion: give either thrust",
        ),
        (
            ["propulsion.curve=[[0.0, 10.0], [0.0, 5.0]]", "propulsion.time=0.0"],
            "error: propulsion.curve[1] = [0.0, 5.0]: times must increase (s)",
        ),
    ],
)
def test_bad_propulsion_input_is_one_line_and_exit_2(sets: list[str], message: str) -> None:
    args = ["modes", str(MODEL)]
    for s in sets:
        args += ["--set", s]
    result = runner.invoke(cli.app, args)
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(message), result.stderr
    assert "Traceback" not in result.output

"""The real ``servoelastic margins`` command: bad inputs (in process, through typer's
CliRunner on the registered app), and the bundled example's JSON and plots (a subprocess,
as a user runs it)."""

import json
import subprocess
import sys

import pytest

from servoelastic.case.load import bundled_case_path

CASE = str(bundled_case_path())


def run_in_process(*args: str):
    from typer.testing import CliRunner

    from servoelastic.cli.app import _register, app

    _register()
    return CliRunner().invoke(app, ["margins", *args])


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "servoelastic", "margins", *args],
        capture_output=True,
        text=True,
        check=False,
        timeout=300,
    )


@pytest.mark.parametrize(
    ("args", "field"),
    [
        (["-q", "-5"], "--dynamic-pressure"),
        (["-q", "5e4", "--frequency-range", "10", "1"], "--frequency-range"),
        (["-q", "5e4", "--frequency-range", "1", "1"], "--frequency-range"),
        (["-q", "5e4", "--frequency-range", "0", "100"], "--frequency-range"),
        (["-q", "5e4", "--set", "control.enabled=false"], "control"),
        (["-q", "5e4", "--plot", "{file}/dir"], "--plot"),
        (["-q", "60 furlongs"], "--dynamic-pressure"),
        (["-q", "-5kPa"], "--dynamic-pressure"),
    ],
)
def test_bad_input_exits_cleanly(args, field, tmp_path):
    """Bad input: exit status 2, the message names the option or field, no traceback,
    nothing on stdout (issue 6: a channel without a loop, an empty frequency range; a plot
    folder under a regular file; a dynamic pressure with an unknown unit or below zero)."""
    (tmp_path / "file").write_text("not a folder")
    args = [a.replace("{file}", str(tmp_path / "file")) for a in args]
    result = run_in_process(CASE, *args)
    assert result.exit_code == 2, result.stderr
    assert field in result.stderr
    assert "Traceback" not in result.stderr
    assert isinstance(result.exception, SystemExit)  # a clean exit, not an escaped error
    assert result.stdout == ""


def test_missing_case_file_exits_cleanly(tmp_path):
    """A case file that does not exist is a clean error."""
    result = run_in_process(str(tmp_path / "nope.toml"), "-q", "1e4")
    assert result.exit_code == 2 and "does not exist" in result.stderr
    assert "Traceback" not in result.stderr


def _pipeline_available() -> bool:
    import importlib.util

    names = ("servoelastic.aero.model", "servoelastic.model.build", "servoelastic.structure.modes")
    return all(importlib.util.find_spec(name) is not None for name in names)


needs_pipeline = pytest.mark.skipif(
    not _pipeline_available(), reason="model pipeline (aero.model) not importable yet"
)


@needs_pipeline
def test_bundled_example_json_and_plots(tmp_path):
    """The JSON keys issue 6 names, the Nyquist verdict equal to the eigenvalue verdict,
    and three PNGs per channel written to the --plot directory."""
    result = run(CASE, "-q", "5e4", "--json", "--plot", str(tmp_path))
    assert result.returncode == 0, result.stderr
    doc = json.loads(result.stdout)
    pitch = doc["channels"]["pitch"]
    for key in (
        "gain_margins",
        "phase_margins",
        "closed_loop_stable",
        "encirclements",
        "open_loop_rhp_poles",
    ):
        assert key in pitch
    for g in pitch["gain_margins"]:
        assert set(g) >= {"db", "frequency_hz", "branch", "direction"}
    for p in pitch["phase_margins"]:
        assert set(p) >= {"deg", "frequency_hz", "branch"}
    for channel in doc["channels"].values():
        assert channel["closed_loop_stable"] == channel["eigenvalue_closed_loop_stable"]
    pngs = sorted(p.name for p in tmp_path.glob("*.png"))
    assert "margins_pitch_bode.png" in pngs and "margins_pitch_nyquist.png" in pngs
    assert len(pngs) == 3 * len(doc["channels"])


@needs_pipeline
def test_bundled_example_human_output():
    """The human tables print with units in their headers."""
    result = run_in_process(CASE, "-q", "5e4")
    assert result.exit_code == 0, result.stderr
    assert "gain margin (dB)" in result.stdout and "phase margin (deg)" in result.stdout

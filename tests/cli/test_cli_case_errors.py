"""Every class of bad case-file input, through the real ``servoelastic modes`` command:
exit status 2, a message naming the field path and the bad value, no traceback."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from servoelastic.cli import app as cli

cli._register()
runner = CliRunner()

GOOD = """
[structure]
station = [0.0, 1.0, 2.0]
mass_per_length = [3.0, 3.0, 3.0]
bending_stiffness = [5.0e4, 5.0e4, 5.0e4]
torsional_stiffness = [2.0e4, 2.0e4, 2.0e4]
roll_inertia_per_length = [0.01, 0.01, 0.01]
bending_damping_ratio = 0.02

[[structure.point_mass]]
station = 1.5
mass = 2.0

[analysis]
bending_modes = 2
torsion_modes = 1
"""


def _modes(tmp_path: Path, text: str, *extra: str):
    case = tmp_path / "case.toml"
    case.write_text(text)
    return runner.invoke(cli.app, ["modes", str(case), *extra])


def _assert_rejected(result, *fragments: str) -> None:
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    for fragment in fragments:
        assert fragment in result.output, result.output


def test_good_case_runs(tmp_path: Path) -> None:
    assert _modes(tmp_path, GOOD).exit_code == 0


# (name, old text, new text, fragments the message must contain)
EDITS = [
    (
        "misspelt key",
        "mass_per_length =",
        "mass_per_lenght =",
        ["structure.mass_per_lenght", "unknown key"],
    ),
    (
        "unknown section key",
        "[analysis]",
        "[analysis]\nbendign_modes = 3",
        ["analysis.bendign_modes", "unknown key"],
    ),
    (
        "unknown section",
        "[analysis]",
        "[aerodynamic]\nx = 1\n[analysis]",
        ["aerodynamic", "unknown key"],
    ),
    (
        "missing key",
        "bending_stiffness = [5.0e4, 5.0e4, 5.0e4]\n",
        "",
        ["structure.bending_stiffness", "missing"],
    ),
    (
        "unequal tables",
        "mass_per_length = [3.0, 3.0, 3.0]",
        "mass_per_length = [3.0, 3.0]",
        ["structure.mass_per_length has 2", "structure.station has 3"],
    ),
    (
        "non-increasing stations",
        "station = [0.0, 1.0, 2.0]",
        "station = [0.0, 1.0, 1.0]",
        ["structure.station[2] = 1.0"],
    ),
    (
        "zero mass",
        "mass_per_length = [3.0, 3.0, 3.0]",
        "mass_per_length = [3.0, 0.0, 3.0]",
        ["structure.mass_per_length[1] = 0.0", "greater than or equal to 0.000001"],
    ),
    (
        "negative stiffness",
        "bending_stiffness = [5.0e4, 5.0e4, 5.0e4]",
        "bending_stiffness = [5.0e4, -5.0e4, 5.0e4]",
        ["structure.bending_stiffness[1] = -50000.0"],
    ),
    (
        "zero torsional stiffness",
        "torsional_stiffness = [2.0e4, 2.0e4, 2.0e4]",
        "torsional_stiffness = [0.0, 2.0e4, 2.0e4]",
        ["structure.torsional_stiffness[0] = 0.0"],
    ),
    ("negative point mass", "mass = 2.0", "mass = -2.0", ["structure.point_mass[0].mass = -2.0"]),
    (
        "nan",
        "bending_stiffness = [5.0e4, 5.0e4, 5.0e4]",
        "bending_stiffness = [5.0e4, nan, 5.0e4]",
        ["structure.bending_stiffness[1] = nan", "finite"],
    ),
    (
        "inf",
        "mass_per_length = [3.0, 3.0, 3.0]",
        "mass_per_length = [inf, 3.0, 3.0]",
        ["structure.mass_per_length[0] = inf", "finite"],
    ),
    (
        "string for number",
        "mass = 2.0",
        'mass = "2.0"',
        ["structure.point_mass[0].mass = '2.0'", "valid number"],
    ),
    (
        "string for count",
        "bending_modes = 2",
        'bending_modes = "2"',
        ["analysis.bending_modes = '2'"],
    ),
    (
        "point mass off the body",
        "station = 1.5",
        "station = 2.5",
        ["structure.point_mass[0].station = 2.5", "off the body"],
    ),
    (
        "damping ratio 1",
        "bending_damping_ratio = 0.02",
        "bending_damping_ratio = 1.0",
        ["structure.bending_damping_ratio = 1.0", "less than 1"],
    ),
    (
        "negative damping ratio",
        "bending_damping_ratio = 0.02",
        "torsion_damping_ratio = -0.1",
        ["structure.torsion_damping_ratio = -0.1"],
    ),
    (
        "negative mode count",
        "bending_modes = 2",
        "bending_modes = -1",
        ["analysis.bending_modes = -1"],
    ),
    (
        "fractional mode count",
        "torsion_modes = 1",
        "torsion_modes = 1.5",
        ["analysis.torsion_modes = 1.5"],
    ),
    (
        "too fine a mesh",
        "bending_damping_ratio = 0.02",
        "elements = 100000",
        ["structure.elements = 100000"],
    ),
    ("one station", "station = [0.0, 1.0, 2.0]", "station = [0.0]", ["structure.station"]),
]


@pytest.mark.parametrize(("name", "old", "new", "fragments"), EDITS, ids=[e[0] for e in EDITS])
def test_bad_value_named(
    tmp_path: Path, name: str, old: str, new: str, fragments: list[str]
) -> None:
    assert old in GOOD
    _assert_rejected(_modes(tmp_path, GOOD.replace(old, new)), *fragments)


def test_more_modes_than_the_mesh_holds(tmp_path: Path) -> None:
    text = GOOD.replace("bending_modes = 2", "bending_modes = 9").replace(
        "bending_damping_ratio = 0.02", "elements = 4"
    )
    _assert_rejected(_modes(tmp_path, text), "analysis.bending_modes = 9", "structure.elements = 4")


def test_missing_structure_section(tmp_path: Path) -> None:
    _assert_rejected(_modes(tmp_path, "[analysis]\nbending_modes = 2\n"), "structure", "missing")


def test_torsion_modes_without_torsion_data(tmp_path: Path) -> None:
    text = GOOD.replace("torsional_stiffness = [2.0e4, 2.0e4, 2.0e4]\n", "").replace(
        "roll_inertia_per_length = [0.01, 0.01, 0.01]\n", ""
    )
    _assert_rejected(_modes(tmp_path, text), "analysis.torsion_modes = 1", "torsional_stiffness")


def test_half_the_torsion_data(tmp_path: Path) -> None:
    text = GOOD.replace("roll_inertia_per_length = [0.01, 0.01, 0.01]\n", "")
    _assert_rejected(_modes(tmp_path, text), "roll_inertia_per_length")


def test_bad_override_value_named(tmp_path: Path) -> None:
    _assert_rejected(
        _modes(tmp_path, GOOD, "--set", "structure.bending_damping_ratio=2"),
        "structure.bending_damping_ratio = 2",
    )


def test_not_toml(tmp_path: Path) -> None:
    _assert_rejected(_modes(tmp_path, "[structure\nstation = "), "not valid TOML")


def test_binary_file(tmp_path: Path) -> None:
    case = tmp_path / "case.toml"
    case.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe")
    _assert_rejected(runner.invoke(cli.app, ["modes", str(case)]), "case.toml")


def test_missing_file_real_process(tmp_path: Path) -> None:
    """The installed entry point, as a user runs it: clean message on stderr, status 2."""
    missing = tmp_path / "nope.toml"
    proc = subprocess.run(
        [sys.executable, "-m", "servoelastic", "modes", str(missing)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert "does not exist" in proc.stderr and "nope.toml" in proc.stderr
    assert "Traceback" not in proc.stderr + proc.stdout
    assert proc.stdout == ""

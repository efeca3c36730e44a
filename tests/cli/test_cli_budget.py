"""Bounded work through the real commands: a request above a limit stops before any
computation with one field-named line saying what to reduce (issue 17)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from typer.testing import CliRunner

from servoelastic.cli import app as cli

cli._register()


def _invoke(*args: str) -> Any:
    return CliRunner().invoke(cli.app, list(args))


def _one_error_line(result: Any) -> str:
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, result.stderr
    return lines[0]


def test_too_many_sweep_points_name_the_field_and_what_to_reduce(tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = _invoke(
        "run", "--quiet", "--out", str(out), "--set", "analysis.dynamic_pressure.points=100000"
    )
    assert _one_error_line(result) == (
        "error: analysis.dynamic_pressure.points = 100000: more than 20001 sweep points; "
        "reduce analysis.dynamic_pressure.points"
    )
    assert not out.exists()


def test_too_many_modes_are_refused_by_every_command() -> None:
    overrides = ("--set", "structure.elements=100", "--set", "analysis.bending_modes=150")
    for command in (["modes", "--json"], ["model", "--json", "--dynamic-pressure", "6e4"]):
        line = _one_error_line(_invoke(*command, *overrides))
        assert line == (
            "error: analysis.bending_modes = 150: more than 100 bending modes; "
            "reduce analysis.bending_modes"
        )


def test_a_request_above_the_combined_limit_names_its_biggest_parts(tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = _invoke(
        "run",
        "--quiet",
        "--out",
        str(out),
        "--set",
        "structure.elements=60",
        "--set",
        "analysis.bending_modes=100",
    )
    line = _one_error_line(result)
    assert line.startswith("error: analysis: the run would take about ")
    assert "the biggest parts: " in line and "pitch mode convergence" in line
    assert not out.exists()

"""``servoelastic run ...`` imports only the ``run`` command's module; ``--help`` and an
unknown command still see every command, in the same order (``cli.app.COMMANDS``)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

SRC = str(Path(__file__).resolve().parents[2] / "src")

PROBE = """
import sys
sys.argv = ["servoelastic", *sys.argv[1:]]
from servoelastic.cli import app
try:
    app.run_app()
except SystemExit:
    pass
loaded = sorted(n for n in sys.modules if n.startswith("servoelastic.cli."))
print("COMMANDS", [info.name for info in app.app.registered_commands])
print("LOADED", loaded)
"""


def probe(*args: str) -> tuple[list[str], list[str]]:
    env = dict(os.environ, PYTHONPATH=SRC + os.pathsep + os.environ.get("PYTHONPATH", ""))
    out = subprocess.run(
        [sys.executable, "-c", PROBE, *args], capture_output=True, text=True, env=env, check=True
    ).stdout
    lines = {
        line.split(" ", 1)[0]: eval(line.split(" ", 1)[1])
        for line in out.splitlines()
        if line.startswith(("COMMANDS", "LOADED"))
    }
    return lines["COMMANDS"], lines["LOADED"]


def test_run_registers_and_imports_only_run() -> None:
    commands, loaded = probe("run", "--help")
    assert commands == ["run"]
    assert "servoelastic.cli.run" in loaded
    assert not {"servoelastic.cli.aero", "servoelastic.cli.study", "servoelastic.cli.fins"} & set(
        loaded
    )


def test_help_and_unknown_commands_see_every_command_in_order() -> None:
    from servoelastic.cli.app import COMMANDS

    for args in (("--help",), ("no-such-command",), ()):
        commands, _ = probe(*args)
        assert commands == list(COMMANDS), args


def test_a_later_full_registration_adds_the_rest_in_order(monkeypatch: pytest.MonkeyPatch) -> None:
    from servoelastic.cli import app

    monkeypatch.setattr(app.app, "registered_commands", [])  # a fresh command table
    app._register("fins")
    assert [info.name for info in app.app.registered_commands] == ["fins"]
    app._register()
    assert [info.name for info in app.app.registered_commands] == list(app.COMMANDS)

"""``servoelastic.run`` against ``servoelastic run``: the same results.json, the verdict,
and the aerodynamic-validity warnings (recorded, printed once as ``warning:``)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import jsonschema
import pytest

import servoelastic
from servoelastic.case.overrides import override_strings
from servoelastic.report.results import results_schema

#: Mach 6 is beyond supersonic linear theory's range: the run has a validity warning.
#: Fewer gains and points than the example: these tests check the plumbing.
OVERRIDES: dict[str, Any] = {
    "flight.mach": 6.0,
    "analysis.dynamic_pressure.points": 61,
    "analysis.bending_modes": 2,
    "analysis.torsion_modes": 1,
    "analysis.gain_sweep": {"channel": "pitch", "values": [0.025]},
}


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict[str, Any], str]:
    out = tmp_path_factory.mktemp("run") / "out"
    # the same strings load_case records (the values written in TOML)
    sets = [a for text in override_strings(OVERRIDES) for a in ("--set", text)]
    done = subprocess.run(
        [sys.executable, "-m", "servoelastic", "run", "--quiet", "--out", str(out), *sets],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    return json.loads((out / "results.json").read_text(encoding="utf-8")), done.stderr


@pytest.fixture(scope="module")
def api_result() -> servoelastic.Result:
    return servoelastic.run(servoelastic.load_case(overrides=OVERRIDES))


def test_to_dict_is_results_json(cli_run, api_result) -> None:
    """Equal after a JSON round trip, key for key, except ``files`` (nothing written)."""
    written, _ = cli_run
    data = json.loads(json.dumps(api_result.to_dict()))
    assert data["files"] == [] and written["files"]
    assert {**data, "files": written["files"]} == written
    jsonschema.validate(data, results_schema())


def test_write_returns_what_it_wrote(api_result, tmp_path: Path) -> None:
    """``servoelastic.write`` writes the run directory; its dict is results.json exactly."""
    data = servoelastic.write(api_result, tmp_path / "out")
    assert json.loads((tmp_path / "out" / "results.json").read_text()) == data
    assert "report.html" in data["files"]


def test_validity_warning_in_notes_verdict_and_stderr_once(cli_run, api_result) -> None:
    """The Mach 6 warning is data: in ``notes``, ``verdict.warnings``, the report's verdict
    section, and printed by the CLI once as ``warning: ...`` (not Python's format)."""
    written, stderr = cli_run
    (message,) = api_result.warnings
    assert "Mach 6 is above the range of supersonic linear theory" in message
    assert f"aerodynamic validity: {message}" in written["notes"]
    # the nominal condition's warning first, then the envelope's own (the bundled case has
    # an envelope up to Mach 6), each named by its Mach number
    nominal, *envelope = written["verdict"]["warnings"]
    assert nominal == message
    assert envelope and all(w.startswith("envelope at Mach ") for w in envelope)
    lines = [line for line in stderr.splitlines() if "supersonic linear theory" in line]
    assert len(lines) == 1 and lines[0].startswith("warning: Mach 6")
    assert "AeroRangeWarning" not in stderr and "Traceback" not in stderr


def test_channel_accessors(api_result) -> None:
    """Per channel the instabilities, sweep and margins are the objects results.json was
    made from; ``lowest_flutter`` is the lowest flutter onset among the instabilities."""
    data = api_result.to_dict()
    for name, channel in api_result.channels.items():
        entry = data["channels"][name]
        assert [i.to_dict() for i in channel.instabilities] == entry["instabilities"]
        assert channel.sweep.roots.shape[0] == len(api_result.dynamic_pressure)
        assert (channel.margins is None) == (entry["margins"] is None)
        onsets = [i for i in channel.instabilities if i.kind == "flutter" and i.onset]
        if onsets:
            lowest = min(onsets, key=lambda i: i.dynamic_pressure)
            assert channel.lowest_flutter == lowest
            assert entry["flutter_dynamic_pressure"] == lowest.dynamic_pressure
        else:
            assert channel.lowest_flutter is None


def test_no_path_no_loop_case_error() -> None:
    """``run`` of something that is not a case: CaseError naming what it got."""
    with pytest.raises(servoelastic.CaseError, match="expected a Case"):
        servoelastic.run("example.toml")  # type: ignore[arg-type]

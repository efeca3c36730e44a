"""``servoelastic fins``: tables, JSON, warnings and plots through the real command.

The case file's ``plate`` input belongs to another branch of the issue; until it is merged
the tests give the bundled example's tail fin set a plate in memory (``load_vehicle``
patched), everything else (modes, aerodynamics, sweep, TN 4197, output) is the real command.
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest
from typer.testing import CliRunner

from servoelastic.cli import app as cli
from servoelastic.cli import fins as fins_cli
from servoelastic.vehicle.fins import FinPlate

cli._register()
runner = CliRunner()

G10 = FinPlate.isotropic(0.0032, 18.6e9, 0.12, 1850.0, damping_ratio=0.02, modes=8, coupled=False)
KEYS = {
    "name",
    "modes",
    "flutter_dynamic_pressure",
    "flutter_frequency",
    "divergence_dynamic_pressure",
    "tn4197",
    "method",
    "rfa_fit_error",
}


@pytest.fixture
def flexible(monkeypatch: pytest.MonkeyPatch):
    """The bundled example with a G10 plate on its tail fins; ``flight`` overrides."""
    real = fins_cli.load_vehicle
    flight: dict[str, float | None] = {}

    def load(case, overrides=()):
        vehicle = real(case, overrides)
        aero = vehicle.aerodynamics
        sets = tuple(replace(fs, plate=G10) for fs in aero.fin_sets)
        out = replace(vehicle, aerodynamics=replace(aero, fin_sets=sets))
        if flight.pop("no_sweep", None):
            out = replace(out, analysis=replace(out.analysis, dynamic_pressure=None))
        if flight:
            out = replace(out, flight=replace(out.flight, **flight))
        return out

    monkeypatch.setattr(fins_cli, "load_vehicle", load)
    return flight


def test_json_has_exactly_the_documented_keys(flexible) -> None:
    result = runner.invoke(cli.app, ["fins", "--json"])
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    assert set(doc) == {"mach", "speed", "fin_sets"}
    assert doc["mach"] == 4.7 and doc["speed"] == 1400.0
    (tail,) = doc["fin_sets"]
    assert set(tail) == KEYS
    assert tail["name"] == "tail"
    assert len(tail["modes"]) == 8
    assert tail["modes"][0]["kind"] == "bending-1"
    # regression (docs/fins.md): 15.198 Hz first bending; flutter at Mach 4.7, 1400 m/s
    assert tail["modes"][0]["frequency"] == pytest.approx(15.198, rel=1e-4)
    assert tail["flutter_dynamic_pressure"] == pytest.approx(142620.2, rel=1e-6)
    assert 30.0 < tail["flutter_frequency"] < 52.0  # between bending-1 and torsion-1
    assert tail["divergence_dynamic_pressure"] is None
    assert tail["method"] == "quasi-steady" and tail["rfa_fit_error"] is None
    assert set(tail["tn4197"]) == {"flutter_mach", "flutter_speed", "altitude"}
    assert tail["tn4197"]["altitude"] == 0.0  # the example flies at fixed speed: sea level


def test_tables_name_the_mode_and_label_tn4197(flexible) -> None:
    result = runner.invoke(cli.app, ["fins"])
    assert result.exit_code == 0, result.output
    for text in ("bending-1", "torsion-1", "kPa", "Hz", "tail-bending-1", "m/s", "empirical"):
        assert text in result.stdout


def test_subsonic_and_transonic_onsets_are_reported_and_flagged(flexible) -> None:
    flexible.update(mach=0.5, speed=170.0)
    result = runner.invoke(cli.app, ["fins", "--json"])
    assert result.exit_code == 0, result.output
    (tail,) = json.loads(result.stdout)["fin_sets"]
    assert tail["method"] == "doublet-lattice"
    assert tail["flutter_dynamic_pressure"] is not None and 0.0 < tail["rfa_fit_error"] < 1.0
    flexible.update(mach=1.0, speed=340.0)
    result = runner.invoke(cli.app, ["fins"])
    assert result.exit_code == 0, result.output
    assert "transonic" in result.stderr and "interpolated" in result.stderr
    assert "interpolated between Mach 0.8" in result.stdout


def test_plot_writes_one_figure_per_fin_set(flexible, tmp_path: Path) -> None:
    out = tmp_path / "figs"
    result = runner.invoke(cli.app, ["fins", "--plot", str(out)])
    assert result.exit_code == 0, result.output
    assert (out / "fin-tail.png").stat().st_size > 10_000


def test_rigid_fins_and_bad_options_exit_2() -> None:
    result = runner.invoke(cli.app, ["fins"])
    assert result.exit_code == 2
    assert "no fin set has a plate" in result.stderr
    result = runner.invoke(cli.app, ["fins", "--theory", "strip"])
    assert result.exit_code == 2 and "--theory" in result.stderr


def test_missing_sweep_range_is_a_clean_error(flexible) -> None:
    flexible["no_sweep"] = True
    result = runner.invoke(cli.app, ["fins", "--json"])
    assert result.exit_code == 2
    assert result.stdout == ""
    assert "analysis.dynamic_pressure: required key is missing" in result.stderr


def test_end_to_end_on_a_case_file_with_a_plate(tmp_path: Path) -> None:
    # the bundled example with plate = {...} (the case input of docs/fins.md) on its tail fins
    example = Path(fins_cli.__file__).parents[1] / "cases" / "example.toml"
    text = example.read_text(encoding="utf-8").replace(
        'control = ["pitch", "yaw", "roll"]\n',
        'control = ["pitch", "yaw", "roll"]\n'
        'plate = { thickness = 0.0032, material = "G10", damping_ratio = 0.02, modes = 8 }\n',
        1,
    )
    case = tmp_path / "fins.toml"
    case.write_text(text, encoding="utf-8")
    result = runner.invoke(cli.app, ["fins", str(case), "--json"])
    assert result.exit_code == 0, result.output
    (tail,) = json.loads(result.stdout)["fin_sets"]
    # regression: `servoelastic fins` on this case (docs/fins.md quotes it)
    assert tail["flutter_dynamic_pressure"] == pytest.approx(105.142e3, rel=1e-5)
    assert tail["flutter_frequency"] == pytest.approx(34.7003, rel=1e-5)
    assert [m["kind"] for m in tail["modes"][:3]] == ["bending-1", "torsion-1", "bending-2"]

"""Each loop's margins of a spinning vehicle (docs/spin.md, "What you get"): with the same
loop in both planes, breaking the yaw loop with the pitch loop closed is the mirror image of
breaking the pitch loop with the yaw loop closed (the states ``(x_p, x_y) -> (x_y, -x_p)``,
a signed permutation under which the axisymmetric ``pitch_yaw`` channel is unchanged), so
``run`` gives the yaw loop the pitch loop's study instead of computing it.

Checked here against the two studies computed (the bundled example at 20 rad/s, the run's
margin grid and naming grid): every number within 1e-6 relative (measured: 1.0e-7, a
resonance's peak magnitude read off the frequency grid) and every row name equal.

Neither study has a gain-margin row below 1e-3 rad/s. Before the frequency range left out
the poles in the zero band (``margins.frequency_response.pole_frequencies``), the spinning
channel's structural zero roots, at 1e-14 1/s, stretched it down to 1e-8 rad/s, where
``|L|`` is round-off: one to five rows at 52 to 61 dB and 1e-9 to 1e-7 rad/s that
round-off put in one study and not the other.
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from servoelastic.aero.model import aerodynamics
from servoelastic.analysis.channel import NAMING_POINTS, margin_dynamic_pressures
from servoelastic.analysis.models import build_channel_models
from servoelastic.case import load_case
from servoelastic.job.pipeline import run_pipeline
from servoelastic.margins.study import margin_study
from servoelastic.model.pitch_yaw import build_pitch_yaw_model
from servoelastic.stability.sweep import thinned_grid
from servoelastic.structure.modes import free_free_modes

DC = 1e-3  # rad/s


def _same(a: object, b: object, path: str = "") -> None:
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), path
        for key in a:
            _same(a[key], b[key], f"{path}/{key}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (u, v) in enumerate(zip(a, b, strict=True)):
            _same(u, v, f"{path}[{i}]")
    elif isinstance(a, float) and isinstance(b, float):
        assert a == pytest.approx(b, rel=1e-6, abs=1e-9, nan_ok=True), path
    else:
        assert a == b, path


def test_the_yaw_loops_study_is_the_pitch_loops() -> None:
    vehicle = load_case(None, ["flight.roll_rate=20"])
    modes = free_free_modes(
        vehicle.structure, vehicle.analysis.bending_modes, vehicle.analysis.torsion_modes
    )
    assert vehicle.aerodynamics is not None and vehicle.flight is not None
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    loops = {k: v for k, v in vehicle.control.items() if k in ("pitch", "yaw")}
    grid = vehicle.analysis.dynamic_pressure.values()
    studies = {}
    for broken in ("pitch", "yaw"):
        model = build_pitch_yaw_model(modes, aero, vehicle.flight, loops, broken=broken)
        studies[broken] = margin_study(
            model,
            margin_dynamic_pressures(grid),
            vehicle.requirements,
            naming_grid=thinned_grid(grid, NAMING_POINTS),
        ).to_dict()
    _same(studies["pitch"], studies["yaw"])
    for study in studies.values():
        rows = [g for point in study["points"] for g in point["gain_margins"]]
        assert rows and min(g["frequency_rad_s"] for g in rows) > DC
    assert build_channel_models(vehicle, "test")["pitch_yaw"].channel == "pitch_yaw"


def test_the_run_gives_both_loops_one_study_and_a_different_loop_its_own() -> None:
    vehicle = load_case(None, ["flight.roll_rate=20", "analysis.bending_modes=2"])
    run = run_pipeline(vehicle)
    loops = run.channels["pitch_yaw"].loop_margins
    assert loops is not None and loops["yaw"] is loops["pitch"]
    control = dict(vehicle.control)
    control["yaw"] = replace(control["yaw"], gain=1.2 * control["yaw"].gain)
    loops = run_pipeline(replace(vehicle, control=control)).channels["pitch_yaw"].loop_margins
    assert loops is not None and loops["yaw"] is not loops["pitch"]
    assert loops["yaw"].to_dict() != loops["pitch"].to_dict()

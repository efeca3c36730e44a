"""A spinning vehicle's second loop (``loop_margins``) is named along the sweep grid.

The coupled ``pitch_yaw`` channel's margins are studied once per loop, each broken with the
other closed (docs/spin.md). The broken loop's study names its rows along the sweep grid
with the nominal eigenpairs solved once (``margins.nominal_naming``); the other loop's study
now does the same (before, each of its rows swept a 201-point path from 0 Pa of its own:
docs/performance.md, "A spinning case"). The grid here starts at 10 kPa, so a path from 0 Pa
is not the sweep's path: the rows must carry the names a study on the sweep grid gives.
The yaw loop's gain is 1.2 times the pitch loop's here: with the same loop in both planes
the second study is the first one's mirror image and is not computed
(tests/validation/test_spin_loop_mirror.py).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from servoelastic.margins import study as study_module

SMALL = (
    "flight.roll_rate=20",
    "analysis.bending_modes=2",
    "analysis.dynamic_pressure={start=1.0e4, stop=2.0e5, points=41}",
)


def test_both_loops_are_named_on_the_sweep_grid(monkeypatch) -> None:
    from servoelastic.aero.model import aerodynamics
    from servoelastic.analysis.channel import NAMING_POINTS, margin_dynamic_pressures, run_channel
    from servoelastic.case.load import load_case
    from servoelastic.model.build import channel_models
    from servoelastic.model.pitch_yaw import build_pitch_yaw_model
    from servoelastic.stability.sweep import thinned_grid
    from servoelastic.structure.modes import free_free_modes

    vehicle = load_case(None, SMALL)
    control = dict(vehicle.control)
    control["yaw"] = replace(control["yaw"], gain=1.2 * control["yaw"].gain)
    vehicle = replace(vehicle, control=control)
    assert vehicle.flight is not None and vehicle.aerodynamics is not None
    grid = vehicle.analysis.dynamic_pressure.values()
    modes = free_free_modes(vehicle.structure, 2, vehicle.analysis.torsion_modes)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    model = channel_models(vehicle, modes, aero)["pitch_yaw"]

    grids: list[object] = []
    real = study_module.margin_study

    def spy(*args, **kwargs):
        grids.append(kwargs.get("naming_grid"))
        return real(*args, **kwargs)

    monkeypatch.setattr(study_module, "margin_study", spy)
    run = run_channel(vehicle, modes, aero, model, grid, gains=None, progress=None)
    monkeypatch.undo()

    naming = thinned_grid(grid, NAMING_POINTS)
    assert len(grids) == 2  # the broken loop's study and the other loop's
    for used in grids:
        assert used is not None
        np.testing.assert_array_equal(used, naming)
    assert run.loop_margins is not None and set(run.loop_margins) == {"pitch", "yaw"}
    broken = model.state_names[-1].split("_", 1)[0]
    other = next(k for k in run.loop_margins if k != broken)
    loops = {k: v for k, v in vehicle.control.items() if k in ("pitch", "yaw")}
    rebuilt = build_pitch_yaw_model(modes, aero, vehicle.flight, loops, broken=other)
    expected = real(
        rebuilt, margin_dynamic_pressures(grid), vehicle.requirements, naming_grid=naming
    )
    got = run.loop_margins[other]
    names = [
        [row.branch for row in (*a.margins.gain_margins, *a.margins.phase_margins)]
        for a in got.analyses
    ]
    assert names == [
        [row.branch for row in (*a.margins.gain_margins, *a.margins.phase_margins)]
        for a in expected.analyses
    ]
    assert sum(len(n) for n in names) > 0

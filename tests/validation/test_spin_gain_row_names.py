"""The spinning example's gain rows carry their definition's branch names.

Independent computation: each gain row's definition (docs/margins.md), the eigenvalue sweep
of the loop closed at ``gain * 10^(GM/20)`` along the run's naming grid up to the row's
``qbar``, the branch nearest ``j omega_c`` there (``crossing_roots.gain_row_branch``). The
study names most of these rows by a gain continuation instead, a whirl named by its sense
(``bending-1 forward``) included (``crossing_roots._sense_named``). Names are strings:
equal, on the bundled example with a roll rate of 20 rad/s (the case of
``servoelastic run --set flight.roll_rate=20``), the coupled channel's broken loop at every
second margin point of the run.
"""

from __future__ import annotations

from servoelastic.margins import crossing_roots as cr


def test_gain_rows_of_the_spinning_example_have_their_definitions_names() -> None:
    from servoelastic.aero.model import aerodynamics
    from servoelastic.analysis.channel import NAMING_POINTS, margin_dynamic_pressures
    from servoelastic.case.load import load_case
    from servoelastic.margins.study import margin_study
    from servoelastic.model.build import channel_models
    from servoelastic.stability.sweep import thinned_grid
    from servoelastic.structure.modes import free_free_modes

    vehicle = load_case(None, ["flight.roll_rate=20"])
    grid = vehicle.analysis.dynamic_pressure.values()
    modes = free_free_modes(
        vehicle.structure, vehicle.analysis.bending_modes, vehicle.analysis.torsion_modes
    )
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    model = channel_models(vehicle, modes, aero)["pitch_yaw"]
    naming = thinned_grid(grid, NAMING_POINTS)
    study = margin_study(model, margin_dynamic_pressures(grid)[1::2], naming_grid=naming)
    rows = by_sense = 0
    for analysis in study.analyses:
        path, _ = cr.naming_path(naming, analysis.dynamic_pressure)
        for g in analysis.margins.gain_margins:
            expected = cr.gain_row_branch(model, analysis.dynamic_pressure, g.db, g.frequency, path)
            assert g.branch == expected, (analysis.dynamic_pressure, g.db, g.frequency)
            rows += 1
            by_sense += cr._sense_named(g.branch)
    assert rows >= 25 and by_sense >= 20, (rows, by_sense)

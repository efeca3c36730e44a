"""A margin study does not compute the local label of rows it names itself.

``analyse_loop`` names every gain and phase row by the root it puts on the axis
(``crossing_roots.name_crossings``), which replaces each row's ``branch``; the local reading
``loop_margins`` gave it (a participation analysis of the changed closed loop per row) was
thrown away, so the study asks for the rows unlabelled (``loop_margins(label=False)``).
Independent computation: the rows labelled locally, then named (the path before); the
margins must be equal field for field, on a plain and a spinning channel.
"""

from __future__ import annotations

import pytest

from servoelastic.margins.crossing_roots import name_crossings
from servoelastic.margins.frequency_response import open_loop
from servoelastic.margins.margins import loop_margins
from servoelastic.margins.study import analyse_loop

SMALL = ["analysis.bending_modes=2", "analysis.dynamic_pressure={start=0.0, stop=3.0e5, points=61}"]


def _channel(sets: list[str], name: str):
    from servoelastic.aero.model import aerodynamics
    from servoelastic.case.load import load_case
    from servoelastic.model.build import channel_models
    from servoelastic.structure.modes import free_free_modes

    vehicle = load_case(None, [*SMALL, *sets])
    modes = free_free_modes(vehicle.structure, 2, vehicle.analysis.torsion_modes)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    return vehicle, channel_models(vehicle, modes, aero)[name]


@pytest.mark.parametrize(
    ("sets", "name"), [([], "pitch"), ([], "roll"), (["flight.roll_rate=20"], "pitch_yaw")]
)
def test_a_study_names_the_rows_as_if_labelled_first(sets, name) -> None:
    vehicle, model = _channel(sets, name)
    grid = vehicle.analysis.dynamic_pressure.values()
    rows = 0
    for q in grid[6::9]:
        got = analyse_loop(model, q, naming_grid=grid).margins
        loop = open_loop(model, q)
        labelled = loop_margins(loop)
        assert all(r.branch for r in (*labelled.gain_margins, *labelled.phase_margins))
        expected = name_crossings(model, loop, labelled, grid)
        assert got.gain_margins == expected.gain_margins
        assert got.phase_margins == expected.phase_margins
        assert got.to_dict() == expected.to_dict()
        rows += len(got.gain_margins) + len(got.phase_margins)
    assert rows >= 5


def test_unlabelled_rows_differ_only_in_the_label() -> None:
    _, model = _channel([], "pitch")
    loop = open_loop(model, 1.2e5)
    plain, bare = loop_margins(loop), loop_margins(loop, label=False)
    assert [r.branch for r in (*bare.gain_margins, *bare.phase_margins)] == [""] * (
        len(plain.gain_margins) + len(plain.phase_margins)
    )
    assert [(r.db, r.frequency, r.dominant_branch) for r in bare.gain_margins] == [
        (r.db, r.frequency, r.dominant_branch) for r in plain.gain_margins
    ]
    assert [(r.deg, r.frequency) for r in bare.phase_margins] == [
        (r.deg, r.frequency) for r in plain.phase_margins
    ]

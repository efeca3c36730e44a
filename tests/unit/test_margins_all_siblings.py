"""Which gain rows of a spinning channel take their definition's sweep.

A gain row is named from the root its continuation starts from, unless that name has a
sibling branch told apart by the order of the roots at the path's first point
(``actuator`` and ``actuator #2``, ``nutation`` and ``precession``), when it takes its
definition's sweep (``crossing_roots.gain_row_branch``). A whirl named by its sense
(``bending-1 forward``, ``bending-1 backward``) keeps the continuation's name. A loop whose
every name is a numbered sibling skips the continuation (it could not change a name).
Independent computation: the same studies with every sibling row by its definition's sweep;
the names are strings: equal.
"""

from __future__ import annotations

import pytest

from servoelastic.margins import crossing_roots
from servoelastic.margins.study import margin_study
from servoelastic.stability.sweep import sweep_roots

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


def _names(study) -> list[list[str]]:
    return [[g.branch for g in a.margins.gain_margins] for a in study.analyses]


def test_only_numbered_siblings_take_the_definition() -> None:
    """A plain channel has names without siblings; a spinning channel's whirls are named by
    their sense (``bending-1 forward``), which the continuation keeps, so not every name of
    it is path-named; a loop whose names are all numbered siblings is."""
    vehicle, plain = _channel([], "pitch")
    grid = vehicle.analysis.dynamic_pressure.values()
    assert not crossing_roots._all_siblings(sweep_roots(plain, grid).branch_labels)
    vehicle, coupled = _channel(["flight.roll_rate=20"], "pitch_yaw")
    labels = sweep_roots(coupled, grid).branch_labels
    assert any(crossing_roots._sense_named(label) for label in labels)
    assert not crossing_roots._all_siblings(labels)
    numbered = ("bending-1", "bending-1 (conj)", "bending-1 #2", "bending-1 #2 (conj)")
    assert crossing_roots._all_siblings(numbered)
    assert not crossing_roots._path_named(labels, "bending-1 forward")
    assert not crossing_roots._path_named(labels, "bending-1 backward")  # either sense
    assert crossing_roots._sense_named("bending-2 backward")
    assert not crossing_roots._sense_named("precession")
    assert crossing_roots._path_named(labels, "nutation")


def test_the_names_are_those_of_the_continuation_path(monkeypatch: pytest.MonkeyPatch) -> None:
    vehicle, coupled = _channel(["flight.roll_rate=20"], "pitch_yaw")
    grid = vehicle.analysis.dynamic_pressure.values()
    qs = grid[10::10]
    computed = margin_study(coupled, qs, naming_grid=grid)
    # every row by its definition's sweep: the continuation not computed
    monkeypatch.setattr(crossing_roots, "_all_siblings", lambda labels: True)
    skipped = margin_study(coupled, qs, naming_grid=grid)
    assert _names(skipped) == _names(computed)
    assert sum(len(n) for n in _names(skipped)) > 0


def test_whirl_rows_named_by_sense_equal_their_definition(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The shortcut: a gain row whose continuation starts from a whirl named by its sense
    takes that name, without its definition's sweep. Independent computation: every sibling
    row by its definition's sweep (``crossing_roots.gain_row_branch``, the rule before).
    Names are strings: equal. Rows named by sense must occur, or the test checks nothing."""
    vehicle, coupled = _channel(["flight.roll_rate=20"], "pitch_yaw")
    grid = vehicle.analysis.dynamic_pressure.values()
    qs = grid[5::5]
    fast = margin_study(coupled, qs, naming_grid=grid)
    monkeypatch.setattr(crossing_roots, "_path_named", crossing_roots._siblings)
    slow = margin_study(coupled, qs, naming_grid=grid)
    assert _names(fast) == _names(slow)
    by_sense = [n for names in _names(fast) for n in names if crossing_roots._sense_named(n)]
    assert len(by_sense) >= 5, by_sense

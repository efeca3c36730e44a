"""The gain study's early stop (:mod:`servoelastic.stability.prefix_onsets`) against the
whole-grid study it shortens.

Reference: the same study with the stop refused (``settled`` always false: every block of
the grid solved, tracked and searched, as before the stop existed). The two must agree to
the bit, point by point (regression against that path: the stop's argument is that nothing
beyond the prefix can be lower, not an approximation).
"""

from __future__ import annotations

import numpy as np
import pytest

import servoelastic.stability.prefix_onsets as prefix
from servoelastic.aero.model import aerodynamics
from servoelastic.api import load_case
from servoelastic.model.pitch_yaw import build_pitch_yaw_model
from servoelastic.stability.crossings import Crossing
from servoelastic.stability.gain_study import gain_study
from servoelastic.structure.modes import free_free_modes
from servoelastic.vehicle import Flight


@pytest.fixture(scope="module")
def example():
    vehicle = load_case().vehicle
    modes = free_free_modes(vehicle.structure, 3, 0)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    return vehicle, modes, aero


def _model(example, roll_rate):
    vehicle, modes, aero = example
    flight = Flight(vehicle.flight.mach, vehicle.flight.speed, roll_rate)
    return build_pitch_yaw_model(modes, aero, flight, dict(vehicle.control))


@pytest.mark.parametrize(
    ("roll_rate", "gains"),
    [
        (20.0, np.linspace(0.01, 0.06, 11)),
        (-5.0, np.linspace(0.005, 0.3, 12)),
        (60.0, np.linspace(0.0, 0.1, 10)),
    ],
)
def test_early_stop_gives_the_whole_grids_onsets(example, roll_rate, gains, monkeypatch):
    vehicle = example[0]
    model = _model(example, roll_rate)
    grid = vehicle.analysis.dynamic_pressure.values()
    calls = {"settled": 0}
    original = prefix.settled

    def counting(*args):
        found = original(*args)
        calls["settled"] += int(found)
        return found

    monkeypatch.setattr(prefix, "settled", counting)
    short = gain_study(model, gains, grid)
    monkeypatch.setattr(prefix, "settled", lambda *args: False)
    whole = gain_study(model, gains, grid)
    assert short.points == whole.points  # dataclass equality: every figure to the bit
    assert calls["settled"] > 0  # the stop did cut the grid somewhere
    assert any(p.flutter_dynamic_pressure is not None for p in whole.points)


def _crossing(qbar):
    return Crossing("flutter", qbar, 1j)


def test_settled_needs_every_condition() -> None:
    q = np.linspace(0.0, 100.0, 11)
    none = np.zeros(0)
    flutter = (_crossing(40.0), None)
    assert prefix.settled(flutter, q, 4, none, True)  # 40 <= q[4] = 40
    assert not prefix.settled(flutter, q, 3, none, True)  # a bracket from 30 Pa may be lower
    assert not prefix.settled(flutter, q, 4, none, False)  # structural flags may change
    assert not prefix.settled((None, None), q, 10, none, True)  # no flutter yet
    # a possible divergence between q[4] and the grid's end, none found yet
    assert not prefix.settled(flutter, q, 4, np.array([70.0]), True)
    assert prefix.settled(flutter, q, 4, np.array([-1.0, 20.0, 1e6]), True)
    # a divergence found at or below the bound settles it
    assert prefix.settled((_crossing(40.0), _crossing(35.0)), q, 4, np.array([70.0]), True)
    assert not prefix.settled((_crossing(40.0), _crossing(45.0)), q, 4, none, True)


def test_unseen_start_is_the_earliest_last_off_band_point() -> None:
    tol = np.full(6, 1e-3)
    roots = np.zeros((6, 3), dtype=complex)
    roots[:, 0] = -1.0  # off the band throughout: its last point
    roots[:4, 1] = [-1.0, -0.5, -0.2, -0.1]  # then neutral from point 4: may leave later
    roots[:, 2] = 0.0  # neutral throughout: can only leave after the prefix
    skip = np.zeros(3, dtype=bool)
    assert prefix.unseen_start(roots, tol, skip) == 3
    skip[1] = True
    assert prefix.unseen_start(roots, tol, skip) == 5
    assert prefix.unseen_start(roots[:, :0], tol, skip[:0]) == 5


def test_worth_refining_skips_only_prefixes_that_cannot_newly_settle() -> None:
    q = np.linspace(0.0, 100.0, 11)
    assert prefix.worth_refining(q, 4, np.array([70.0]), None)  # the first time
    assert prefix.worth_refining(q, 4, np.zeros(0), (30.0, False))  # no divergence possible
    assert prefix.worth_refining(q, 4, np.array([70.0]), (30.0, True))  # flutter to settle
    # a divergence candidate beyond q[4], none between the last floor and this one
    assert not prefix.worth_refining(q, 4, np.array([0.0, 70.0]), (30.0, False))
    assert prefix.worth_refining(q, 4, np.array([35.0, 70.0]), (30.0, False))
    assert prefix.worth_refining(q, 7, np.array([0.0, 70.0]), (30.0, False))  # reached
    assert prefix.worth_refining(q, 4, np.array([0.0, 170.0]), (30.0, False))  # off the grid


def test_a_pencil_of_structural_zeros_only_has_no_onset() -> None:
    from servoelastic.stability.gain_study import _block_onsets, _tracked_block
    from servoelastic.stability.structural import Deflation
    from servoelastic.stability.sweep import with_structural

    empty = Deflation(np.zeros((2, 0)), np.zeros((0, 0)), np.zeros((0, 0)), np.eye(2))
    q = np.linspace(0.0, 1.0, 5)
    assert _block_onsets([empty, empty], q) == [(None, None), (None, None)]
    moving = _tracked_block([empty], q)[0]
    roots, structural, tol = with_structural(moving, 2)
    assert prefix.lowest_onsets(empty, q, roots, tol, structural) == (None, None)

"""The run sweeps a channel once for its sweep and its margin study's names.

:meth:`NominalRoots.sweep` must be :func:`servoelastic.stability.sweep.sweep_roots` on the
same grid to the bit (the same LAPACK calls on the same matrices, tracked in the same
blocks): roots, names, structural flags and zero band equal, no tolerance.
"""

import json

import numpy as np
import pytest

from servoelastic.margins.nominal_naming import NominalRoots
from servoelastic.stability.sweep import sweep_roots


def _models(sets):
    from servoelastic.case.load import load_case
    from servoelastic.cli.margins import build_loop_models

    vehicle = load_case(None, sets)
    return build_loop_models(vehicle), vehicle.analysis.dynamic_pressure.values()


@pytest.fixture(scope="module")
def plain():
    return _models([])


@pytest.fixture(scope="module")
def spinning():
    return _models(["flight.roll_rate=20"])


def _assert_same(shared, fresh):
    assert shared.branch_labels == fresh.branch_labels
    assert shared.channel == fresh.channel and shared.gain == fresh.gain
    np.testing.assert_array_equal(shared.dynamic_pressure, fresh.dynamic_pressure)
    np.testing.assert_array_equal(shared.roots, fresh.roots)
    np.testing.assert_array_equal(shared.structural, fresh.structural)
    np.testing.assert_array_equal(shared.zero_tolerance, fresh.zero_tolerance)


@pytest.mark.parametrize("block_bytes", [None, 50_000])
@pytest.mark.parametrize("channel", ["pitch", "roll"])
def test_sweep_is_sweep_roots(plain, channel, block_bytes, monkeypatch):
    """Also streamed in small blocks (50 kB: a few dozen points per block)."""
    if block_bytes is not None:
        import importlib

        sweep_module = importlib.import_module("servoelastic.stability.sweep")
        monkeypatch.setattr(sweep_module, "TRACK_BYTES", block_bytes)
    models, grid = plain
    model = models[channel]
    _assert_same(NominalRoots.on_grid(model, grid).sweep(), sweep_roots(model, grid))


def test_sweep_is_sweep_roots_spinning(spinning):
    """The coupled pitch-yaw channel (whirl names from the first point's eigenvectors)."""
    models, grid = spinning
    model = models["pitch_yaw"]
    assert model.roll_rate != 0.0
    _assert_same(NominalRoots.on_grid(model, grid).sweep(), sweep_roots(model, grid))


def same(a, b) -> bool:
    """Two margin studies' tables equal (as JSON text: a NaN equals itself there)."""
    return json.dumps(a.to_dict()) == json.dumps(b.to_dict())


def test_margin_study_takes_the_given_eigenpairs_only_when_they_fit(plain, monkeypatch):
    from servoelastic.margins import nominal_naming
    from servoelastic.margins.study import margin_study

    models, grid = plain
    pitch, roll = models["pitch"], models["roll"]
    qbars = np.array([2e4, 6.3e4])
    fresh = margin_study(pitch, qbars, naming_grid=grid)
    given = NominalRoots.on_grid(pitch, grid)
    wrong = NominalRoots.on_grid(roll, grid)
    solved = []
    original = nominal_naming.NominalRoots.on_grid.__func__

    def counting(cls, model, q):
        solved.append(model.channel)
        return original(cls, model, q)

    monkeypatch.setattr(nominal_naming.NominalRoots, "on_grid", classmethod(counting))
    assert same(margin_study(pitch, qbars, naming_grid=grid, nominal=given), fresh)
    assert solved == []  # the given eigenpairs, not solved again
    # another model's, or another grid's, are not used: solved afresh, the same rows
    assert same(margin_study(pitch, qbars, naming_grid=grid, nominal=wrong), fresh)
    assert same(
        margin_study(pitch, qbars, naming_grid=grid[::2], nominal=given),
        margin_study(pitch, qbars, naming_grid=grid[::2]),
    )
    assert solved == ["pitch", "pitch", "pitch"]


SMALL = (
    "flight.roll_rate=20",
    "analysis.bending_modes=2",
    "analysis.dynamic_pressure={start=1.0e4, stop=2.0e5, points=41}",
)


def test_run_channel_solves_the_grid_once_with_the_same_results(monkeypatch):
    """``run_channel`` sweeps the channel from the margin study's eigenpairs: the broken
    loop's grid is solved once (the other loop, the same loop in the other plane, takes the
    broken loop's study: tests/validation/test_spin_loop_mirror.py), and the run's sweep,
    crossings and margins are those of the separate solves."""
    from servoelastic.aero.model import aerodynamics
    from servoelastic.analysis import channel as channel_module
    from servoelastic.case.load import load_case
    from servoelastic.margins import nominal_naming
    from servoelastic.model.build import channel_models
    from servoelastic.stability import analysis
    from servoelastic.structure.modes import free_free_modes

    vehicle = load_case(None, SMALL)
    assert vehicle.flight is not None and vehicle.aerodynamics is not None
    grid = vehicle.analysis.dynamic_pressure.values()
    modes = free_free_modes(vehicle.structure, 2, vehicle.analysis.torsion_modes)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    model = channel_models(vehicle, modes, aero)["pitch_yaw"]

    def run():
        out = channel_module.run_channel(vehicle, modes, aero, model, grid, None, None)
        assert out.margins is not None and out.loop_margins is not None
        return (
            out.stability.to_dict(),
            out.stability.sweep.branch_labels,
            out.stability.sweep.roots,
            out.margins.to_dict(),
            {k: v.to_dict() for k, v in out.loop_margins.items()},
        )

    solved: list[object] = []
    original = nominal_naming.NominalRoots.on_grid.__func__

    def counting(cls, m, q):
        solved.append(m)
        return original(cls, m, q)

    def no_sweep(*args, **kwargs):
        raise AssertionError("the channel was swept again")

    with monkeypatch.context() as patch:
        patch.setattr(nominal_naming.NominalRoots, "on_grid", classmethod(counting))
        patch.setattr(analysis, "sweep_roots", no_sweep)
        shared = run()
    assert sum(m is model for m in solved) == 1 and len(solved) == 1
    # the separate solves: the sweep by sweep_roots, the eigenpairs by the margin study
    with monkeypatch.context() as patch:
        patch.setattr(channel_module, "_nominal_sweep", lambda *a: (None, None))
        separate = run()
    assert json.dumps(shared[0]) == json.dumps(separate[0]) and shared[1] == separate[1]
    np.testing.assert_array_equal(shared[2], separate[2])
    # as JSON text: a NaN (no phase crossing) equals itself there
    assert json.dumps(shared[3]) == json.dumps(separate[3])
    assert json.dumps(shared[4]) == json.dumps(separate[4])

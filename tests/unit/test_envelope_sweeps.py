"""The envelope's sweeps shared by speed (:mod:`servoelastic.flight.envelope_sweeps`) equal
the sweeps they replace.

Independent model: :func:`servoelastic.stability.sweep.sweep_roots` and
:func:`servoelastic.flight.matched.fixed_speed_crossings` of the shorter range itself; a
sweep read off a longer one must be the same, field by field and bit for bit, and the
matched crossings with the sharing must be those without it (exactly).
"""

from __future__ import annotations

from dataclasses import fields, replace

import numpy as np
import pytest


def _grid(points: int = 401) -> np.ndarray:
    return np.linspace(0.0, 4e5, points)


def _assert_same_sweep(a, b) -> None:
    for f in fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            assert x.shape == y.shape and np.array_equal(x, y), f.name
        else:
            assert x == y, f.name


def test_prefix_sweep_is_the_shorter_sweep():
    """A 32-state model over 401 points is two tracking blocks (256 points with
    eigenvectors): prefixes inside the first block, at its end and across the seam are
    each the sweep of that range."""
    from servoelastic.flight.envelope_sweeps import prefix_sweep
    from servoelastic.flight.matched import fixed_speed_crossings
    from servoelastic.stability.crossings import find_instabilities
    from servoelastic.stability.structural import deflate_structural
    from servoelastic.stability.sweep import block_points, sweep_roots
    from servoelastic.stability.synthetic import vehicle_like_model

    model = vehicle_like_model(13)
    assert model.n_states == 32
    grid = _grid()
    block = block_points(deflate_structural(model.A0, model.A1).A0.shape[0], True)
    assert block < grid.size  # the seam is inside the grid
    full = sweep_roots(model, grid)
    compared = 0
    for stop in (2, 3, 40, block - 1, block, block + 1, block + 2, block + 3, 330, grid.size):
        prefix = prefix_sweep(full, stop)
        assert prefix is not None
        _assert_same_sweep(prefix, sweep_roots(model, grid[:stop]))
        crossings = find_instabilities(model, prefix)
        assert crossings == fixed_speed_crossings(model, grid[:stop])
        compared += len(crossings)
    assert compared >= 5
    assert prefix_sweep(full, 1) is None and prefix_sweep(full, grid.size + 1) is None


def _neutral_then_leaving():
    """An oscillator (``|lambda| = 60`` 1/s) and a real root ``-c qbar`` inside the neutral
    band (``ZERO_RTOL`` times 60 1/s) up to 200 kPa only."""
    from servoelastic.model.channel import ChannelModel
    from servoelastic.stability.structural import ZERO_RTOL

    w, z = 60.0, 0.05
    A0 = np.array([[0.0, 1.0, 0.0], [-(w**2), -2 * z * w, 0.0], [0.0, 0.0, 0.0]])
    # the real root -c qbar leaves the band ZERO_RTOL * w at qbar = ZERO_RTOL w / c: the
    # grid's middle
    c = ZERO_RTOL * w / 2e5
    A1 = np.zeros((3, 3))
    A1[2, 2] = -c
    return ChannelModel(
        channel="pitch",
        speed=600.0,
        A0=A0,
        A1=A1,
        state_names=("z", "zdot", "x"),
        state_labels=("bending-1", "bending-1", "rigid"),
    )


def test_prefix_sweep_refuses_where_the_structural_backstop_differs():
    """A branch neutral over a prefix and outside the band later: the prefix's own sweep
    flags it structural, the whole grid's does not; the prefix is then not read off
    (``None``), and where the flags agree it is the sweep of the range."""
    from servoelastic.flight.envelope_sweeps import prefix_sweep
    from servoelastic.stability.sweep import sweep_roots

    model = _neutral_then_leaving()
    grid = _grid()
    full = sweep_roots(model, grid)
    short = sweep_roots(model, grid[:100])
    assert not np.array_equal(short.structural, full.structural)  # the case is a real one
    assert prefix_sweep(full, 100) is None
    assert prefix_sweep(full, 350) is not None
    _assert_same_sweep(prefix_sweep(full, 350), sweep_roots(model, grid[:350]))


def test_speed_sweeps_share_only_the_same_model():
    """Two models at the same speed with different matrices: the second is swept itself."""
    from servoelastic.flight.envelope_sweeps import SpeedSweeps
    from servoelastic.flight.matched import fixed_speed_crossings
    from servoelastic.stability.synthetic import vehicle_like_model

    grid = _grid()
    a = vehicle_like_model(4)
    b = replace(a, A1=1.3 * a.A1)  # same speed, other aerodynamics
    sweeps = SpeedSweeps(lambda speed: a, grid)
    assert sweeps.crossings(a, grid.size) == fixed_speed_crossings(a, grid)
    assert sweeps.crossings(b, 200) == fixed_speed_crossings(b, grid[:200])
    assert fixed_speed_crossings(b, grid[:200]) != fixed_speed_crossings(a, grid[:200])
    assert (sweeps.solved, sweeps.reused) == (2, 0)
    assert sweeps.crossings(a, 150) == fixed_speed_crossings(a, grid[:150])
    assert (sweeps.solved, sweeps.reused) == (2, 1)


def _channel_at(overrides, mach, channel):
    import warnings

    from servoelastic.aero.model import aerodynamics
    from servoelastic.aero.ranges import AeroRangeWarning
    from servoelastic.case.load import load_case
    from servoelastic.flight.envelope import envelope_grid, matched_point
    from servoelastic.model.build import channel_model
    from servoelastic.structure.modes import free_free_modes
    from servoelastic.vehicle import Flight

    vehicle = load_case(None, overrides)
    modes = free_free_modes(vehicle.structure, vehicle.analysis.bending_modes, 0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AeroRangeWarning)
        aero = aerodynamics(vehicle.aerodynamics, Flight(mach=mach, speed=1.0), modes.cg_station)
    grid = envelope_grid(vehicle, mach)
    roll_rate = vehicle.flight.roll_rate

    def build(speed):
        flight = Flight(mach=mach, speed=speed, roll_rate=roll_rate)
        return channel_model(replace(vehicle, flight=flight), modes, aero, channel)

    first = build(matched_point(mach, float(np.median(grid))).speed)
    return build, first, grid


@pytest.mark.parametrize(
    ("overrides", "mach", "channel", "shared_sweeps"),
    [([], 4.2, "pitch", 1), (["flight.roll_rate=20"], 6.0, "pitch_yaw", 3)],
    ids=["pitch-exact-seeds", "spinning-swept-seeds"],
)
def test_matched_crossings_equal_those_without_sharing(
    overrides, mach, channel, shared_sweeps, monkeypatch
):
    """The bundled example where several crossings lie in the isothermal layer (one
    speed): plain pitch at Mach 4.2 (16 states, exact seeds; the flutter onset and
    recovery) and the spinning coupled channel at Mach 6 (32 states, seeds from a sweep at
    the median's speed, in that layer too). The crossings
    are equal (every field, exactly) to those of a run where every sweep is solved and
    every model built afresh, and ``shared_sweeps`` sweeps were read off longer ones."""
    import importlib

    from servoelastic.flight.envelope_fixed_point import matched_crossings

    sweeps_module = importlib.import_module("servoelastic.flight.envelope_sweeps")
    build, first, grid = _channel_at(overrides, mach, channel)
    used = []
    original = sweeps_module.SpeedSweeps

    class Counted(original):  # type: ignore[misc, valid-type]
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            used.append(self)

    monkeypatch.setattr(sweeps_module, "SpeedSweeps", Counted)
    monkeypatch.setattr(
        importlib.import_module("servoelastic.flight.envelope_fixed_point"), "SpeedSweeps", Counted
    )
    # the full method (every crossing ends on a sweep): what the sharing is for
    shared = matched_crossings(build, first, mach, grid, local=False)
    assert sum(s.reused for s in used) == shared_sweeps

    monkeypatch.setattr(sweeps_module, "prefix_sweep", lambda sweep, stop: None)
    monkeypatch.setattr(Counted, "model", lambda self, speed: build(speed))
    used.clear()
    alone = matched_crossings(build, first, mach, grid, local=False)
    assert sum(s.reused for s in used) == 0
    assert len(shared) >= 3
    assert shared == alone

"""The envelope's local fixed points (:func:`servoelastic.flight.envelope_fixed_point.
local_result`) give the crossings of the full method, where every crossing ends on a
labelled sweep at its converged speed.

Independent model: ``matched_crossings(..., local=False)``, the sweep-based fixed point
(its crossings refined by the stability core to 1e-10 relative). The local crossings must
be the same list (kind, direction, branch name, flags exactly), their dynamic pressures,
speeds and frequencies to 1e-9 relative: the fixed point's ``QBAR_RTOL``, within which both
iterations stop (the largest offset on these cases is about 3e-11). The cases have several
crossings each, of several branches, taken by the local fixed point without a sweep.
"""

from __future__ import annotations

import importlib
from dataclasses import replace

import pytest

from servoelastic.stability.crossings import Instability


def _same(local, full) -> None:
    assert len(local) == len(full)
    for a, b in zip(local, full, strict=True):
        assert (a.kind, a.onset, a.branch, a.converged) == (b.kind, b.onset, b.branch, b.converged)
        assert a.point.below_sea_level == b.point.below_sea_level
        assert a.point.above_model_top == b.point.above_model_top
        assert a.dynamic_pressure == pytest.approx(b.dynamic_pressure, rel=1e-9)
        assert a.frequency_hz == pytest.approx(b.frequency_hz, rel=1e-9, abs=1e-9)
        assert a.point.speed == pytest.approx(b.point.speed, rel=1e-9)


@pytest.mark.parametrize(
    ("overrides", "mach", "channel", "swept_seeds"),
    [
        (["flight.roll_rate=20"], 4.2, "pitch_yaw", False),
        (["flight.roll_rate=20"], 3.3, "pitch_yaw", False),
        ([], 4.2, "pitch", True),
        ([], 6.0, "pitch", True),
    ],
    ids=["spinning-4.2", "spinning-3.3", "pitch-4.2", "pitch-6.0"],
)
def test_local_fixed_points_equal_the_full_method(
    overrides, mach, channel, swept_seeds, monkeypatch
):
    """The spinning coupled channel (32 states: seeds from a labelled sweep) at Mach 4.2
    (four flutter onsets and recoveries of three branches) and 3.3; plain pitch (16
    states, seeds from a sweep forced here) at Mach 4.2 (flutter onset and recovery,
    divergence) and 6. Every crossing is a local one (``iterations`` 0) and equals the
    full method's."""
    from test_envelope_sweeps import _channel_at

    from servoelastic.flight.envelope_fixed_point import matched_crossings

    if swept_seeds:
        fixed_point = importlib.import_module("servoelastic.flight.envelope_fixed_point")
        monkeypatch.setattr(fixed_point, "exact_seeds", lambda model, grid: None)
    build, first, grid = _channel_at(overrides, mach, channel)
    local = matched_crossings(build, first, mach, grid)
    full = matched_crossings(build, first, mach, grid, local=False)
    assert len(local) >= 2 and len({c.branch for c in local}) >= 2
    assert all(c.iterations == 0 for c in local)
    assert all(c.iterations >= 1 for c in full)
    _same(local, full)
    if swept_seeds:
        assert {c.kind for c in local} == {"flutter", "divergence"} or mach == 6.0


@pytest.fixture(scope="module")
def spinning_at_mach_4_2():
    from test_envelope_sweeps import _channel_at

    build, _, grid = _channel_at(["flight.roll_rate=20"], 4.2, "pitch_yaw")
    return build(1282.0), grid


def test_crossing_onset_is_the_sweep_direction(spinning_at_mach_4_2):
    """Independent model: the direction a labelled sweep gives each crossing (the sign of
    the tracked root's real part before and after it); onsets and recoveries both occur."""
    from servoelastic.flight.envelope_fixed_point import crossing_onset
    from servoelastic.flight.matched import fixed_speed_crossings

    model, grid = spinning_at_mach_4_2
    crossings = fixed_speed_crossings(model, grid)
    assert {c.onset for c in crossings} == {True, False}
    for c in crossings:
        assert crossing_onset(model, c) is c.onset


def test_crossing_onset_of_a_divergence():
    """Plain pitch at Mach 4.2: its divergence onset (a real root through zero) and the
    flutter onset and recovery, each in the sweep's direction."""
    from test_envelope_sweeps import _channel_at

    from servoelastic.flight.envelope_fixed_point import crossing_onset
    from servoelastic.flight.matched import fixed_speed_crossings

    _, first, grid = _channel_at([], 4.2, "pitch")
    crossings = fixed_speed_crossings(first, grid)
    assert {(c.kind, c.onset) for c in crossings} >= {("divergence", True), ("flutter", False)}
    for c in crossings:
        assert crossing_onset(first, c) is c.onset


def test_a_local_fixed_point_is_refused(spinning_at_mach_4_2):
    """Where the sweep must decide, ``local_result`` gives ``None``: the local iteration did
    not converge, the seed is unnamed (the exact pencils'), or the converged crossing runs
    the other way than the seed (a recovery where an onset was seeded)."""
    from servoelastic.flight.envelope_fixed_point import local_result
    from servoelastic.flight.matched import fixed_speed_crossings

    model, grid = spinning_at_mach_4_2
    onset = next(c for c in fixed_speed_crossings(model, grid) if c.onset and c.branch)
    # a trial whose matched speed's model is ``model`` (build ignores the speed here)
    done = (onset, onset.dynamic_pressure)

    def build(speed):
        return model

    kept = local_result(build, onset, done, 4.2, 0.0)
    assert kept is not None and kept.branch == onset.branch and kept.iterations == 0
    assert local_result(build, onset, None, 4.2, 0.0) is None
    assert local_result(build, replace(onset, branch=""), done, 4.2, 0.0) is None
    flipped = replace(onset, onset=False)
    assert local_result(build, flipped, (flipped, onset.dynamic_pressure), 4.2, 0.0) is None
    assert isinstance(onset, Instability)

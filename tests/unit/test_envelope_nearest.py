"""Which crossing continues a fixed point's previous one (``envelope_sweeps.nearest``), and
the spinning example at Mach 2.4, where a seed's own branch has no onset at its matched
speed (docs/envelope.md, "A crossing whose fixed point leaves the sweep range")."""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.flight.envelope_sweeps import nearest
from servoelastic.stability.crossings import Instability


def _onset(q: float, branch: str) -> Instability:
    return Instability("flutter", True, q, 5.0, branch)


def test_a_named_crossing_continues_on_its_own_branch() -> None:
    candidates = (_onset(9e4, "nutation"), _onset(3e4, "bending-1 forward"))
    got = nearest(candidates, _onset(2e4, "bending-1 forward"), {"bending-1 forward"})
    assert got == candidates[1]  # not the nearer-by-index or any other branch's


def test_no_crossing_where_its_branch_is_there_without_one() -> None:
    """The sweep has the branch but no onset on it: the crossing left the range, and the
    nutation onset (another seed's) is not reported for it a second time."""
    previous = _onset(2e4, "bending-1 forward")
    candidates = (_onset(4.3e5, "nutation"), Instability("flutter", False, 7e4, 5.0, "x"))
    assert nearest(candidates, previous, {"nutation", "bending-1 forward", "x"}) is None


def test_another_branch_where_no_branch_bears_the_name() -> None:
    """An unnamed seed, or names that changed with the speed: the nearest crossing of its
    kind and direction, as before."""
    candidates = (_onset(4.3e5, "nutation"), _onset(5e4, "sensor"))
    assert nearest(candidates, _onset(2e4, "bending-1 forward"), {"nutation"}) == candidates[1]
    assert nearest(candidates, _onset(2e4, ""), {"nutation", ""}) == candidates[1]
    assert nearest(candidates, _onset(2e4, "bending-1 forward")) == candidates[1]


def test_kind_and_direction_first() -> None:
    candidates = (Instability("divergence", True, 2e4, 0.0, "rigid"), _onset(9e4, "rigid"))
    recovery = Instability("flutter", False, 2e4, 5.0, "rigid")
    assert nearest(candidates, recovery, {"rigid"}) is None
    assert nearest(candidates, _onset(2e4, "rigid"), {"rigid"}) == candidates[1]


def test_spinning_example_at_mach_2_4_reports_each_crossing_once() -> None:
    """The bundled example spinning at 20 rad/s, coupled channel at Mach 2.4: the seed sweep
    (at the grid's median matched speed) has a bending-1 forward onset near 21.7 kPa; at
    the speed matched to it (about 708 m/s) that branch is stable over the whole grid, so
    the fixed point stops there, unconverged, instead of taking the nutation onset that
    the nutation seed reports (a regression check of this case; the rule above is the
    tested one)."""
    from test_envelope_sweeps import _channel_at

    from servoelastic.flight.envelope_fixed_point import matched_crossings

    build, first, grid = _channel_at(["flight.roll_rate=20"], 2.4, "pitch_yaw")
    found = matched_crossings(build, first, 2.4, grid)
    keys = [(c.kind, c.onset, c.dynamic_pressure, c.branch) for c in found]
    assert len(set(keys)) == len(keys), keys
    onsets = [c for c in found if c.onset and c.branch == "bending-1 forward"]
    assert len(onsets) == 1 and not onsets[0].converged
    assert np.isclose(onsets[0].dynamic_pressure, 21685.0, rtol=1e-3)
    # at the speed matched to it the branch is stable over the whole grid: no onset to find
    from servoelastic.stability.sweep import sweep_roots

    sweep = sweep_roots(build(onsets[0].point.speed), grid, half_size=True)
    whirl = [j for j, label in enumerate(sweep.branch_labels) if "bending-1 forward" in label]
    assert whirl and np.all(sweep.roots[:, whirl].real < 0.0)
    nutation = [c for c in found if c.onset and c.branch == "nutation"]
    assert len(nutation) == 1 and nutation[0].converged


def test_exact_seeds_on_one_crossing_are_named_and_run_again(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The plain example with pitch gain 0.05 at Mach 1.5: the exact pencils' unnamed seeds
    include bending-2's onset near 110.7 kPa, whose branch has no onset at its matched
    speed; unnamed, its fixed point took bending-1's onset (17.7 kPa), another seed's.
    Named by the first speed's sweep and run again (``_repeated``) it stops, unconverged,
    as the sweep-seeded envelope has it (``test_envelope_fixed_point``); without the rule
    bending-1's onset is reported twice (checked, so the case needs it)."""
    import importlib

    from test_envelope_sweeps import _channel_at

    fixed_point = importlib.import_module("servoelastic.flight.envelope_fixed_point")
    build, first, grid = _channel_at(["control.pitch.gain=0.05"], 1.5, "pitch")
    assert fixed_point.exact_seeds(first, grid) is not None  # the exact path
    found = fixed_point.matched_crossings(build, first, 1.5, grid)
    keys = [(c.kind, c.onset, c.dynamic_pressure, c.branch) for c in found]
    assert len(set(keys)) == len(keys), keys
    (stopped,) = [c for c in found if not c.converged]
    assert (stopped.kind, stopped.onset, stopped.branch) == ("flutter", True, "bending-2")
    assert np.isclose(stopped.dynamic_pressure, 110652.0, rtol=1e-4)
    monkeypatch.setattr(fixed_point, "_repeated", lambda seeds, found: [])
    raw = fixed_point.matched_crossings(build, first, 1.5, grid)
    raw_keys = [(c.kind, c.onset, c.branch, round(c.dynamic_pressure)) for c in raw]
    assert len(set(raw_keys)) < len(raw_keys)

"""The envelope's local fixed points (:func:`servoelastic.flight.envelope_local.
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


def test_the_local_direction_is_the_sweep_direction(spinning_at_mach_4_2):
    """Independent model: the direction a labelled sweep gives each crossing (the sign of
    the tracked root's real part before and after it); onsets and recoveries both occur.
    The local crossing, started 1 % away, reports the same."""
    from servoelastic.flight.envelope_local import local_crossing_onset
    from servoelastic.flight.matched import fixed_speed_crossings

    model, grid = spinning_at_mach_4_2
    crossings = fixed_speed_crossings(model, grid)
    assert {c.onset for c in crossings} == {True, False}
    for c in crossings:
        found = local_crossing_onset(model, replace(c, dynamic_pressure=1.01 * c.dynamic_pressure))
        assert found is not None
        assert found[0].dynamic_pressure == pytest.approx(c.dynamic_pressure, rel=1e-8)
        assert found[1] is c.onset


def test_the_local_direction_of_a_divergence():
    """Plain pitch at Mach 4.2: its divergence onset (a real root through zero, from the
    pencil's slope) and the flutter onset and recovery, each in the sweep's direction."""
    from test_envelope_sweeps import _channel_at

    from servoelastic.flight.envelope_local import local_crossing_onset
    from servoelastic.flight.matched import fixed_speed_crossings

    _, first, grid = _channel_at([], 4.2, "pitch")
    crossings = fixed_speed_crossings(first, grid)
    assert {(c.kind, c.onset) for c in crossings} >= {("divergence", True), ("flutter", False)}
    for c in crossings:
        found = local_crossing_onset(first, replace(c, dynamic_pressure=1.01 * c.dynamic_pressure))
        assert found is not None and found[1] is c.onset


def test_a_local_fixed_point_is_refused(spinning_at_mach_4_2):
    """Where the sweep must decide, ``local_result`` gives ``None``: the local iteration did
    not converge, the seed is unnamed (the exact pencils'), or the converged crossing runs
    the other way than the seed (a recovery where an onset was seeded), or has no
    direction (a defective root)."""
    from servoelastic.flight.envelope_local import local_result
    from servoelastic.flight.matched import fixed_speed_crossings

    model, grid = spinning_at_mach_4_2
    onset = next(c for c in fixed_speed_crossings(model, grid) if c.onset and c.branch)
    done = (onset, onset.dynamic_pressure, True)
    kept = local_result(onset, done, 4.2, 0.0)
    assert kept is not None and kept.iterations == 0 and kept.converged
    assert (kept.kind, kept.onset, kept.branch) == (onset.kind, True, onset.branch)
    assert kept.dynamic_pressure == onset.dynamic_pressure
    assert local_result(onset, None, 4.2, 0.0) is None
    assert local_result(replace(onset, branch=""), done, 4.2, 0.0) is None
    assert local_result(onset, (onset, onset.dynamic_pressure, False), 4.2, 0.0) is None
    assert local_result(onset, (onset, onset.dynamic_pressure, None), 4.2, 0.0) is None
    assert isinstance(onset, Instability)


@pytest.mark.parametrize("rate", [1e-5, -1e-5], ids=["onset", "recovery"])
def test_the_local_direction_in_closed_form(rate):
    """Closed form: ``A0 + qbar A1`` with a real root ``s0 + rate qbar`` (1/s) and a pair
    ``s0 + rate qbar +- j w``, ``w`` = 2 pi 3 Hz: each crosses the axis at ``qbar = -s0 /
    rate`` = 1e5 Pa, an onset where ``rate > 0``, a recovery where it is negative."""
    from types import SimpleNamespace

    import numpy as np

    from servoelastic.flight.envelope_local import local_crossing_onset

    s0, w = -1.0 if rate > 0 else 1.0, 2.0 * np.pi * 3.0
    A0 = np.array([[s0, 0.0, 0.0], [0.0, s0, w], [0.0, -w, s0]])
    A1 = np.diag([rate, rate, rate])
    model = SimpleNamespace(A0=A0, A1=A1, roll_rate=0.0)
    for kind, frequency in (("divergence", 0.0), ("flutter", 3.0)):
        previous = Instability(kind, rate > 0, 0.97e5, 0.99 * frequency, "mode")
        found = local_crossing_onset(model, previous)
        assert found is not None
        assert found[0].dynamic_pressure == pytest.approx(1e5, rel=1e-12)
        assert found[0].frequency_hz == pytest.approx(frequency, rel=1e-12)
        assert found[1] is (rate > 0)


@pytest.mark.parametrize(
    ("overrides", "mach"),
    [
        (["flight.roll_rate=20", "control.pitch.gain=0.05"], 1.5),
        (
            [
                "flight.roll_rate=20",
                "analysis.envelope.altitude.min=0",
                "analysis.envelope.altitude.max=30000",
            ],
            5.1,
        ),
    ],
    ids=["spinning-gain-0.05-mach-1.5", "spinning-band-mach-5.1"],
)
def test_local_fixed_points_on_one_crossing_end_on_sweeps(overrides, mach, monkeypatch):
    """The spinning coupled channel where, on the real pencil, a bending-1 backward
    seed's local iteration goes over to the bending-1 forward onset another seed
    continues (the two local fixed points on one crossing, named differently; the full
    method keeps the backward seed unconverged on its own branch, which has no onset at
    its matched speed): those end on sweeps (``_shared``) and the crossings equal the full
    method's. Without that rule the names differ (checked), so the case needs it.

    By default the half-size form is used where a start is clear of the other form's
    roots (at Mach 5.1 the backward seed's: its Newton iteration stays on its own form's
    roots, finds no crossing there and the seed ends on a sweep; at Mach 1.5 its start is
    not clear and the real pencil is used): the crossings equal the full method's. The
    rule is checked on the real pencil throughout (``HALF_CLEAR_RATIO`` 0, as for a
    channel without the half-size form)."""
    from test_envelope_sweeps import _channel_at

    fixed_point = importlib.import_module("servoelastic.flight.envelope_fixed_point")
    local_module = importlib.import_module("servoelastic.flight.envelope_local")
    build, first, grid = _channel_at(overrides, mach, "pitch_yaw")
    full = fixed_point.matched_crossings(build, first, mach, grid, local=False)
    local = fixed_point.matched_crossings(build, first, mach, grid)
    _same(local, full)
    assert any(c.iterations == 0 for c in local)  # the other crossings stay local
    monkeypatch.setattr(local_module, "HALF_CLEAR_RATIO", 0.0)
    _same(fixed_point.matched_crossings(build, first, mach, grid), full)
    monkeypatch.setattr(fixed_point, "_shared", lambda found, kept: [])
    raw = fixed_point.matched_crossings(build, first, mach, grid)
    assert [c.branch for c in raw] != [c.branch for c in full]


def test_newton_on_the_half_size_form_is_newton_on_the_real_pencil(
    spinning_at_mach_4_2, monkeypatch
):
    """Independent model: the same local crossing on the deflated real pencil (the half-size
    form switched off). For every crossing of the spinning channel's labelled sweep whose
    root is clear of the other form's, Newton's method runs on a pencil of half the states
    and gives the real pencil's crossing: its dynamic pressure to 1e-11 relative (both stop
    at 1e-13; the offsets are the round-off of eigenproblems of different sizes), frequency
    to 1e-10 relative and direction exactly."""
    import numpy as np

    local_module = importlib.import_module("servoelastic.flight.envelope_local")
    from servoelastic.flight.envelope import fixed_speed_crossings
    from servoelastic.stability.structural import deflate_structural

    model, grid = spinning_at_mach_4_2
    deflation = deflate_structural(model.A0, model.A1)
    crossings = [c for c in fixed_speed_crossings(model, grid) if c.kind == "flutter"]
    halved = []
    for c in crossings:
        root = complex(0.0, 2.0 * np.pi * c.frequency_hz)
        A0, _ = local_module._newton_pencil(model, deflation, c.dynamic_pressure, root)
        halved.append(A0.shape[0] == deflation.A0.shape[0] // 2 and np.iscomplexobj(A0))
    assert sum(halved) >= 3
    half = [local_module.local_crossing_onset(model, c) for c in crossings]
    monkeypatch.setattr(local_module, "HALF_CLEAR_RATIO", 0.0)
    real = [local_module.local_crossing_onset(model, c) for c in crossings]
    for h, r in zip(half, real, strict=True):
        assert (h is None) == (r is None)
        if h is not None and r is not None:
            assert h[0].dynamic_pressure == pytest.approx(r[0].dynamic_pressure, rel=1e-11)
            assert h[0].frequency_hz == pytest.approx(r[0].frequency_hz, rel=1e-10)
            assert h[1] is r[1]


def test_the_half_size_form_is_chosen_by_its_nearest_root(spinning_at_mach_4_2):
    """The form holding the root nearest the start (``H``, or its conjugate for the
    conjugate of one of ``H``'s roots), the real pencil where the two forms' nearest roots
    are not clear of each other, and the real pencil for a model without spin."""
    from dataclasses import replace as replace_model

    import numpy as np

    from servoelastic.flight.envelope_local import _newton_pencil
    from servoelastic.stability.axisymmetric import model_half
    from servoelastic.stability.structural import deflate_structural

    model, _ = spinning_at_mach_4_2
    deflation = deflate_structural(model.A0, model.A1)
    half = model_half(model, deflation)
    assert half is not None
    q = 2e5
    values = np.linalg.eigvals(half.H0 + q * half.H1)
    # a root far from every other root and every conjugate root
    gaps = [
        min(
            np.min(np.abs(np.delete(values, k) - v), initial=np.inf),
            np.min(np.abs(values.conj() - v)),
        )
        for k, v in enumerate(values)
    ]
    k = int(np.argmax(gaps))
    start = values[k] + 0.01 * gaps[k]
    A0, A1 = _newton_pencil(model, deflation, q, start)
    assert np.array_equal(A0, half.H0) and np.array_equal(A1, half.H1)
    A0, A1 = _newton_pencil(model, deflation, q, np.conj(start))
    assert np.array_equal(A0, half.H0.conj()) and np.array_equal(A1, half.H1.conj())
    # halfway between the root and its conjugate: both forms as near
    A0, _ = _newton_pencil(model, deflation, q, complex(values[k].real, 0.0))
    assert A0 is deflation.A0
    A0, _ = _newton_pencil(replace_model(model, roll_rate=0.0), deflation, q, start)
    assert A0 is deflation.A0


@pytest.mark.parametrize(
    ("frequency", "kept"), [(3.0, True), (1e-4, False)], ids=["flutter", "zero-band"]
)
def test_the_zero_band_is_measured_at_the_crossing(frequency, kept):
    """Closed form: a pair ``-1 + 1e-5 qbar +- j 2 pi f`` crosses the axis at ``qbar`` =
    1e5 Pa, beside a real root ``-1 - 1e3 qbar`` (1/s) that makes the pencil's spectral
    radius 1e8 1/s there and 1 at ``qbar = 0``. A root on the axis is a flutter crossing
    only where its frequency is clear of the zero band of the pencil *at the crossing*
    (``ZERO_RTOL`` 1e-7 times 1e8: 10 rad/s): at 3 Hz (18.8 rad/s) it is one, at 1e-4 Hz (6.3e-4
    rad/s, far above the band of the pencil at ``qbar = 0``) it is round-off of the
    crossing's pencil, and no local crossing is returned."""
    from types import SimpleNamespace

    import numpy as np

    from servoelastic.flight.envelope_local import local_crossing_onset

    w = 2.0 * np.pi * frequency
    A0 = np.array([[-1.0, w, 0.0], [-w, -1.0, 0.0], [0.0, 0.0, -1.0]])
    A1 = np.diag([1e-5, 1e-5, -1e3])
    model = SimpleNamespace(A0=A0, A1=A1, roll_rate=0.0)
    found = local_crossing_onset(model, Instability("flutter", True, 0.97e5, frequency, "m"))
    if kept:
        assert found is not None and found[1] is True
        assert found[0].dynamic_pressure == pytest.approx(1e5, rel=1e-12)
        assert found[0].frequency_hz == pytest.approx(frequency, rel=1e-12)
    else:
        assert found is None


def test_a_local_crossing_stops_once_a_pass_moves_it_by_rounding(spinning_at_mach_4_2, monkeypatch):
    """Started 1 % away, each crossing converges in two or three Newton passes (the last
    moving it by less than ``STEP_RTOL``: rounding), not the whole ``LOCAL_PASSES``, to the
    sweep's crossing refined to 1e-10 (:func:`fixed_speed_crossings`)."""
    from servoelastic.flight import envelope_local
    from servoelastic.flight.matched import fixed_speed_crossings
    from servoelastic.stability import exact

    model, grid = spinning_at_mach_4_2
    crossings = [c for c in fixed_speed_crossings(model, grid) if c.kind == "flutter"]
    assert len(crossings) >= 2
    passes = []
    real = exact._newton

    def counted(*args):
        passes[-1] += 1
        return real(*args)

    monkeypatch.setattr(exact, "_newton", counted)
    for c in crossings:
        passes.append(0)
        previous = replace(c, dynamic_pressure=1.01 * c.dynamic_pressure)
        found = envelope_local.local_crossing_onset(model, previous)
        assert found is not None
        assert found[0].dynamic_pressure == pytest.approx(c.dynamic_pressure, rel=1e-10)
    assert all(2 <= n <= 3 for n in passes) and envelope_local.LOCAL_PASSES == 4

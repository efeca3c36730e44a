"""A fixed point's short sweep (:func:`servoelastic.flight.envelope_sweeps.nearest_at_speed`)
answers as the sweep of the whole range it replaces, or is refused.

Independent model: ``nearest(fixed_speed_crossings(model, grid[:stop]), previous)``, the
crossing the sweep of the range ``stop`` continues ``previous`` with. Each case below is one
where the short sweep alone would answer differently (checked), so each of its conditions
is needed.
"""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.stability.crossings import Instability


def _long_answer(model, grid, stop, previous):
    from servoelastic.flight.envelope_sweeps import nearest
    from servoelastic.flight.matched import fixed_speed_crossings

    return nearest(fixed_speed_crossings(model, grid[:stop]), previous)


def _short_answer(model, grid, previous, expected):
    from servoelastic.flight.envelope_sweeps import nearest, short_stop
    from servoelastic.flight.matched import fixed_speed_crossings

    short = short_stop(grid, previous.dynamic_pressure, expected)
    return nearest(fixed_speed_crossings(model, grid[:short]), previous)


def _check(model, grid, previous, expected, stop=None, differs=True):
    from servoelastic.flight.envelope_fixed_point import _stop
    from servoelastic.flight.envelope_sweeps import SpeedSweeps, nearest_at_speed

    stop = _stop(grid, previous) if stop is None else stop
    sweeps = SpeedSweeps(lambda speed: model, grid)
    got = nearest_at_speed(sweeps, model, stop, previous, expected)
    want = _long_answer(model, grid, stop, previous)
    assert got == want
    if differs:  # the short sweep alone answers otherwise: a condition refused it
        assert _short_answer(model, grid, previous, expected) != want
    return got, sweeps


@pytest.fixture(scope="module")
def spinning_at_mach_4_2():
    """The bundled spinning coupled channel (32 states) at Mach 4.2 and 1282 m/s: flutter
    onsets of bending-1 forward (23.6 kPa), nutation (399.9 kPa), bending-2 forward
    (486.1 kPa), a recovery of bending-1 forward (477.2 kPa)."""
    from test_envelope_sweeps import _channel_at

    build, _, grid = _channel_at(["flight.roll_rate=20"], 4.2, "pitch_yaw")
    return build(1282.0), grid


def test_short_sweep_answers_where_it_settles(spinning_at_mach_4_2):
    model, grid = spinning_at_mach_4_2
    for q, branch in ((23614.0, "bending-1 forward"), (399938.0, "nutation"), (486066.0, "")):
        previous = Instability("flutter", True, q * 1.01, 1.0, branch)
        got, sweeps = _check(model, grid, previous, q, differs=False)
        assert got is not None and abs(got.dynamic_pressure - q) < 1e-3 * q
        assert sweeps.solved == 1  # the short sweep only: it settled


def test_a_nearer_crossing_past_the_short_sweep(spinning_at_mach_4_2):
    """Unnamed, at 300 kPa, expected there: the short sweep (to ~305 kPa) sees only the
    23.6 kPa onset, farther than its own end; the range (to 450 kPa) has nutation's."""
    model, grid = spinning_at_mach_4_2
    got, _ = _check(model, grid, Instability("flutter", True, 3e5, 1.0, ""), 3e5)
    assert got is not None and got.branch == "nutation"


def test_the_previous_branch_past_the_short_sweep(spinning_at_mach_4_2):
    """bending-2 forward expected at nutation's onset: the short sweep has nutation's
    onset only; the range (to 600 kPa) has bending-2 forward's, which the choice prefers."""
    model, grid = spinning_at_mach_4_2
    previous = Instability("flutter", True, 399938.0, 1.0, "bending-2 forward")
    got, _ = _check(model, grid, previous, 399938.0)
    assert got is not None and got.branch == "bending-2 forward"


def _model(A0, A1, labels):
    from servoelastic.model.channel import ChannelModel

    return ChannelModel(
        channel="pitch",
        speed=600.0,
        A0=np.asarray(A0, dtype=float),
        A1=np.asarray(A1, dtype=float),
        state_names=tuple(f"x{i}" for i in range(len(labels))),
        state_labels=tuple(labels),
    )


def _oscillator(w, zeta):
    return np.array([[0.0, 1.0], [-(w**2), -2 * zeta * w]])


def test_a_branch_neutral_only_over_the_short_sweep():
    """A pair that flutters at 150 kPa and a real root inside the neutral band up to
    200 kPa, both ``rigid``: over the short sweep the real root is flagged structural and
    the pair is named ``rigid``; over the range (225 kPa) it is not, and the pair is
    ``rigid #2``."""
    from servoelastic.stability.structural import ZERO_RTOL

    grid = np.linspace(0.0, 4e5, 401)
    A0, A1 = np.zeros((5, 5)), np.zeros((5, 5))
    A0[:2, :2] = _oscillator(60.0, 0.05)  # the band's scale, 60 1/s
    A0[2:4, 2:4] = _oscillator(30.0, 0.05)
    A1[3, 3] = 2 * 0.05 * 30.0 / 1.5e5  # damping through zero at 150 kPa
    A1[4, 4] = -ZERO_RTOL * 60.0 / 2e5  # leaves the band at 200 kPa
    model = _model(A0, A1, ["bending-1"] * 2 + ["rigid"] * 3)
    got, _ = _check(model, grid, Instability("flutter", True, 1.5e5, 1.0, ""), 1.5e5)
    assert got is not None and got.branch == "rigid #2"


def test_a_crossing_whose_bracket_starts_inside_the_short_sweep():
    """Two divergence onsets: at 198.5 kPa (a fast root) and 200.2 kPa (a slow one, inside
    the neutral band for 10 kPa either side). From 200 kPa the short sweep (to ~203 kPa)
    ends inside the slow root's band and sees the first only; the range has the second,
    nearer."""
    from servoelastic.stability.structural import ZERO_RTOL

    grid = np.linspace(0.0, 4e5, 401)
    slope = ZERO_RTOL * 60.0 / 1e4
    A0, A1 = np.zeros((4, 4)), np.zeros((4, 4))
    A0[:2, :2] = _oscillator(60.0, 0.05)
    A0[2, 2], A1[2, 2] = -1e-3 * 198.5e3, 1e-3
    A0[3, 3], A1[3, 3] = -slope * 200.2e3, slope
    model = _model(A0, A1, ["bending-1"] * 2 + ["rigid"] * 2)
    previous = Instability("divergence", True, 2e5, 0.0, "")
    got, _ = _check(model, grid, previous, 2e5)
    assert got is not None and got.dynamic_pressure == pytest.approx(200.2e3, rel=1e-9)

"""Unit tests of the state-space loop frequency response (servoelastic.margins)."""

import numpy as np
import pytest

from servoelastic.margins.frequency_response import (
    OpenLoop,
    SchurLoop,
    check_frequency_range,
    frequency_response,
    open_loop,
)
from servoelastic.margins.synthetic import synthetic_pitch_channel


def _direct(loop: OpenLoop, omega: np.ndarray) -> np.ndarray:
    n = loop.n_states
    return np.array(
        [-loop.gain * loop.C @ np.linalg.solve(1j * w * np.eye(n) - loop.A, loop.B) for w in omega]
    )


def test_schur_kernel_matches_dense_solve():
    """Independent model: a dense LU solve of (jwI - A) x = B per frequency. Tolerance 1e-10
    relative: both are backward stable on a 40-state random system of moderate conditioning."""
    rng = np.random.default_rng(1)
    n = 40
    loop = OpenLoop(rng.normal(size=(n, n)), rng.normal(size=n), rng.normal(size=n), 0.7)
    omega = np.logspace(-2, 2, 300)
    ours = SchurLoop.from_loop(loop)(1j * omega)
    ref = _direct(loop, omega)
    assert np.max(np.abs(ours - ref) / np.abs(ref)) < 1e-10


def test_synthetic_channel_response_matches_dense_solve_through_resonance():
    """Independent model: dense solve, on the synthetic pitch channel (a 1 %-damped bending
    mode) across the resonance, where the system is worst conditioned; tolerance 1e-9."""
    loop = open_loop(synthetic_pitch_channel(), 5e4)
    omega = 2 * np.pi * 12 * np.linspace(0.97, 1.03, 61)
    ours = SchurLoop.from_loop(loop)(1j * omega)
    assert np.max(np.abs(ours - _direct(loop, omega)) / np.abs(ours)) < 1e-9


def test_adaptive_grid_resolves_phase_and_magnitude():
    """The grid refinement contract: no step changes the phase by more than 5 deg or the
    magnitude by more than 1 dB (the documented defaults), resonance included."""
    response = frequency_response(open_loop(synthetic_pitch_channel(), 5e4), 0.1, 1e4)
    ratio = response.response[1:] / response.response[:-1]
    assert np.max(np.abs(np.degrees(np.angle(ratio)))) <= 5.0 + 1e-9
    assert np.max(np.abs(20 * np.log10(np.abs(ratio)))) <= 1.0 + 1e-9
    assert response.omega[0] == pytest.approx(0.1) and response.omega[-1] == pytest.approx(1e4)


@pytest.mark.parametrize(("lo", "hi"), [(1.0, 1.0), (10.0, 1.0), (0.0, 1.0), (-1.0, 1.0)])
def test_bad_frequency_range_is_rejected(lo, hi):
    """Empty, inverted and non-positive ranges are errors (issue 6, bad inputs)."""
    with pytest.raises(ValueError, match="frequency range"):
        check_frequency_range(lo, hi)


def test_channel_without_loop_is_rejected():
    """A channel without a loop has nothing to break."""
    from dataclasses import replace

    model = replace(synthetic_pitch_channel(), loop=None)
    with pytest.raises(ValueError, match="no control loop"):
        open_loop(model, 1e4)


def test_crossing_exactly_on_a_grid_point_is_found_once():
    """Exact: k/(s(s+1)(s+2)) with k = 2 crosses -180 deg at sqrt 2 rad/s; a grid holding
    sqrt 2 itself must report that crossing once, with GM 20 log10 3 dB."""
    import scipy.signal

    from servoelastic.margins.frequency_response import FrequencyResponse
    from servoelastic.margins.margins import loop_margins

    A, B, C, _ = scipy.signal.tf2ss([1.0], [1.0, 3.0, 2.0, 0.0])
    loop = OpenLoop(A, B.ravel(), -C.ravel(), 2.0)
    omega = np.array([1.0, np.sqrt(2.0), 2.0])
    grid = FrequencyResponse(omega, SchurLoop.from_loop(loop)(1j * omega))
    (gm,) = loop_margins(loop, response=grid).gain_margins
    assert gm.db == pytest.approx(20 * np.log10(3.0), abs=1e-9)

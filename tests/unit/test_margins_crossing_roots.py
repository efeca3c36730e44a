"""The root a margin puts on the imaginary axis: loop factors, naming path, local labels."""

import numpy as np
import pytest

from servoelastic.margins.crossing_roots import (
    DEFAULT_NAMING_POINTS,
    axis_root,
    closed_loop_with_factor,
    gain_factor,
    gain_row_branch,
    naming_path,
    phase_continued_root,
    phase_factor,
    root_label,
)
from servoelastic.margins.frequency_response import OpenLoop, open_loop
from servoelastic.margins.margins import loop_margins
from servoelastic.margins.synthetic import synthetic_pitch_channel


@pytest.mark.parametrize("q", [5e4, 1e5, 3e5])
def test_margin_factors_put_a_closed_loop_root_on_the_axis(q):
    """Exact by construction: 1 + L = det(sI - A - gain B C)/det(sI - A), so the loop gain
    times 10^(GM/20), or the transfer times e^(-j PM), has a root at j omega_c (to the
    rounding of the crossing's solution, 1e-8 relative). A flipped sign of either exponent
    misses by the whole margin."""
    loop = open_loop(synthetic_pitch_channel(), q)
    margins = loop_margins(loop)
    assert margins.gain_margins and margins.phase_margins
    for g in margins.gain_margins:
        root = axis_root(closed_loop_with_factor(loop, gain_factor(g.db)), g.frequency)
        assert abs(root - 1j * g.frequency) < 1e-8 * g.frequency
    for p in margins.phase_margins:
        root = axis_root(closed_loop_with_factor(loop, phase_factor(p.deg)), p.frequency)
        assert abs(root - 1j * p.frequency) < 1e-8 * p.frequency


def test_factor_values():
    """6.0206 dB doubles the gain; 90 deg of lag is a factor -j (L -> L e^(-j pi/2))."""
    assert gain_factor(20 * np.log10(2.0)) == pytest.approx(2.0, rel=1e-14)
    assert gain_factor(-20.0) == pytest.approx(0.1, rel=1e-14)
    assert phase_factor(90.0) == pytest.approx(-1j, abs=1e-15)
    assert phase_factor(-90.0) == pytest.approx(1j, abs=1e-15)


def test_phase_continuation_returns_a_nominal_root():
    """The continued root is one of the nominal closed loop's eigenvalues (the root a
    sweep names), not the rotated loop's root at j omega_c."""
    loop = open_loop(synthetic_pitch_channel(), 1e5)
    nominal = np.linalg.eigvals(loop.closed_loop_matrix())
    for p in loop_margins(loop).phase_margins:
        start = phase_continued_root(loop, p.deg, p.frequency)
        assert np.min(np.abs(nominal - start)) < 1e-9 * max(abs(start), 1.0)


def test_naming_path_is_the_sweep_grid_up_to_the_row():
    """The grid's points below qbar, then qbar; a row before the grid's start is named where
    it is (two-point path from qbar); no grid: DEFAULT_NAMING_POINTS from 0 Pa."""
    grid = np.linspace(0.0, 6e5, 401)
    path, index = naming_path(grid, 6.1e4)
    assert path[0] == 0.0 and path[-1] == 6.1e4 and index == path.size - 1
    assert np.all(np.diff(path) > 0) and path.size == 42
    path, index = naming_path(grid, 6e4)  # on a grid point: not duplicated
    assert path[-1] == 6e4 and path.size == 41 and np.all(np.diff(path) > 0)
    path, index = naming_path(np.linspace(1e4, 2e4, 5), 5e3)
    assert index == 0 and path[0] == 5e3 and path.size == 2 and path[1] > path[0]
    path, index = naming_path(None, 5e4)
    assert path.size == DEFAULT_NAMING_POINTS and path[0] == 0.0 and path[index] == 5e4


def test_root_label_without_state_labels_is_empty():
    loop = open_loop(synthetic_pitch_channel(), 1e5)
    bare = OpenLoop(loop.A, loop.B, loop.C, loop.gain)
    assert root_label(bare, 1.0, 10.0) == ""


def test_gain_row_branch_needs_a_loop():
    from dataclasses import replace

    model = replace(synthetic_pitch_channel(), loop=None)
    with pytest.raises(ValueError, match="no control loop"):
        gain_row_branch(model, 1e5, 3.0, 50.0, np.array([0.0, 1e5]))

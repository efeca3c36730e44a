"""The batched whirl-onset search (:mod:`servoelastic.flight.spin_whirl`) against the
search it replaced: one real eigen solve per spin rate, a Python loop over the grid and the
roots (written out here as the reference).

Tolerance: Brent's method stops within ``xtol = 1e-9`` of the search range, so two searches
whose growth rates differ by round-off agree to about that; 1e-9 of the range is asked.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import servoelastic.flight.spin_whirl as spin_whirl
from servoelastic.aero.model import aerodynamics
from servoelastic.api import load_case
from servoelastic.flight.spin_whirl import (
    WHIRL_SEARCH_FACTOR,
    WHIRL_SEARCH_POINTS,
    forward_whirl_root,
    whirl_onset,
)
from servoelastic.model.pitch_yaw import build_pitch_yaw_model, spin_coupling
from servoelastic.structure.modes import free_free_modes
from servoelastic.vehicle import Flight


def _reference_root(A, pitch_index, yaw_index, roll_rate):
    """The former ``forward_whirl_root``: a loop over the roots with Im > 0."""
    values, vectors = np.linalg.eig(A)
    best, score = None, -1.0
    for k in np.flatnonzero(values.imag > 0.0):
        v = vectors[:, k] / np.linalg.norm(vectors[:, k])
        sign = -1j if roll_rate >= 0.0 else 1j
        weight = abs(v[pitch_index] + sign * v[yaw_index]) * abs(values[k])
        if weight > score:
            best, score = complex(values[k]), float(weight)
    return best


def _reference_onset(model, spin_part, roll_rate, mode, frequency, q):
    """The former ``whirl_onset``: one real solve per grid point."""
    names = model.state_names
    i_p, i_y = names.index(f"zeta_{mode}"), names.index(f"eta_{mode}")
    n_air = spin_part.shape[0]
    unit = np.zeros_like(model.A0)
    unit[:n_air, :n_air] = spin_part / roll_rate
    base = model.state_matrix(q) - roll_rate * unit
    sign = 1.0 if roll_rate > 0.0 else -1.0

    def growth(speed):
        p = sign * speed
        root = _reference_root(base + p * unit, i_p, i_y, p if p != 0.0 else sign)
        return -math.inf if root is None else root.real

    top = WHIRL_SEARCH_FACTOR * frequency
    grid = np.linspace(0.0, top, WHIRL_SEARCH_POINTS)
    values = [growth(float(s)) for s in grid]
    for k in range(1, grid.size):
        if values[k - 1] < 0.0 <= values[k]:
            return sign * float(brentq(growth, grid[k - 1], grid[k], xtol=1e-9 * top)), top
        if k == 1 and values[0] >= 0.0:
            return 0.0, top
    return None, top


@pytest.fixture(scope="module")
def example():
    vehicle = load_case().vehicle
    modes = free_free_modes(vehicle.structure, 3, 0)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    return vehicle, modes, aero


def _spinning(example, roll_rate, loops=None):
    vehicle, modes, aero = example
    flight = Flight(vehicle.flight.mach, vehicle.flight.speed, roll_rate)
    loops = dict(vehicle.control) if loops is None else loops
    return modes, build_pitch_yaw_model(modes, aero, flight, loops)


@pytest.mark.parametrize("roll_rate", [20.0, -20.0])
@pytest.mark.parametrize("qbar", [0.0, 6.0e4, 1.5e5])
@pytest.mark.parametrize("half", [True, False])
def test_whirl_onset_equals_the_per_point_search(example, roll_rate, qbar, half, monkeypatch):
    """Both paths (half-size complex, and the real fallback forced by refusing the form)
    give the former search's onsets to 1e-9 of the range (regression against that code).
    At 150 kPa, above the loop's flutter onset, bending-1's forward whirl is unstable
    without spin: onset 0."""
    if not half:
        monkeypatch.setattr(spin_whirl, "complex_half", lambda *a: None)
    modes, model = _spinning(example, roll_rate)
    G = spin_coupling(modes, roll_rate)
    onsets = 0
    for mode, w in enumerate(modes.bending_frequency, start=1):
        new = whirl_onset(model, G, roll_rate, mode, float(w), qbar)
        old, top = _reference_onset(model, G, roll_rate, mode, float(w), qbar)
        assert new.searched_to == top
        assert (new.roll_rate is None) == (old is None)
        if old is not None:
            onsets += 1
            assert new.roll_rate == pytest.approx(old, abs=1e-9 * top)
            assert new.roll_rate == 0.0 or (new.roll_rate > 0.0) == (roll_rate > 0.0)
    assert onsets >= 2  # the comparison compared onsets, not only "none found"
    if qbar == 1.5e5:
        assert (
            whirl_onset(model, G, roll_rate, 1, float(modes.bending_frequency[0]), qbar).roll_rate
            == 0.0
        )


def test_onset_with_different_loops_uses_the_real_model(example) -> None:
    """Pitch and yaw loops that differ: no half-size form; the real search still matches."""
    from dataclasses import replace

    vehicle = example[0]
    loops = dict(vehicle.control)
    loops["yaw"] = replace(loops["yaw"], gain=0.7 * loops["yaw"].gain)
    modes, model = _spinning(example, 20.0, loops)
    G = spin_coupling(modes, 20.0)
    w = float(modes.bending_frequency[0])
    new = whirl_onset(model, G, 20.0, 1, w, 6.0e4)
    old, top = _reference_onset(model, G, 20.0, 1, w, 6.0e4)
    assert old is not None and new.roll_rate == pytest.approx(old, abs=1e-9 * top)


@pytest.mark.parametrize("roll_rate", [15.0, -40.0])
def test_forward_whirl_root_equals_the_loop(example, roll_rate) -> None:
    _, model = _spinning(example, roll_rate)
    names = model.state_names
    for mode in (1, 2, 3):
        i_p, i_y = names.index(f"zeta_{mode}"), names.index(f"eta_{mode}")
        for q in (0.0, 3.0e4):
            A = model.state_matrix(q)
            assert forward_whirl_root(A, i_p, i_y, roll_rate) == _reference_root(
                A, i_p, i_y, roll_rate
            )
    # a matrix without complex roots has no whirl
    assert forward_whirl_root(np.diag([-1.0, -2.0]), 0, 1, 1.0) is None

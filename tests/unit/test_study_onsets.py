"""The study's onsets (exact pencils, no tracked sweep) against the sweep of ``run``.

Independent model: :func:`servoelastic.stability.analysis.analyse_channel`, the tracked
sweep whose sign changes are refined by brentq to ``QBAR_RTOL``: the two locate the same
crossings, so they agree to the sweep's stopping width ``4 * QBAR_RTOL`` relative.
"""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.aero.model import aerodynamics
from servoelastic.case.load import load_case
from servoelastic.model.build import channel_model
from servoelastic.stability import exact
from servoelastic.stability.analysis import analyse_channel
from servoelastic.stability.crossings import QBAR_RTOL
from servoelastic.structure.modes import free_free_modes
from servoelastic.study.onsets import lowest_onsets


@pytest.fixture(scope="module", params=[0.025, 0.045])
def pitch(request: pytest.FixtureRequest):
    vehicle = load_case(
        None,
        [
            "analysis.bending_modes=6",
            "analysis.torsion_modes=0",
            f"control.pitch.gain={request.param!r}",
        ],
    )
    assert vehicle.flight and vehicle.aerodynamics and vehicle.analysis.dynamic_pressure
    modes = free_free_modes(vehicle.structure, 6, 0)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    return channel_model(vehicle, modes, aero, "pitch"), vehicle.analysis.dynamic_pressure.values()


def test_exact_onsets_equal_the_sweeps(pitch) -> None:
    model, grid = pitch
    got = lowest_onsets(model, grid)
    swept = analyse_channel(model, grid)
    assert got.exact
    assert swept.flutter_onset is not None and swept.divergence_onset is not None
    assert got.flutter_dynamic_pressure == pytest.approx(
        swept.flutter_onset.dynamic_pressure, rel=4 * QBAR_RTOL
    )
    assert got.flutter_frequency_hz == pytest.approx(swept.flutter_onset.frequency_hz, rel=1e-8)
    assert got.divergence_dynamic_pressure == pytest.approx(
        swept.divergence_onset.dynamic_pressure, rel=1e-12
    )


def test_a_large_model_falls_back_to_the_sweep(pitch, monkeypatch: pytest.MonkeyPatch) -> None:
    model, grid = pitch
    monkeypatch.setattr(exact, "EXACT_MAX_STATES", 0)
    got = lowest_onsets(model, grid)
    swept = analyse_channel(model, grid)
    assert not got.exact
    assert swept.flutter_onset is not None and swept.divergence_onset is not None
    assert got.flutter_dynamic_pressure == swept.flutter_onset.dynamic_pressure
    assert got.divergence_dynamic_pressure == swept.divergence_onset.dynamic_pressure


def test_an_onset_above_the_range_is_none(pitch) -> None:
    model, grid = pitch
    swept = analyse_channel(model, grid)
    assert swept.flutter_onset is not None
    below = grid[grid < 0.5 * swept.flutter_onset.dynamic_pressure]
    got = lowest_onsets(model, below)
    assert got.flutter_dynamic_pressure is None and got.divergence_dynamic_pressure is None


def test_a_bad_grid_is_refused(pitch) -> None:
    model, _ = pitch
    with pytest.raises(ValueError, match="ascending"):
        lowest_onsets(model, np.array([1.0e5, 0.0]))

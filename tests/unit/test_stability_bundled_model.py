"""The stability core on the real bundled example's channel models.

Regression-style checks of properties, not of numbers: the loop's structural zero is found
exactly on the real model (docs/theory.md, "Structural zero roots"), the branches are named after
the modes, and
the gain study's cheap path agrees with the full analysis at every gain of the case.
"""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.model.channel import ChannelModel
from servoelastic.stability import find_instabilities, gain_study, sweep_roots


@pytest.fixture(scope="module")
def bundled() -> tuple[dict[str, ChannelModel], np.ndarray, tuple[float, ...]]:
    from servoelastic.aero.model import aerodynamics
    from servoelastic.case import load_case
    from servoelastic.model.build import channel_models
    from servoelastic.structure.modes import free_free_modes

    vehicle = load_case()
    analysis = vehicle.analysis
    modes = free_free_modes(vehicle.structure, analysis.bending_modes, analysis.torsion_modes)
    assert vehicle.aerodynamics is not None and vehicle.flight is not None
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    models = channel_models(vehicle, modes, aero)
    assert analysis.dynamic_pressure is not None
    q = np.linspace(analysis.dynamic_pressure.start, analysis.dynamic_pressure.stop, 81)
    gains = analysis.gain_sweep.values if analysis.gain_sweep is not None else ()
    return models, q, gains


def test_structural_zero_of_the_real_loop(bundled: tuple) -> None:
    """Every channel with a loop has exactly one structural zero (the actuator integrator
    behind the sensor's zero at s = 0), at its gain and with the loop open, labelled
    ``actuator``; every bending pair is named."""
    models, q, _ = bundled
    for model in models.values():
        if model.loop is None:
            continue
        for m in (model, model.with_gain(0.0)):
            sweep = sweep_roots(m, q)
            structural = np.flatnonzero(sweep.structural)
            assert structural.size == 1
            assert sweep.branch_labels[int(structural[0])].startswith("actuator")
            bending = {lab for lab in m.state_labels if lab.startswith("bending")}
            assert bending <= set(sweep.branch_labels)


def test_gain_study_matches_full_analysis_on_the_real_model(bundled: tuple) -> None:
    """The gain study's lowest onsets equal those of find_instabilities at each gain."""
    models, q, gains = bundled
    model = models["pitch"]
    if model.loop is None or not gains:
        pytest.skip("the bundled pitch channel has no loop or no gain sweep")
    study = gain_study(model, gains, q)
    for point in study.points:
        m = model.with_gain(point.gain)
        onsets = [i for i in find_instabilities(m, sweep_roots(m, q)) if i.onset]
        flutter = min((i.dynamic_pressure for i in onsets if i.kind == "flutter"), default=None)
        divergence = min(
            (i.dynamic_pressure for i in onsets if i.kind == "divergence"), default=None
        )
        for got, want in [
            (point.flutter_dynamic_pressure, flutter),
            (point.divergence_dynamic_pressure, divergence),
        ]:
            assert (got is None) == (want is None)
            if want is not None:
                assert got == pytest.approx(want, rel=1e-9, abs=1e-9)

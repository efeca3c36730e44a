"""Margins of the bundled example against the eigenvalue analysis of the same case.

Skipped until the model pipeline (structure, aerodynamics, model builder) is importable.
"""

import importlib.util
from dataclasses import replace

import numpy as np
import pytest

_NAMES = ("servoelastic.aero.model", "servoelastic.model.build", "servoelastic.structure.modes")
pytestmark = pytest.mark.skipif(
    not all(importlib.util.find_spec(n) is not None for n in _NAMES),
    reason="model pipeline (aero.model) not importable yet",
)


def _models(vehicle):
    """Modes and the channel models with a loop, through the CLI's own builder."""
    from servoelastic.cli.margins import build_loop_models
    from servoelastic.structure.modes import free_free_modes

    a = vehicle.analysis
    modes = free_free_modes(vehicle.structure, a.bending_modes, a.torsion_modes)
    return modes, build_loop_models(vehicle)


@pytest.fixture(scope="module")
def example():
    from servoelastic.case.load import load_case

    vehicle = load_case(None)
    modes, models = _models(vehicle)
    return vehicle, modes, models


def _eigen_unstable(model, qbar, factor=1.0):
    """Eigenvalue analysis of the case's own closed loop, A0 + qbar A1 at factor * gain;
    the fixed root at the origin (docs/theory.md, "Structural zero roots") is left out."""
    roots = np.linalg.eigvals(model.with_gain(factor * model.loop.gain).state_matrix(qbar))
    roots = roots[np.abs(roots) > 1e-6]
    return bool(np.max(roots.real) > 0.0)


def test_nyquist_verdict_equals_eigenvalues_over_the_whole_range(example):
    """Independent model: eigenvalues of the example's closed-loop A0 + qbar A1, across the
    case's own dynamic-pressure grid (analysis.dynamic_pressure, every 4th point and both
    ends, to keep the suite's run time down) and every channel with a loop (the yaw plane is
    skipped when it is the pitch plane mirrored with the same matrices)."""
    from servoelastic.margins.frequency_response import open_loop
    from servoelastic.margins.nyquist import nyquist

    vehicle, _, models = example
    full = vehicle.analysis.dynamic_pressure.values()
    grid = np.unique(np.concatenate([full[::4], full[-1:]]))
    for name, model in models.items():
        pitch = models.get("pitch")
        if name == "yaw" and pitch is not None and np.array_equal(model.A0, pitch.A0):
            continue
        for q in grid:
            result = nyquist(open_loop(model, q))
            assert not result.marginal, (name, q)
            assert result.stable == (not _eigen_unstable(model, q)), (name, q)


def test_gain_margin_equals_eigenvalue_gain_factor(example):
    """Independent model: bisection on the gain factor of the example's closed-loop
    eigenvalues at the operating dynamic pressure (same case, same qbar); the smallest
    upward gain margin of the pitch loop is that factor, to 1e-4 dB."""
    from servoelastic.margins.study import analyse_loop

    vehicle, _, models = example
    model = models["pitch"]
    q = vehicle.requirements.operating_dynamic_pressure
    analysis = analyse_loop(model, q)
    assert analysis.closed_loop_stable
    upward = [g.db for g in analysis.margins.gain_margins if g.db > 0]
    assert upward, "no upward gain margin at the operating point"
    lo, hi = 1.0, 10 ** (min(upward) / 20) * 4
    assert not _eigen_unstable(model, q, lo) and _eigen_unstable(model, q, hi)
    for _ in range(60):
        mid = np.sqrt(lo * hi)
        lo, hi = (mid, hi) if not _eigen_unstable(model, q, mid) else (lo, mid)
    assert 20 * np.log10(np.sqrt(lo * hi)) == pytest.approx(min(upward), abs=1e-4)


def test_notch_turns_first_bending_mode_from_phase_to_gain_stabilised(example):
    """Design check (issue 6, item 5) on the bundled example at its operating dynamic
    pressure. |L| is linear in the gain, so the gain is first raised (factor exact) until the
    first bending resonance peaks at +6 dB: phase-stabilised. A notch compensator at the
    first bending frequency (depth z_z/z_p = 0.04, -28 dB) at that same gain brings the peak
    below 0 dB (gain-stabilised) and lowers it by at least 10 dB (some of the notch's depth
    is spent on the modal frequency shift between the structural and the loop's pole)."""
    from servoelastic.margins.study import analyse_loop
    from servoelastic.margins.synthetic import notch
    from servoelastic.vehicle import TransferFunction

    vehicle, modes, models = example
    q = vehicle.requirements.operating_dynamic_pressure
    nominal = models["pitch"]
    b1 = next(m for m in analyse_loop(nominal, q).margins.modes if m.branch == "bending-1")
    gain = nominal.loop.gain * 10 ** ((6.0 - b1.peak_db) / 20)
    before = next(
        m for m in analyse_loop(nominal.with_gain(gain), q).margins.modes if m.branch == "bending-1"
    )
    assert before.kind == "phase" and before.peak_db == pytest.approx(6.0, abs=1e-6)
    w1 = float(modes.bending_frequency[0])
    num, den = notch(w1, depth_damping=0.02, width_damping=0.5)
    loop = replace(vehicle.control["pitch"], gain=gain, compensator=(TransferFunction(num, den),))
    _, notched = _models(replace(vehicle, control={**vehicle.control, "pitch": loop}))
    after = next(
        m for m in analyse_loop(notched["pitch"], q).margins.modes if m.branch == "bending-1"
    )
    assert after.kind == "gain" and after.peak_db < 0.0
    assert before.peak_db - after.peak_db > 10.0

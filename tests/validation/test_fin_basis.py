"""The reduced coupled fin basis, ``plate.coupled_modes`` (docs/fins.md, "Reduced coupled
basis"), against the full coupling of every ``plate.modes`` mode.

The reference is independent of the reduction: the same coupled model with all eight modes
as states (the full basis, itself checked in tests/validation/test_fin_coupled.py). The
vehicle is the bench case of ``benchmarks/bench_fins.py`` (the bundled example with the
3.2 mm G10-like plate on its tail fin set, coupled). Tolerances are the measured offsets of
``python benchmarks/bench_fins.py --modes 8 --repeats 1 --no-coupled --basis`` with a
margin, and they are what docs/fins.md quotes: at ``coupled_modes = 6`` the lowest flutter
onsets within 3e-3 (measured 4.9e-4 in pitch, 9.0e-4 in roll), their frequencies within 1e-3
(measured 1.5e-4), the free-flight divergence within 1e-2 (measured 4.4e-3). The restrained
divergence keeps every mode (zero frequency: no inertia, the residual modes' stiffness and
aerodynamic stiffness stay), so it is the full basis' to round-off. Two modes are not
enough: the roll channel's fin flutter is then 4 % off, outside the tolerance.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from servoelastic.aero.model import aerodynamics
from servoelastic.case import load_case
from servoelastic.model.build import channel_model
from servoelastic.stability.crossings import find_instabilities
from servoelastic.stability.restrained import restrained_divergence
from servoelastic.stability.sweep import sweep_roots
from servoelastic.structure.modes import free_free_modes
from servoelastic.vehicle import Vehicle
from servoelastic.vehicle.fins import FinPlate

FLUTTER_RTOL, FREQUENCY_RTOL, DIVERGENCE_RTOL = 3e-3, 1e-3, 1e-2


def vehicle(coupled_modes: int | None, **options: object) -> Vehicle:
    example = load_case(None)
    aero = example.aerodynamics
    assert aero is not None
    options = {"damping_ratio": 0.02, "modes": 8, "coupled": True, **options}
    plate = FinPlate.isotropic(
        0.0032,
        18.6e9,
        0.12,
        1850.0,
        coupled_modes=coupled_modes,
        **options,  # type: ignore[arg-type]
    )
    sets = tuple(replace(fs, plate=plate) for fs in aero.fin_sets)
    return replace(example, aerodynamics=replace(aero, fin_sets=sets))


@pytest.fixture(scope="module")
def body():
    example = load_case(None)
    modes = free_free_modes(example.structure, 5, 2)
    assert example.aerodynamics is not None and example.flight is not None
    return modes, aerodynamics(example.aerodynamics, example.flight, modes.cg_station)


def lowest(v: Vehicle, body, channel: str):
    modes, aero = body
    model = channel_model(v, modes, aero, channel)
    found = find_instabilities(model, sweep_roots(model, v.analysis.dynamic_pressure.values()))
    flutter = next(i for i in found if i.kind == "flutter" and i.onset)
    divergence = next((i for i in found if i.kind == "divergence" and i.onset), None)
    return model, flutter, divergence


@pytest.fixture(scope="module")
def full(body):
    return {c: lowest(vehicle(None), body, c) for c in ("pitch", "roll")}


def test_all_modes_coupled_is_the_full_basis(body) -> None:
    modes, aero = body
    for channel in ("pitch", "roll"):
        a = channel_model(vehicle(None), modes, aero, channel)
        b = channel_model(vehicle(8), modes, aero, channel)
        assert np.array_equal(a.A0, b.A0) and np.array_equal(a.A1, b.A1)
        assert a.state_names == b.state_names


def test_six_coupled_modes_give_the_full_onsets(body, full) -> None:
    for channel in ("pitch", "roll"):
        model, flutter, divergence = lowest(vehicle(6), body, channel)
        ref_model, ref_flutter, ref_divergence = full[channel]
        assert model.n_states == ref_model.n_states - 4  # two modes, two states each
        assert not any("chordwise-3" in name for name in model.state_names)
        assert flutter.branch == ref_flutter.branch
        assert flutter.dynamic_pressure == pytest.approx(
            ref_flutter.dynamic_pressure, rel=FLUTTER_RTOL
        )
        assert flutter.frequency_hz == pytest.approx(ref_flutter.frequency_hz, rel=FREQUENCY_RTOL)
        assert (divergence is None) == (ref_divergence is None)
        if divergence is not None and ref_divergence is not None:
            assert divergence.dynamic_pressure == pytest.approx(
                ref_divergence.dynamic_pressure, rel=DIVERGENCE_RTOL
            )


def test_the_restrained_problem_keeps_every_mode(body, full) -> None:
    """Zero frequency: the restrained divergence of two coupled modes is the full one's."""
    modes, aero = body
    reference = restrained_divergence(full["pitch"][0])
    reduced = channel_model(vehicle(2), modes, aero, "pitch")
    assert reference is not None
    assert restrained_divergence(reduced) == pytest.approx(reference, rel=1e-10)
    assert reduced.n_states == full["pitch"][0].n_states - 12


def test_two_modes_are_not_enough(body, full) -> None:
    """The issue's warning: the roll channel's fin flutter with two modes is off by more
    than the tolerance (measured 4 %)."""
    _, flutter, _ = lowest(vehicle(2), body, "roll")
    reference = full["roll"][1].dynamic_pressure
    assert abs(flutter.dynamic_pressure / reference - 1.0) > FLUTTER_RTOL


def test_a_hinged_control_fin_needs_its_rotation_mode_among_the_coupled(body) -> None:
    """On a 300 N m/rad actuator the hinged fin's rotation mode is its second: one coupled
    mode loses the command (refused, naming coupled_modes), two keep it."""
    modes, aero = body
    options = {"root": "hinged", "actuator_stiffness": 300.0, "hinge_inertia": 1e-5}
    with pytest.raises(ValueError, match=r"fin_set\[0\]\.plate\.coupled_modes = 1: the hinged"):
        channel_model(vehicle(1, **options), modes, aero, "pitch")
    kept = channel_model(vehicle(2, **options), modes, aero, "pitch")
    assert "fin-tail-rotation-1" in kept.state_names

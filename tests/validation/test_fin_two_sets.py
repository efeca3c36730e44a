"""Two flexible fin sets coupled in one channel (model/fin_coupling.py stacks each set's
modes after the last one's): a second set whose plate is 1e3 times stiffer gives the onsets
of the same vehicle with that set's plate uncoupled (rigid in the channel models), as one
very stiff set gives the rigid-fin results (tests/validation/test_fin_coupled.py). The
stiff plate's quasi-static deflection scales as 1/E, so the static onsets (divergence) move
most: measured 1.3e-3 (pitch) and 3.1e-3 (roll) at E x 1e3, 1.3e-4 in pitch at 1e4; the
flutter onsets within 2.2e-7. Tolerances: 5e-3 on a divergence, 1e-6 on a flutter. Stiffer
than 1e3 the 1 mm canard's modes (tens of kHz) spoil the sweep's conditioning (at 1e5 the
onsets are lost), so 1e3 it is. A second set's modes written over the first's, or its
states misplaced, changes the onsets by far more; its states are named after their own
set and follow the first set's.

The vehicle: the bundled example with its tail fins on a 1 mm plate (E 18.6 GPa, 6 modes)
and a small forward set (``canard``, four 0.15 m panels at 1.2 m, not a control surface)
on a 1 mm plate of its own, 4 modes.
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from servoelastic.aero.model import aerodynamics
from servoelastic.case import load_case
from servoelastic.model.build import channel_model
from servoelastic.stability.crossings import find_instabilities
from servoelastic.stability.sweep import sweep_roots
from servoelastic.structure.modes import free_free_modes
from servoelastic.vehicle.fins import FinPlate


def _plate(modes: int, factor: float = 1.0, coupled: bool = True) -> FinPlate:
    return FinPlate.isotropic(
        0.001, 18.6e9 * factor, 0.12, 1850.0, modes=modes, coupled=coupled, damping_ratio=0.02
    )


def _vehicle(canard: FinPlate):
    vehicle = load_case(None)
    aero = vehicle.aerodynamics
    assert aero is not None
    tail = replace(aero.fin_sets[0], plate=_plate(6))
    forward = replace(
        aero.fin_sets[0], name="canard", root_leading_edge=1.2, root_chord=0.2, tip_chord=0.1,
        span=0.15, tip_leading_edge_offset=0.1, control=(), plate=canard,
    )  # fmt: skip
    return replace(vehicle, aerodynamics=replace(aero, fin_sets=(tail, forward)))


@pytest.mark.parametrize("channel", ["pitch", "roll"])
def test_a_very_stiff_second_set_is_the_uncoupled_one(channel: str) -> None:
    results = []
    for canard in (_plate(4, 1e3), _plate(4, coupled=False)):
        vehicle = _vehicle(canard)
        assert vehicle.aerodynamics is not None and vehicle.flight is not None
        modes = free_free_modes(vehicle.structure, 4, 2)
        aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
        model = channel_model(vehicle, modes, aero, channel)
        grid = vehicle.analysis.dynamic_pressure.values()
        found = find_instabilities(model, sweep_roots(model, grid))
        results.append((model, [(i.kind, i.dynamic_pressure) for i in found if i.onset]))
    (stiff, with_stiff), (rigid, without) = results
    n_rigid = len(rigid.state_names)
    assert len(stiff.state_names) == n_rigid + 2 * 4
    assert sum(name.startswith("fin-tail-") for name in rigid.state_names) == 2 * 6
    assert sum(name.startswith("fin-canard-") for name in stiff.state_names) == 2 * 4
    # each set's states one block, the second right after the first (loop states follow)
    tail = [i for i, name in enumerate(stiff.state_names) if name.startswith("fin-tail-")]
    forward = [i for i, name in enumerate(stiff.state_names) if name.startswith("fin-canard-")]
    assert tail == list(range(tail[0], tail[0] + 12))
    assert forward == list(range(tail[-1] + 1, tail[-1] + 9))
    assert without, "the case must have an onset to compare"
    assert [k for k, _ in with_stiff] == [k for k, _ in without]
    for (kind, q1), (_, q0) in zip(with_stiff, without, strict=True):
        assert q1 == pytest.approx(q0, rel=5e-3 if kind == "divergence" else 1e-6), kind

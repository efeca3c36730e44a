"""A study sample's channel models, built with what the samples before it left (the pitch
plane's aerodynamic matrix, the roll model), equal ``channel_model`` built afresh, to the
bit; a sample that changes what they depend on gets them computed again.

Independent computation: :func:`servoelastic.model.build.channel_model` on the sample's own
modes and aerodynamics, nothing reused.
"""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from servoelastic.case.load import bundled_case_path, load_case, load_case_document, read_toml
from servoelastic.model.build import channel_model
from servoelastic.study.evaluate import _model
from servoelastic.study.reuse import Reuse, channel_names, nominal_reuse

FAST = ["analysis.dynamic_pressure.points=41"]
DOCUMENT = read_toml(bundled_case_path())
NOMINAL = [float(v) for v in DOCUMENT["structure"]["bending_stiffness"]]


def _vehicle(*sets: str):
    return load_case_document(DOCUMENT, "example", [*FAST, *sets])


def _factor(gain: float, factor: float) -> list[str]:
    table = [v * factor for v in NOMINAL]
    return [f"control.pitch.gain={gain!r}", f"structure.bending_stiffness={table!r}"]


def _same(a, b) -> bool:
    arrays = ["A0", "A1"]
    if not all(np.array_equal(getattr(a, k), getattr(b, k)) for k in arrays):
        return False
    if (a.loop is None) != (b.loop is None):
        return False
    if a.loop is None:
        return True
    return all(np.array_equal(getattr(a.loop, k), getattr(b.loop, k)) for k in [*arrays, "B", "C"])


def _models(vehicle, shared: Reuse):
    analysis = vehicle.analysis
    modes = shared.get_modes(vehicle.structure, analysis.bending_modes, analysis.torsion_modes)
    from servoelastic.aero.model import aerodynamics

    aero_key = pickle.dumps((vehicle.aerodynamics, vehicle.flight, modes.cg_station))
    aero = shared.get_aero(
        aero_key, lambda: aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    )
    for name in channel_names(vehicle, modes):
        got = _model(vehicle, modes, aero, aero_key, name, shared)
        assert _same(got, channel_model(vehicle, modes, aero, name)), name


def _run(sequence):
    shared = nominal_reuse(load_case(None, FAST))
    hits = []
    for sets in sequence:
        before = dict(shared.hits)
        _models(_vehicle(*sets), shared)
        hits.append({k: shared.hits[k] - before.get(k, 0) for k in shared.hits})
    return hits


def test_gain_and_stiffness_factor_samples_reuse_both() -> None:
    hits = _run([_factor(0.02, 1.0), _factor(0.03, 0.95), _factor(0.01, 1.1)])
    # the first builds them, every later one reuses both (shapes, CG, aerodynamics and the
    # torsion modes are the nominal case's); yaw (built here, though a study takes pitch's
    # numbers for it) takes pitch's matrix in every sample
    assert [h["pitch_aero_matrix"] for h in hits] == [1, 2, 2]
    assert [h["roll_model"] for h in hits] == [0, 1, 1]


def _table(key: str, factors) -> str:
    section, name = key.split(".")
    values = [float(v) * f for v, f in zip(DOCUMENT[section][name], factors, strict=False)]
    return f"{key}={values!r}"


TAPER = [0.9 + 0.05 * k for k in range(len(NOMINAL))]


@pytest.mark.parametrize(
    ("change", "pitch_aero", "roll"),
    [
        # the shapes change (a table not scaled by one factor): pitch's matrix again, roll kept
        ([_table("structure.bending_stiffness", TAPER)], 0, 1),
        # the roll loop: roll again, pitch's matrix kept
        (["control.roll.gain=-0.02"], 1, 0),
        # the torsion modes: roll again
        ([_table("structure.torsional_stiffness", [1.2] * 20)], 1, 0),
        # the CG and the mass properties: both again
        ([_table("structure.mass_per_length", [1.1] * 20)], 0, 0),
        # the flight (speed): the aerodynamics, both again
        (["flight.speed=1450.0"], 0, 0),
    ],
)
def test_a_change_of_their_inputs_computes_them_again(change, pitch_aero, roll) -> None:
    hits = _run([_factor(0.02, 1.0), change])
    assert hits[1]["pitch_aero_matrix"] == 1 + pitch_aero  # 1: yaw takes pitch's
    assert hits[1]["roll_model"] == roll


def test_a_roll_inertia_change_without_torsion_modes_builds_roll_again() -> None:
    """With no torsion modes the roll model's only structural input is the total roll
    inertia (the rigid ``p`` equation): a sample that scales the roll-inertia table must not
    reuse the previous roll model (``_models`` checks each against one built afresh)."""
    rigid = ["analysis.torsion_modes=0"]
    hits = _run(
        [
            [*rigid, *_factor(0.02, 1.0)],
            [*rigid, _table("structure.roll_inertia_per_length", [1.1] * 20)],
        ]
    )
    assert hits[1]["roll_model"] == 0

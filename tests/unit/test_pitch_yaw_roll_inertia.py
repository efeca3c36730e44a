"""A spinning vehicle needs a positive roll inertia (``model/pitch_yaw.py``): a zero one is
refused naming ``flight.roll_rate`` and the tables to fill, not built as a spinning body
without gyroscopic stiffness (``P = I_x p / I_y = 0``). Found by
``benchmarks/code_mutants.py``: ``> 0`` read as ``>= 0`` passed the spin tests."""

from __future__ import annotations

from dataclasses import replace

import pytest

from servoelastic.case import load_case
from servoelastic.model.pitch_yaw import build_pitch_yaw_model
from servoelastic.structure.modes import free_free_modes


def test_a_zero_roll_inertia_is_refused_and_a_positive_one_builds() -> None:
    vehicle = load_case(None)
    modes = free_free_modes(vehicle.structure, 2, 0)
    flight = replace(vehicle.flight, roll_rate=20.0)
    with pytest.raises(ValueError, match=r"flight\.roll_rate = 20\.0: .*roll inertia"):
        build_pitch_yaw_model(replace(modes, roll_inertia=0.0), None, flight)
    model = build_pitch_yaw_model(replace(modes, roll_inertia=1e-9), None, flight)
    assert model.channel == "pitch_yaw"

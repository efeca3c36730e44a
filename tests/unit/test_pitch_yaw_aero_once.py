"""The coupled ``pitch_yaw`` channel builds its aerodynamic matrix once for both planes
(``model/pitch_yaw.py``): the yaw plane's is the pitch plane's (the same shapes, the same
aerodynamics and speed), and the model is, to the bit, the one whose planes each compute
their own."""

from __future__ import annotations

import numpy as np

from servoelastic.aero.model import aerodynamics
from servoelastic.case import load_case
from servoelastic.model import pitch, pitch_yaw
from servoelastic.model.build import channel_model
from servoelastic.structure.modes import free_free_modes


def test_one_aero_matrix_for_both_planes(monkeypatch) -> None:
    vehicle = load_case(None, ["flight.roll_rate=20"])
    modes = free_free_modes(vehicle.structure, 3, 0)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    model = channel_model(vehicle, modes, aero, "pitch_yaw")
    assert model.loop is not None

    calls = []
    original = pitch.pitch_aero_matrix

    def counted(*args):
        calls.append(args)
        return original(*args)

    monkeypatch.setattr(pitch_yaw, "pitch_aero_matrix", counted)
    monkeypatch.setattr(pitch, "pitch_aero_matrix", counted)
    again = channel_model(vehicle, modes, aero, "pitch_yaw")
    assert len(calls) == 1
    np.testing.assert_array_equal(again.A0, model.A0)

    # each plane computing its own (pitch_airframe without aero_matrix): the same bits
    plain = pitch.pitch_airframe
    monkeypatch.setattr(
        pitch_yaw, "pitch_airframe", lambda *a, aero_matrix=None, **k: plain(*a, **k)
    )
    separate = channel_model(vehicle, modes, aero, "pitch_yaw")
    assert len(calls) == 1 + 3  # the shared one (unused here) and one per plane
    assert separate.loop is not None
    for name in ("A0", "A1"):
        np.testing.assert_array_equal(getattr(separate, name), getattr(model, name))
    for name in ("A0", "A1", "B", "C"):
        np.testing.assert_array_equal(getattr(separate.loop, name), getattr(model.loop, name))


def test_no_shared_matrix_at_zero_speed() -> None:
    """At zero speed the shared matrix is not computed (its rate terms divide by the speed):
    the pitch model's own error, naming the speed in m/s, and no division warning before it."""
    import dataclasses
    import warnings

    import pytest

    vehicle = load_case(None, ["flight.roll_rate=20"])
    modes = free_free_modes(vehicle.structure, 3, 0)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    still = dataclasses.replace(vehicle.flight, speed=0.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a division by zero would raise RuntimeWarning
        with pytest.raises(ValueError, match=r"speed = 0\.0: the flight speed must be positive"):
            pitch_yaw.pitch_yaw_airframe(modes, aero, still)

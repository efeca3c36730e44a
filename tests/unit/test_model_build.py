"""Channel selection, export and pole labelling (servoelastic.model.build/export/poles),
end to end through the structure and aerodynamics stages."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import control
import numpy as np
import pytest
from test_model_support import seed_loop, tail_aero, uniform_vehicle

from servoelastic.case import load_case
from servoelastic.model.build import build_yaw_model, channel_models
from servoelastic.model.export import save_npz, statespace_matrices, to_statespace
from servoelastic.model.pitch import build_pitch_model, pitch_aero_matrix
from servoelastic.model.poles import channel_poles
from servoelastic.vehicle import Flight

CASE = Path(__file__).parents[1] / "data" / "model_basic.toml"
FLIGHT = Flight(mach=2.0, speed=600.0)


@pytest.fixture(scope="module")
def pipeline():  # type: ignore[no-untyped-def]
    from servoelastic.aero import model as aero_model
    from servoelastic.structure.modes import free_free_modes

    vehicle = load_case(CASE)
    modes = free_free_modes(vehicle.structure, 3, 1)
    assert vehicle.aerodynamics is not None and vehicle.flight is not None
    aero = aero_model.aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    return vehicle, modes, aero


def test_end_to_end_channels(pipeline) -> None:  # type: ignore[no-untyped-def]
    vehicle, modes, aero = pipeline
    models = channel_models(vehicle, modes, aero)
    assert list(models) == ["pitch", "yaw", "roll"]
    names = ("alpha", "q", "zeta_1", "zeta_2", "zeta_3", "zeta_dot_1", "zeta_dot_2")
    assert models["pitch"].state_names[:7] == names
    assert models["yaw"].mirrored_from == "pitch"
    assert models["roll"].state_names[:3] == ("p", "gamma_1", "gamma_dot_1")
    assert models["pitch"].loop is not None and models["pitch"].loop.gain == 0.025
    assert models["roll"].loop is not None and models["roll"].loop.gain == -0.025


def test_our_quadrature_reproduces_the_aero_stage_table1_sums(pipeline) -> None:  # type: ignore[no-untyped-def]
    """Two independent integrations of the same l(s) and point lifts: the aero stage's
    L_alpha, M_alpha, I_alpha (x = s_cg - s) against our node-split Gauss rule (1e-10)."""
    _, modes, aero = pipeline
    Q = pitch_aero_matrix(modes, aero, FLIGHT.speed)
    assert Q[0, 0] == pytest.approx(aero.normal_force_slope, rel=1e-10)
    assert -Q[1, 0] == pytest.approx(aero.M_alpha, rel=1e-10, abs=1e-12)
    assert Q[1, 1] * FLIGHT.speed == pytest.approx(aero.I_alpha, rel=1e-10)


def test_channel_selection() -> None:
    vehicle = load_case(CASE, ["control.enabled=false", "analysis.torsion_modes=0"])
    modes = uniform_vehicle(2)
    models = channel_models(vehicle, modes, tail_aero(modes.cg_station))
    assert list(models) == ["pitch", "yaw"]  # no torsion modes, no roll loop: no roll
    assert all(m.loop is None for m in models.values())
    # a roll loop alone brings the roll channel (rigid roll without torsion modes)
    vehicle = load_case(CASE, ["analysis.torsion_modes=0"])
    models = channel_models(vehicle, modes, tail_aero(modes.cg_station))
    assert models["roll"].state_names[0] == "p" and models["roll"].loop is not None
    with pytest.raises(ValueError, match="flight"):
        channel_models(replace(vehicle, flight=None), modes, None)


def test_statespace_export_has_names_and_the_same_poles(tmp_path: Path) -> None:
    modes = uniform_vehicle(2)
    model = build_pitch_model(modes, tail_aero(modes.cg_station), FLIGHT, seed_loop())
    qbar = 3e5
    closed = to_statespace(model, qbar)
    assert isinstance(closed, control.StateSpace)
    assert closed.state_labels == list(model.state_names)
    assert closed.input_labels == ["reference"] and closed.output_labels == ["sensed_rate"]
    assert np.allclose(closed.A, model.state_matrix(qbar))
    opened = to_statespace(model, qbar, closed_loop=False)
    assert opened.input_labels == ["actuator_command"]
    # closing the exported open loop by python-control gives the exported closed loop
    fed = control.feedback(opened, 0.025, sign=+1)
    assert np.allclose(np.sort_complex(fed.poles()), np.sort_complex(closed.poles()))
    no_loop = statespace_matrices(build_pitch_model(modes, None, FLIGHT), qbar)
    assert no_loop["B"].shape == (6, 0) and no_loop["inputs"] == []

    target = save_npz(tmp_path / "m.npz", {"pitch": model}, qbar)
    with np.load(target) as data:
        assert float(data["dynamic_pressure"]) == qbar
        assert np.array_equal(data["pitch/A"], model.state_matrix(qbar))
        assert np.array_equal(data["pitch/open_A1"], model.loop.A1)  # type: ignore[union-attr]
        assert list(data["pitch/state_labels"]) == list(model.state_labels)
    with pytest.raises(ValueError, match="dynamic_pressure"):
        save_npz(tmp_path / "bad.npz", {"pitch": model}, -1.0)
    assert not (tmp_path / "bad.npz").exists()


def test_pole_labels_follow_the_states() -> None:
    """At qbar = 0 the blocks decouple from the structure: each bending pair is labelled
    with its mode, the actuator's and sensor's roots with their blocks."""
    modes = uniform_vehicle(3)
    model = build_yaw_model(modes, tail_aero(modes.cg_station), FLIGHT, seed_loop("yaw"))
    poles = channel_poles(model, 0.0)
    assert len(poles) == model.n_states
    for i, w in enumerate(modes.bending_frequency, start=1):
        pair = [p for p in poles if abs(abs(p.imag) - w * np.sqrt(1 - 0.02**2)) < 1e-6 * w]
        assert len(pair) == 2 and {p.label for p in pair} == {f"bending-{i}"}
        # the damped frequency |Im lambda| / 2 pi, as in roots.csv and results.json
        assert pair[0].frequency_hz == pytest.approx(w * np.sqrt(1 - 0.02**2) / (2 * np.pi))
        assert pair[0].frequency_hz < w / (2 * np.pi) * (1 - 1e-5)
        assert pair[0].damping_ratio == pytest.approx(0.02)
    (act,) = [p for p in poles if abs(p.real + 500.0) < 1e-6]
    assert act.label == "actuator"
    sensor = [p for p in poles if abs(abs(complex(p.real, p.imag)) - 60.0) < 1e-6]
    assert len(sensor) == 2 and {p.label for p in sensor} == {"sensor"}
    assert sum(poles[0].participation.values()) == pytest.approx(1.0)

"""Validation of the loop closure against python-control, and of the structural zero root
of the paper's separated actuator and sensor (docs/theory.md, "Structural zero roots")."""

from __future__ import annotations

import sys
from pathlib import Path

import control
import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

sys.path.insert(0, str(Path(__file__).parents[1] / "unit"))
from test_model_support import (
    SEED_ACTUATOR,
    SEED_SENSOR,
    seed_loop,
    tail_aero,
    uniform_vehicle,
)

from servoelastic.control.transfer import cancel_common_roots, multiply
from servoelastic.model.pitch import build_pitch_model, pitch_airframe
from servoelastic.model.roll import build_roll_model, roll_airframe
from servoelastic.vehicle import ControlLoop, Flight, TransferFunction

FLIGHT = Flight(mach=2.0, speed=600.0)
LEAD = TransferFunction((0.05, 1.0), (0.01, 1.0))
NOTCH = TransferFunction((1 / 90000, 0.0, 1.0), (1 / 90000, 0.3 / 300, 1.0))


def matched_error(a: np.ndarray, b: np.ndarray) -> float:
    """Largest |a_k - b_k| / max(|b_k|, 1) over the best one-to-one matching."""
    cost = np.abs(a[:, None] - b[None, :]) / np.maximum(np.abs(b[None, :]), 1.0)
    rows, cols = linear_sum_assignment(cost)
    return float(cost[rows, cols].max())


def interconnected(channel: str, qbar: float, loop: ControlLoop):  # type: ignore[no-untyped-def]
    """The closed loop built by python-control from separate blocks: the open airframe
    (input delta, output the sensed rate y), the actuator, sensor and compensators as
    transfer functions, and the summing junction u = gain*(e + z)."""
    modes = uniform_vehicle(3, torsion_modes=2)
    aero = tail_aero(modes.cg_station)
    build = pitch_airframe if channel == "pitch" else roll_airframe
    frame = build(modes, aero, FLIGHT.speed, loop.sensor_station)
    airframe = control.ss(frame.A0 + qbar * frame.A1, qbar * frame.control[:, None],
                          frame.sensor_row[None, :], 0.0, inputs="delta", outputs="y",
                          name="airframe")  # fmt: skip

    def tf(t: TransferFunction, u: str, y: str, name: str):  # type: ignore[no-untyped-def]
        return control.tf(list(t.numerator), list(t.denominator), inputs=u, outputs=y,
                          name=name)  # fmt: skip

    blocks = [airframe, tf(loop.actuator, "u", "delta", "actuator")]
    signals = ["y", *(f"c{k}" for k in range(len(loop.compensator))), "z"]
    blocks.append(tf(loop.sensor, "y", signals[1], "sensor"))
    for k, comp in enumerate(loop.compensator):
        blocks.append(tf(comp, signals[k + 1], signals[k + 2], f"comp{k}"))
    junction = control.summing_junction(inputs=["e", "z"], output="v", name="sum")
    gain = control.ss([], [], [], [[loop.gain]], inputs="v", outputs="u", name="gain")
    closed = control.interconnect([*blocks, junction, gain], inputs="e", outputs="y")
    return closed, modes, aero


@pytest.mark.parametrize("channel", ["pitch", "roll"])
@pytest.mark.parametrize("compensator", [(), (LEAD, NOTCH)])
def test_closed_loop_poles_equal_python_control_interconnect(
    channel: str, compensator: tuple[TransferFunction, ...]
) -> None:
    """Independent model: python-control ``interconnect`` of the open airframe with the
    actuator, sensor and compensator blocks (its own realisations) and the summing junction.
    The two state matrices are similar, so the poles agree to eigenvalue round-off:
    1e-9 relative (the brief's tolerance)."""
    loop = seed_loop(channel, gain=0.4, compensator=compensator)
    qbar = 2.5e5
    closed, modes, aero = interconnected(channel, qbar, loop)
    build = build_pitch_model if channel == "pitch" else build_roll_model
    model = build(modes, aero, FLIGHT, loop)
    ours = np.linalg.eigvals(model.state_matrix(qbar))
    theirs = np.linalg.eigvals(closed.A)
    assert ours.size == theirs.size
    assert matched_error(ours, theirs) < 1e-9
    # python-control feedback of the open loop (broken at the actuator command) agrees too
    assert model.loop is not None
    open_loop = control.ss(model.loop.A0 + qbar * model.loop.A1, model.loop.B, model.loop.C, 0)
    fed_back = control.feedback(open_loop, loop.gain, sign=+1)
    assert matched_error(ours, np.linalg.eigvals(fed_back.A)) < 1e-9


def test_separated_seed_loop_keeps_a_root_at_zero_for_every_dynamic_pressure() -> None:
    """docs/theory.md, "Structural zero roots": G1 = 1/(s(1 + 0.002 s)) and H = 0.13 s/(...)
    realised as two
    blocks in series keep the actuator's pole at s = 0 as an exact closed-loop root (a
    steady turn held by a constant deflection) at every qbar; the same loop written as the
    cancelled product G1 H (one block, sensor 1) has no root there. 'Zero' is below
    1e-7 rad/s (eigenvalue round-off of a matrix of norm ~1e6 is ~1e-10 of it), against a
    smallest genuine root above 1e-2 rad/s at the sampled qbar; the remaining roots of
    both agree to 1e-7."""
    modes = uniform_vehicle(3)
    aero = tail_aero(modes.cg_station)
    separated = build_pitch_model(modes, aero, FLIGHT, seed_loop())
    cancelled_tf = cancel_common_roots(multiply(SEED_ACTUATOR, SEED_SENSOR))
    cancelled = build_pitch_model(
        modes, aero, FLIGHT,
        ControlLoop("pitch", 0.025, cancelled_tf, TransferFunction((1.0,), (1.0,)), 1.0),
    )  # fmt: skip
    assert cancelled.n_states == separated.n_states - 1
    for qbar in np.linspace(0.0, 1.2e6, 7):
        A = separated.state_matrix(qbar)
        ours = np.linalg.eigvals(A)
        assert np.sum(np.abs(ours) < 1e-7) == (3 if qbar == 0 else 1)
        if qbar > 0:
            B = cancelled.state_matrix(qbar)
            assert np.min(np.abs(np.linalg.eigvals(B))) > 1e-2
            # the other roots are the same: the cancelled mode is the only difference
            rest = ours[np.abs(ours) >= 1e-7]
            assert matched_error(rest, np.linalg.eigvals(B)) < 1e-7

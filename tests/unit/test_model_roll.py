"""Unit tests of the roll channel (servoelastic.model.roll)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from test_model_support import seed_loop, tail_aero, uniform_vehicle

from servoelastic.model.roll import build_roll_model, roll_airframe
from servoelastic.vehicle import Flight

FLIGHT = Flight(mach=2.0, speed=600.0)


def test_no_aerodynamics_gives_the_torsion_poles_and_a_free_roll() -> None:
    """Exact: without aerodynamics each torsion mode is gamma'' + 2 nu W gamma' + W^2 gamma
    = 0 (roots -nu W +/- i W sqrt(1 - nu^2)); p' = 0 gives a root at zero. 1e-10 relative."""
    modes = uniform_vehicle(0, torsion_modes=3)
    model = build_roll_model(modes, None, FLIGHT)
    assert model.state_names == ("p", "gamma_1", "gamma_2", "gamma_3", "gamma_dot_1",
                                 "gamma_dot_2", "gamma_dot_3")  # fmt: skip
    assert model.state_labels[0] == "rigid" and model.state_labels[1] == "torsion-1"
    W, nu = modes.torsion_frequency, 0.03
    want = np.concatenate([-nu * W + 1j * W * np.sqrt(1 - nu**2),
                           -nu * W - 1j * W * np.sqrt(1 - nu**2), [0.0]])  # fmt: skip
    for qbar in (0.0, 5e5):  # no aerodynamics: qbar changes nothing
        got = np.linalg.eigvals(model.state_matrix(qbar))
        assert np.allclose(np.sort_complex(got), np.sort_complex(want), rtol=1e-10, atol=1e-10)


def test_rigid_roll_damping_root() -> None:
    """Exact: a rigid vehicle rolls as I_x p' = -(qbar D/u) p, one root at
    -(qbar D / u)/I_x (the roll damping qbar D/u over I_x; docs/theory.md, "Equations of motion:
    roll")."""
    modes = uniform_vehicle(0)
    aero = tail_aero(modes.cg_station, damping=0.004)
    model = build_roll_model(modes, aero, FLIGHT)
    qbar = 3e5
    (root,) = np.linalg.eigvals(model.state_matrix(qbar))
    assert root == pytest.approx(-(qbar * 0.004 / FLIGHT.speed) / modes.roll_inertia, rel=1e-13)


def test_local_roll_rate_damps_twist_and_aileron_drives_modes() -> None:
    """docs/theory.md, "Roll aerodynamics": the fin sees p + sum theta_i(s_j) gamma_dot_i; the
    damping moment
    acts on p and through theta_i(s_j) on each mode; the aileron moment likewise."""
    modes = uniform_vehicle(0, torsion_modes=2)
    aero = tail_aero(modes.cg_station, damping=0.004)
    frame = roll_airframe(modes, aero, FLIGHT.speed, sensor_station=1.0)
    theta = modes.torsion_twist(4.8)[:, 0]
    Ix, J, u, D = modes.roll_inertia, modes.torsion_generalized_inertia, FLIGHT.speed, 0.004
    rate = np.array([1.0, 0.0, 0.0, *theta])
    assert np.allclose(frame.A1[0], -D / u / Ix * rate)
    for i in range(2):
        assert np.allclose(frame.A1[3 + i], -D / u * theta[i] / J[i] * rate)
        assert np.all(frame.A1[1 + i] == 0)  # no aerodynamic stiffness in roll
    assert frame.control[0] == pytest.approx(0.01 / Ix)
    assert np.allclose(frame.control[3:], theta * 0.01 / J)
    assert np.allclose(frame.sensor_row, [1.0, 0, 0, *modes.torsion_twist(1.0)[:, 0]])


def test_roll_loop_states_and_open_loop_stability() -> None:
    """Without the loop a symmetric vehicle's roll channel is damped (Trap 5): every root
    has a negative real part except the rigid p root at qbar = 0."""
    modes = uniform_vehicle(0, torsion_modes=2)
    aero = tail_aero(modes.cg_station)
    open_model = build_roll_model(modes, aero, FLIGHT)
    assert np.all(np.linalg.eigvals(open_model.state_matrix(2e5)).real < 0)
    model = build_roll_model(modes, aero, FLIGHT, seed_loop("roll"))
    assert model.state_names[5:] == ("actuator_1", "actuator_2", "sensor_1", "sensor_2")


def test_roll_needs_roll_inertia() -> None:
    modes = replace(uniform_vehicle(0), roll_inertia=0.0)
    with pytest.raises(ValueError, match="roll inertia"):
        build_roll_model(modes, None, FLIGHT)


def test_roll_rate_feedback_sign() -> None:
    """docs/model.md, sign note: the roll moment is +qbar e delta, so with positive
    effectiveness the loop delta = k G1 [e + H p] damps roll for k < 0 and drives a real
    root unstable for k > 0 (the paper's G1 H has positive static gain)."""
    modes = uniform_vehicle(0)
    aero = tail_aero(modes.cg_station)
    for gain, unstable in ((-0.025, False), (0.025, True)):
        model = build_roll_model(modes, aero, FLIGHT, seed_loop("roll", gain=gain))
        roots = np.linalg.eigvals(model.state_matrix(2e5))
        assert bool(np.any(roots.real > 1e-6)) is unstable


def test_restrained_stiffness_is_the_one_the_torsion_rows_use() -> None:
    """The restrained problem's stiffness (``elastic_stiffness``, exported by ``servoelastic
    model``) is each torsion mode's ``J W^2``, the stiffness of the airframe's own rows
    ``gamma_dot' = -W^2 gamma + ...``: ``-J A0[gamma_dot, gamma]``. Exact to rounding."""
    modes = uniform_vehicle(0, torsion_modes=3)
    frame = roll_airframe(modes, tail_aero(modes.cg_station), FLIGHT.speed)
    n = modes.n_torsion
    J = np.asarray(modes.torsion_generalized_inertia)
    W = np.asarray(modes.torsion_frequency)
    np.testing.assert_allclose(frame.elastic_stiffness, np.diag(J * W**2), rtol=1e-14)
    rows = -J[:, None] * frame.A0[1 + n :, 1 : 1 + n]
    np.testing.assert_allclose(frame.elastic_stiffness, rows, rtol=1e-12, atol=0.0)
    assert np.all(np.diag(frame.elastic_stiffness) > 0.0)


def test_roll_states_are_named_and_labelled_by_mode() -> None:
    """Each torsion mode's twist and twist rate carry its label (the participation labels
    that name the roots: ``torsion-1`` for both of mode 1's states)."""
    modes = uniform_vehicle(0, torsion_modes=2)
    frame = roll_airframe(modes, None, FLIGHT.speed)
    assert frame.state_names == ("p", "gamma_1", "gamma_2", "gamma_dot_1", "gamma_dot_2")
    assert frame.state_labels == ("rigid", "torsion-1", "torsion-2", "torsion-1", "torsion-2")


@pytest.mark.parametrize("speed", [0.0, -10.0])
def test_roll_needs_a_positive_speed(speed: float) -> None:
    with pytest.raises(ValueError, match="speed"):
        roll_airframe(uniform_vehicle(0), None, speed)

"""Unit tests of the pitch/yaw plane assembly (servoelastic.model.pitch, build)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.integrate
from test_model_support import seed_loop, tail_aero, uniform_vehicle

from servoelastic.aero.result import PiecewiseLinear
from servoelastic.control.transfer import realise
from servoelastic.model.build import build_yaw_model
from servoelastic.model.loop import close_loop
from servoelastic.model.pitch import build_pitch_model, pitch_aero_matrix, pitch_airframe
from servoelastic.vehicle import Flight, TransferFunction

FLIGHT = Flight(mach=2.0, speed=600.0)


def test_zero_dynamic_pressure_poles_are_structural_and_rigid_at_zero() -> None:
    """Exact: at qbar = 0 the mean-axes equations decouple; each mode is
    zeta'' + 2 mu w zeta' + w^2 zeta = 0 with roots -mu w +/- i w sqrt(1 - mu^2), and the
    rigid pair alpha' = q, q' = 0 sits at zero. Tolerance 1e-10 relative: eigenvalue
    round-off of a block-diagonal matrix."""
    modes = uniform_vehicle(3, damping_ratio=0.02)
    model = build_pitch_model(modes, tail_aero(modes.cg_station), FLIGHT)
    roots = np.linalg.eigvals(model.state_matrix(0.0))
    w, mu = modes.bending_frequency, 0.02
    expected = np.concatenate(
        [-mu * w + 1j * w * np.sqrt(1 - mu**2), -mu * w - 1j * w * np.sqrt(1 - mu**2), [0, 0]]
    )
    got = np.sort_complex(roots)
    want = np.sort_complex(expected)
    assert np.allclose(got, want, rtol=1e-10, atol=1e-10)


def test_table1_integrals_match_adaptive_quadrature() -> None:
    """Independent: scipy.integrate.quad of the paper's Table 1 integrands (l phi, l phi',
    l x phi, l phi phi', l phi phi) over an l(s) whose segments do not align with the FE
    nodes. The node-split Gauss rule is exact for these polynomials, so 1e-9 relative."""
    modes = uniform_vehicle(2, elements=16)
    dist = PiecewiseLinear(np.array([0.0, 1.37]), np.array([1.37, 3.91]),
                           np.array([0.0, 0.05]), np.array([0.21, 0.02]))  # fmt: skip
    from test_model_support import make_aero

    aero = make_aero(modes.cg_station, dist)
    u = FLIGHT.speed
    Q = pitch_aero_matrix(modes, aero, u)
    cg = modes.cg_station

    def integral(f):  # type: ignore[no-untyped-def]
        total = 0.0
        for a, b in ((0.0, 1.37), (1.37, 3.91)):
            inner = [n for n in modes.nodes if a < n < b]
            total += scipy.integrate.quad(
                lambda s: float(dist(s)[0] * f(s)), a, b, points=inner, limit=200,
                epsabs=1e-14, epsrel=1e-13)[0]  # fmt: skip
        return total

    def phi(i, s):  # type: ignore[no-untyped-def]
        return float(modes.bending_shape(s)[i, 0])

    def dphi(i, s):  # type: ignore[no-untyped-def]
        return float(modes.bending_slope(s)[i, 0])

    n = 2
    for i in range(n):
        assert Q[0, 2 + n + i] * u == pytest.approx(
            integral(lambda s, i=i: phi(i, s)), rel=1e-9
        )  # I1
        assert Q[0, 2 + i] == pytest.approx(integral(lambda s, i=i: dphi(i, s)), rel=1e-9)  # I3
        assert -Q[1, 2 + n + i] * u == pytest.approx(
            integral(lambda s, i=i: (cg - s) * phi(i, s)), rel=1e-9)  # fmt: skip  # I2
        assert -Q[1, 2 + i] == pytest.approx(
            integral(lambda s, i=i: (cg - s) * dphi(i, s)), rel=1e-9)  # fmt: skip  # I4
        for k in range(n):
            assert Q[2 + i, 2 + k] == pytest.approx(
                integral(lambda s, i=i, k=k: phi(i, s) * dphi(k, s)), rel=1e-9)  # fmt: skip  # I6
            assert Q[2 + i, 2 + n + k] * u == pytest.approx(
                integral(lambda s, i=i, k=k: phi(i, s) * phi(k, s)), rel=1e-9)  # fmt: skip  # I5
    assert Q[0, 0] == pytest.approx(aero.normal_force_slope, rel=1e-12)
    assert -Q[1, 0] == pytest.approx(aero.M_alpha, rel=1e-12)
    assert Q[1, 1] * u == pytest.approx(aero.I_alpha, rel=1e-12)


def test_rigid_limit_is_the_classical_short_period() -> None:
    """Exact: with no elastic modes the plane is the classical two-degree-of-freedom short
    period (the paper's Eq. 18, first two rows, control fixed), written here from L_alpha,
    M_alpha, I_alpha, m, I, u:  alpha' = -qbar L/(m u) alpha + (1 + qbar M/(m u^2)) q,
    q' = qbar M/I alpha - qbar I_alpha/(I u) q. Round-off only: 1e-12 relative."""
    modes = uniform_vehicle(0)
    aero = tail_aero(modes.cg_station)
    model = build_pitch_model(modes, aero, FLIGHT)
    assert model.state_names == ("alpha", "q")
    m, inertia, u = modes.mass, modes.pitch_inertia, FLIGHT.speed
    L, M, Ia = aero.normal_force_slope, aero.M_alpha, aero.I_alpha
    for qbar in (1e4, 1e5, 7e5):
        hand = np.array([[-qbar * L / (m * u), 1 + qbar * M / (m * u**2)],
                         [qbar * M / inertia, -qbar * Ia / (inertia * u)]])  # fmt: skip
        assert np.allclose(model.state_matrix(qbar), hand, rtol=1e-12, atol=0)
        got = np.sort_complex(np.linalg.eigvals(model.state_matrix(qbar)))
        assert np.allclose(got, np.sort_complex(np.linalg.eigvals(hand)), rtol=1e-12)
    # the tail makes the vehicle statically stable: M_alpha < 0, oscillatory and damped
    assert M < 0
    roots = np.linalg.eigvals(model.state_matrix(1e5))
    assert np.all(roots.real < 0) and np.all(roots.imag != 0)


def test_control_force_signs_for_an_aft_surface() -> None:
    """docs/theory.md, "Stations, frames and signs": positive delta gives lift up at s_c:
    alpha' < 0 (w down decreases) and a
    nose-down moment (q' < 0) for a surface aft of the CG; the modal force is -phi(s_c) e."""
    modes = uniform_vehicle(2)
    aero = tail_aero(modes.cg_station)
    frame = pitch_airframe(modes, aero, FLIGHT.speed, sensor_station=1.0)
    e, s_c = 0.05, 4.8
    assert frame.control[0] == pytest.approx(-e / (modes.mass * FLIGHT.speed))
    assert frame.control[1] == pytest.approx((modes.cg_station - s_c) * e / modes.pitch_inertia)
    assert frame.control[1] < 0
    phi_c = modes.bending_shape(s_c)[:, 0]
    assert np.allclose(frame.control[4:], -phi_c * e / modes.bending_generalized_mass)


def test_sensor_pickup_is_rate_plus_elastic_slope_rate() -> None:
    """docs/theory.md, "The control loop": y = q + sum phi_i'(s_r) zeta_dot_i."""
    modes = uniform_vehicle(2)
    frame = pitch_airframe(modes, None, FLIGHT.speed, sensor_station=1.3)
    expected = np.zeros(6)
    expected[1] = 1.0
    expected[4:] = modes.bending_slope(1.3)[:, 0]
    assert np.array_equal(frame.sensor_row, expected)


def test_restrained_elastic_stiffness_matches_the_state_matrix() -> None:
    """The restrained problem det(K - qbar A_e) = 0 (docs/theory.md, "The two divergences") uses
    the same
    aerodynamic stiffness as the free vehicle's zeta columns: A_e = M_i * A1[zeta_dot_i,
    zeta_k], and K = diag(M_i w_i^2)."""
    modes = uniform_vehicle(3)
    model = build_pitch_model(modes, tail_aero(modes.cg_station), FLIGHT)
    n = 3
    M = modes.bending_generalized_mass
    assert model.elastic_stiffness is not None and model.elastic_aero_stiffness is not None
    assert np.allclose(model.elastic_stiffness, np.diag(M * modes.bending_frequency**2))
    assert np.allclose(model.elastic_aero_stiffness, M[:, None] * model.A1[2 + n :, 2 : 2 + n])


def test_names_and_labels_with_loop_and_compensators() -> None:
    modes = uniform_vehicle(2)
    lead = TransferFunction((0.1, 1.0), (0.01, 1.0))
    notch = TransferFunction((1 / 900.0, 0.0, 1.0), (1 / 900.0, 0.1 / 30, 1.0))
    loop = seed_loop(compensator=(lead, notch))
    model = build_pitch_model(modes, tail_aero(modes.cg_station), FLIGHT, loop)
    assert model.state_names == (
        "alpha", "q", "zeta_1", "zeta_2", "zeta_dot_1", "zeta_dot_2", "actuator_1",
        "actuator_2", "sensor_1", "sensor_2", "compensator_1_1", "compensator_2_1",
        "compensator_2_2",
    )  # fmt: skip
    assert model.state_labels[:6] == ("rigid",) * 2 + ("bending-1", "bending-2") * 2
    assert model.state_labels[6:] == ("actuator",) * 2 + ("sensor",) * 2 + (
        "compensator-1", "compensator-2", "compensator-2")  # fmt: skip
    assert model.loop is not None
    # closed loop = open loop + gain B C, and with_gain(0) recovers the open loop
    assert np.allclose(model.A0, model.loop.A0 + 0.025 * model.loop.B @ model.loop.C)
    assert np.array_equal(model.with_gain(0.0).A0, model.loop.A0)
    # the command enters the actuator only
    assert np.flatnonzero(model.loop.B[:, 0]).tolist() == [7]


def test_biproper_actuator_is_rejected() -> None:
    modes = uniform_vehicle(1)
    loop = seed_loop()
    bad = TransferFunction((1.0, 1.0), (0.01, 1.0))
    frame = pitch_airframe(modes, None, FLIGHT.speed, sensor_station=1.0)
    with pytest.raises(ValueError, match="strictly proper"):
        close_loop(frame, loop, actuator=realise(bad))


def test_yaw_is_the_pitch_plane_mirrored() -> None:
    """docs/theory.md, "Yaw equals pitch": for a non-spinning symmetric vehicle yaw has the pitch
    matrices."""
    modes = uniform_vehicle(2)
    aero = tail_aero(modes.cg_station)
    pitch = build_pitch_model(modes, aero, FLIGHT, seed_loop())
    yaw = build_yaw_model(modes, aero, FLIGHT, seed_loop("yaw"))
    assert yaw.mirrored_from == "pitch" and yaw.channel == "yaw"
    assert np.array_equal(yaw.A0, pitch.A0) and np.array_equal(yaw.A1, pitch.A1)
    assert yaw.state_names[:6] == ("beta", "r", "eta_1", "eta_2", "eta_dot_1", "eta_dot_2")
    assert yaw.state_labels == pitch.state_labels


def test_non_positive_speed_is_rejected() -> None:
    with pytest.raises(ValueError, match="speed"):
        pitch_airframe(uniform_vehicle(1), None, 0.0)


def test_positive_gain_is_stabilising_rate_feedback_for_a_tail_surface() -> None:
    """docs/theory.md, "Gain sign": with delta = k G1 [e + H y] and an aft surface, k > 0
    adds short-period damping (the paper's G1 H has positive static gain 0.13)."""
    modes = uniform_vehicle(0)
    aero = tail_aero(modes.cg_station, fin_slope=0.3)

    def short_period_damping(gain: float) -> float:
        model = build_pitch_model(modes, aero, FLIGHT, seed_loop(gain=gain))
        roots = np.linalg.eigvals(model.state_matrix(2e5))
        pair = roots[(np.abs(roots.imag) > 1.0) & (np.abs(roots) < 30.0)]
        return float(-pair[0].real / abs(pair[0]))

    assert short_period_damping(0.1) > short_period_damping(0.0) > short_period_damping(-0.1)


def test_ready_feedback_realisations_are_named_feedback_and_labelled_sensor() -> None:
    """``close_loop(..., feedback=[...])`` (a realisation of the sensor and compensators
    given ready, to compare realisations) names its states ``feedback_1..`` and labels them
    as the sensor's."""
    modes = uniform_vehicle(1)
    loop = seed_loop()
    frame = pitch_airframe(modes, None, FLIGHT.speed, sensor_station=1.0)
    sensor = realise(loop.sensor)
    model = close_loop(frame, loop, feedback=[sensor])
    first, order = frame.A0.shape[0] + realise(loop.actuator).order, sensor.order
    assert model.state_names[first:] == tuple(f"feedback_{k + 1}" for k in range(order))
    assert model.state_labels[first:] == ("sensor",) * order
    assert order >= 1

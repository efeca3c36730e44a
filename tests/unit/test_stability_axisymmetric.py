"""The half-size complex form of a spinning ``pitch_yaw`` model
(:mod:`servoelastic.stability.axisymmetric`) against the real model it stands for.

Reference: the real model's own ``numpy.linalg.eigvals`` (an independent solve of the full
matrix). Tolerance 1e-10 of the spectral radius: both solves are backward stable, so a
simple root agrees to ``eps * ||A|| * kappa`` (about 1e-12 here); the rigid double root
at ``qbar = 0`` is defective and splits by ``sqrt(eps) * rho`` in either solve, so that
point is checked at the sweep's end instead.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from servoelastic.aero.model import aerodynamics
from servoelastic.api import load_case
from servoelastic.model.pitch_yaw import build_pitch_yaw_model
from servoelastic.stability.axisymmetric import complex_half, full_roots, state_pairs
from servoelastic.structure.modes import free_free_modes
from servoelastic.vehicle import Flight


@pytest.fixture(scope="module")
def example():
    vehicle = load_case().vehicle
    modes = free_free_modes(vehicle.structure, 3, 0)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    assert vehicle.flight is not None
    flight = Flight(vehicle.flight.mach, vehicle.flight.speed, 20.0)
    return vehicle, modes, aero, flight


def _matched_distance(a: np.ndarray, b: np.ndarray) -> float:
    cost = np.abs(a[:, None] - b[None, :])
    rows, cols = linear_sum_assignment(cost)
    return float(cost[rows, cols].max())


@pytest.mark.parametrize("broken", ["pitch", "yaw"])
@pytest.mark.parametrize("qbar", [1.0e4, 6.0e4])
def test_half_size_roots_and_vectors_are_the_real_models(example, broken, qbar) -> None:
    vehicle, modes, aero, flight = example
    model = build_pitch_yaw_model(modes, aero, flight, dict(vehicle.control), broken)
    found = complex_half(model.state_names, model.A0, model.A1)
    assert found is not None  # the bundled example's two loops are the same
    pairs, (H0, H1) = found
    A = model.state_matrix(qbar)
    full = np.linalg.eigvals(A)
    values, u = np.linalg.eig(H0 + qbar * H1)
    roots = full_roots(values)
    rho = float(np.max(np.abs(full)))
    assert roots.size == full.size
    assert _matched_distance(full, roots) <= 1e-10 * rho
    vectors = pairs.full_vectors(u)
    assert np.allclose(np.linalg.norm(vectors, axis=0), 1.0, rtol=1e-12)
    residual = np.abs(A @ vectors - vectors * roots[None, :]).max()
    assert residual <= 1e-10 * rho


def test_the_form_is_refused_where_it_does_not_hold(example) -> None:
    vehicle, modes, aero, flight = example
    loops = dict(vehicle.control)
    model = build_pitch_yaw_model(modes, aero, flight, loops)
    # the broken loop's open matrices: only the pitch loop is open
    assert model.loop is not None
    assert complex_half(model.state_names, model.loop.A0, model.loop.A1) is None
    # the broken loop at another gain than its twin's (a gain study's point)
    other = model.with_gain(2.0 * model.loop.gain)
    assert complex_half(other.state_names, other.A0, other.A1) is None
    # different pitch and yaw loops
    loops["yaw"] = replace(loops["yaw"], gain=0.5 * loops["yaw"].gain)
    skew = build_pitch_yaw_model(modes, aero, flight, loops)
    assert complex_half(skew.state_names, skew.A0, skew.A1) is None
    # one entry off by the smallest step: not exact, refused
    A0 = model.A0.copy()
    i, j = model.state_names.index("q"), model.state_names.index("alpha")
    A0[i, j] = np.nextafter(A0[i, j], np.inf)
    assert complex_half(model.state_names, A0, model.A1) is None
    assert complex_half(model.state_names, model.A0, model.A1) is not None


def test_state_pairs_need_every_state_twinned() -> None:
    pairs = state_pairs(("alpha", "q", "beta", "r", "pitch_sensor_1", "yaw_sensor_1"))
    assert pairs is not None
    assert pairs.pitch.tolist() == [0, 1, 4] and pairs.yaw.tolist() == [2, 3, 5]
    assert state_pairs(("alpha", "q", "beta", "r", "pitch_sensor_1")) is None
    assert state_pairs(("alpha", "q", "beta")) is None
    assert state_pairs(("phi", "p")) is None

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
from servoelastic.stability.axisymmetric import (
    complex_half,
    deflated_half,
    full_roots,
    model_half,
    state_pairs,
)
from servoelastic.stability.structural import deflate_structural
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


def test_deflated_half_solves_the_deflated_pencil(example) -> None:
    """The deflated pencil's roots and unit eigenvectors (2 structural zeros removed: one
    per plane) from the 15-state complex form, against its own real ``eigvals``."""
    vehicle, modes, aero, flight = example
    model = build_pitch_yaw_model(modes, aero, flight, dict(vehicle.control))
    deflation = deflate_structural(model.A0, model.A1)
    assert deflation.n_structural == 2
    half = model_half(model, deflation)
    assert half is not None and 2 * half.H0.shape[0] == deflation.A0.shape[0]
    q = np.array([0.0, 2.0e4, 6.0e4])
    values, vectors = half.solve(q, with_vectors=True)
    only_values, none = half.solve(q, with_vectors=False)
    assert none is None and vectors is not None
    np.testing.assert_allclose(only_values, values, rtol=0, atol=1e-10 * np.abs(values).max())
    for k, qbar in enumerate(q):
        D = deflation.A0 + qbar * deflation.A1
        rho = float(np.max(np.abs(values[k])))
        assert _matched_distance(np.linalg.eigvals(D), values[k]) <= 1e-10 * rho
        assert np.abs(D @ vectors[k] - vectors[k] * values[k][None, :]).max() <= 1e-10 * rho
        np.testing.assert_allclose(np.linalg.norm(vectors[k], axis=0), 1.0, rtol=1e-12)
    # no form for a varied gain, nor without spin
    assert model.loop is not None
    other = model.with_gain(1.5 * model.loop.gain)
    assert model_half(other, deflate_structural(other.A0, other.A1)) is None
    still = build_pitch_yaw_model(
        modes, aero, replace(flight, roll_rate=0.0), dict(vehicle.control)
    )
    assert model_half(still, deflate_structural(still.A0, still.A1)) is None


@pytest.mark.parametrize("block_bytes", [None, 200_000])
def test_half_size_sweep_is_the_real_sweep(example, block_bytes, monkeypatch) -> None:
    """``sweep_roots(..., half_size=True)`` against the real sweep: the same branch names
    and structural flags, the first point to the bit, every root within 1e-10 of the
    spectral radius (round-off of two backward-stable solves; the tracking makes the same
    choices). Also streamed in blocks of a few dozen points (the half-size form from the
    second block's first point on)."""
    import servoelastic.stability.sweep as sweep_module

    if block_bytes is not None:
        monkeypatch.setattr(sweep_module, "TRACK_BYTES", block_bytes)
    vehicle, modes, aero, flight = example
    model = build_pitch_yaw_model(modes, aero, flight, dict(vehicle.control))
    assert vehicle.analysis.dynamic_pressure is not None
    grid = vehicle.analysis.dynamic_pressure.values()
    real = sweep_module.sweep_roots(model, grid)
    half = sweep_module.sweep_roots(model, grid, half_size=True)
    assert half.branch_labels == real.branch_labels
    assert "bending-1 forward" in half.branch_labels
    np.testing.assert_array_equal(half.structural, real.structural)
    np.testing.assert_array_equal(half.roots[0], real.roots[0])
    rho = np.max(np.abs(real.roots), axis=1, keepdims=True)
    assert np.all(np.abs(half.roots - real.roots) <= 1e-10 * rho)
    assert not np.array_equal(half.roots, real.roots)  # the other solve did run
    np.testing.assert_allclose(half.zero_tolerance, real.zero_tolerance, rtol=1e-10)
    # without spin the flag changes nothing, to the bit
    still = build_pitch_yaw_model(
        modes, aero, replace(flight, roll_rate=0.0), dict(vehicle.control)
    )
    np.testing.assert_array_equal(
        sweep_module.sweep_roots(still, grid[:50], half_size=True).roots,
        sweep_module.sweep_roots(still, grid[:50]).roots,
    )


def test_deflated_half_with_right_null_vectors() -> None:
    """A synthetic pencil of the form with a state pair nothing depends on (zero columns:
    right null vectors, whose moving eigenvectors are not inside the deflated basis, so
    ``Q^T x`` must be normalised again), against the deflated pencil's real solve."""
    rng = np.random.default_rng(7)
    names = ("alpha", "q", "pitch_x", "beta", "r", "yaw_x")
    parts = [rng.standard_normal((3, 3)) for _ in range(4)]
    for part in parts:
        part[:, 2] = 0.0  # the x states act on nothing
    A0 = np.block([[parts[0], -parts[1]], [parts[1], parts[0]]])
    A1 = np.block([[parts[2], -parts[3]], [parts[3], parts[2]]])
    deflation = deflate_structural(A0, A1)
    assert deflation.n_structural == 2
    half = deflated_half(names, A0, A1, deflation.basis, deflation.null_vectors)
    assert half is not None
    values, vectors = half.solve(np.array([0.0, 0.7]), with_vectors=True)
    assert vectors is not None
    for k, qbar in enumerate((0.0, 0.7)):
        D = deflation.A0 + qbar * deflation.A1
        assert _matched_distance(np.linalg.eigvals(D), values[k]) <= 1e-12 * np.abs(D).max()
        np.testing.assert_allclose(np.linalg.norm(vectors[k], axis=0), 1.0, rtol=1e-12)
        assert np.abs(D @ vectors[k] - vectors[k] * values[k][None, :]).max() <= 1e-12 * 10
    # a single null direction (not a pair) has no complex form
    basis = np.hstack([deflation.basis, deflation.null_vectors[:, 1:]])
    assert deflated_half(names, A0, A1, basis, deflation.null_vectors[:, :1]) is None
    # two null directions of one plane only: an even number, but not a (pitch, yaw) pair
    eye = np.eye(6)
    nulls = eye[:, [2, 0]]
    assert deflated_half(names, A0, A1, eye[:, [1, 3, 4, 5]], nulls) is None


@pytest.mark.parametrize("bending_modes", [2, 3, 5])
def test_half_size_swept_onsets_are_the_real_ones(bending_modes, monkeypatch) -> None:
    """``gain_study.swept_onsets(..., half)`` (the mode-convergence rows of a spinning
    channel beyond the exact path's size) against the real pencil's: the same onsets, to
    1e-9 relative (both refine each bracket on the real pencil; the tracked roots differ
    by round-off only). The half-size form did run: the real solve saw the first point
    alone."""
    import importlib

    # the module (the package exports a function of the same name)
    gain_study = importlib.import_module("servoelastic.stability.gain_study")
    vehicle = load_case().vehicle
    modes = free_free_modes(vehicle.structure, bending_modes, 0)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    assert vehicle.flight is not None and vehicle.analysis.dynamic_pressure is not None
    flight = Flight(vehicle.flight.mach, vehicle.flight.speed, 20.0)
    model = build_pitch_yaw_model(modes, aero, flight, dict(vehicle.control))
    d = deflate_structural(model.A0, model.A1)
    half = model_half(model, d)
    assert half is not None
    grid = vehicle.analysis.dynamic_pressure.values()
    real = gain_study.swept_onsets(d, grid)
    points = []
    solver = gain_study._block_solver

    def counted(block, q):
        solve, size, step = solver(block, q)

        def solve_counted(start, stop):
            points.append(stop - start)
            return solve(start, stop)

        return solve_counted, size, step

    monkeypatch.setattr(gain_study, "_block_solver", counted)
    halved = gain_study.swept_onsets(d, grid, half)
    assert points == [1]
    assert real[0] is not None  # a flutter onset on these channels
    for r, h in zip(real, halved, strict=True):
        assert (r is None) == (h is None)
        if r is not None and h is not None:
            assert h.dynamic_pressure == pytest.approx(r.dynamic_pressure, rel=1e-9)
            assert abs(h.root.imag) == pytest.approx(abs(r.root.imag), rel=1e-9)


def test_a_spinning_channels_mode_convergence_takes_the_half_size_form(monkeypatch) -> None:
    """The mode-convergence row of a spinning channel beyond the exact path's size is
    swept on the half-size form: the real pencil solved at the first point only."""
    import importlib

    from servoelastic.stability.convergence import mode_convergence
    from servoelastic.stability.exact import EXACT_MAX_STATES

    gain_study = importlib.import_module("servoelastic.stability.gain_study")
    vehicle = load_case().vehicle
    assert vehicle.flight is not None and vehicle.analysis.dynamic_pressure is not None
    flight = Flight(vehicle.flight.mach, vehicle.flight.speed, 20.0)

    def build(count: int):
        modes = free_free_modes(vehicle.structure, count, 0)
        aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
        return build_pitch_yaw_model(modes, aero, flight, dict(vehicle.control))

    assert deflate_structural(build(5).A0, build(5).A1).A0.shape[0] > EXACT_MAX_STATES
    points = []
    solver = gain_study._block_solver

    def counted(block, q):
        solve, size, step = solver(block, q)
        return (lambda start, stop: points.append(stop - start) or solve(start, stop)), size, step

    monkeypatch.setattr(gain_study, "_block_solver", counted)
    rows = mode_convergence(build, [5], vehicle.analysis.dynamic_pressure.values()).rows
    assert points == [1] and rows[0].flutter_dynamic_pressure is not None

"""Validation of the modal (mean-axes) model against an independent whole-vehicle
finite-element model in inertial small-perturbation form (docs/theory.md, "Independent check: the
inertial beam model").

The inertial model: one free-free Hermite beam, displacement ``w(s, t)`` (down) carrying
rigid heave and pitch too; ``N = qbar l(s) (w' + w_dot/u)``, point lifts the same at the
fins, control force ``qbar e delta`` at the fins, the gyro reads ``w_dot'`` at ``s_r``.
No mean axes, no modal truncation, no body-axis algebra; the loop blocks are realised by
scipy.signal.tf2ss (not servoelastic.control). Its neutral flight-path pair (uniform heave
displacement; uniform heave velocity with a rigid rotation of slope -1/u) is a defective
double root at zero, projected out exactly on its invariant subspace.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.signal
from scipy.optimize import linear_sum_assignment

sys.path.insert(0, str(Path(__file__).parents[1] / "unit"))
from test_model_support import beam, beam_modes, make_aero, nose_lift, seed_loop

from servoelastic.aero.result import ControlInput, PointLift
from servoelastic.model.pitch import build_pitch_model
from servoelastic.vehicle import Flight

SPEED = 600.0
FLIGHT = Flight(mach=2.0, speed=SPEED)
#: A 5 m vehicle: tapered mass and stiffness, conical 1 m nose, a seeker mass with pitch
#: inertia, tail fins at 4.7 m (lift and control), a rate gyro at 1.2 m.
STATIONS = [0.0, 1.0, 2.5, 4.0, 5.0]
MASS = [15.0, 35.0, 60.0, 55.0, 30.0]
EI = [0.6e6, 1.6e6, 2.4e6, 2.0e6, 0.9e6]
POINT_MASSES = ((1.5, 25.0, 0.8), (4.5, 15.0, 0.3))
FIN, FIN_SLOPE, CONTROL = 4.7, 0.20, 0.04
GYRO = 1.2


def build_beam(elements: int = 50):  # type: ignore[no-untyped-def]
    return beam(STATIONS, MASS, EI, elements=elements, point_masses=POINT_MASSES)


def inertial_state_matrix(b, qbar: float, gain: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    """``X' = A X`` with ``X = [d, d_dot, actuator, sensor]`` of the whole FE vehicle."""
    nose = nose_lift()
    ndof = b.M.shape[0]
    # aerodynamic stiffness and damping from the nose: int l Nw^T (Nt d + Nw d_dot/u) ds,
    # 8-point Gauss per element (the nose ends on a node, so l is linear per element)
    x, wq = np.polynomial.legendre.leggauss(8)
    Ka = np.zeros((ndof, ndof))
    Ca = np.zeros((ndof, ndof))
    for e in range(b.nodes.size - 1):
        lo, hi = b.nodes[e], b.nodes[e + 1]
        if lo >= 1.0:
            break
        s = 0.5 * (hi - lo) * x + 0.5 * (hi + lo)
        weight = 0.5 * (hi - lo) * wq * nose(s)
        Nw, Nt = b.interpolation(s), b.interpolation(s, 1)
        Ka += (Nw.T * weight) @ Nt
        Ca += (Nw.T * weight) @ Nw / SPEED
    Nw_f, Nt_f = b.interpolation(np.array([FIN])), b.interpolation(np.array([FIN]), 1)
    Ka += FIN_SLOPE * Nw_f.T @ Nt_f
    Ca += FIN_SLOPE * Nw_f.T @ Nw_f / SPEED
    Minv = np.linalg.inv(b.M)
    Aa, Ba, Ca_act, _ = scipy.signal.tf2ss([1.0], [0.002, 1.0, 0.0])
    As, Bs, Cs, Ds = scipy.signal.tf2ss([0.13, 0.0], [1 / 3600, 1.4 / 60, 1.0])
    na, ns = Aa.shape[0], As.shape[0]
    n = 2 * ndof + na + ns
    A = np.zeros((n, n))
    d, v = slice(0, ndof), slice(ndof, 2 * ndof)
    ia, isn = slice(2 * ndof, 2 * ndof + na), slice(2 * ndof + na, n)
    A[d, v] = np.eye(ndof)
    A[v, d] = -Minv @ (b.K + qbar * Ka)
    A[v, v] = -Minv @ (qbar * Ca)
    # control force: lift qbar e delta up at the fins = -qbar e delta on the down dofs
    A[v, ia] = -qbar * CONTROL * (Minv @ Nw_f.T) @ Ca_act
    gyro = b.interpolation(np.array([GYRO]), 1)[0]  # the gyro reads d(w_dot)/ds
    A[isn, v] = np.outer(Bs[:, 0], gyro)
    A[isn, isn] = As
    # u = gain * z, z = Cs x_s + Ds y, y = gyro . d_dot
    A[ia, isn] = gain * np.outer(Ba[:, 0], Cs[0])
    A[ia, v] += gain * Ds[0, 0] * np.outer(Ba[:, 0], gyro)
    A[ia, ia] = Aa
    return A


def flight_path_subspace(b, n: int) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Uniform heave displacement v1 and the chain vector v2 (A v2 = v1)."""
    ndof = b.M.shape[0]
    v1 = np.zeros(n)
    v1[0:ndof:2] = 1.0
    v2 = np.zeros(n)
    v2[0:ndof:2] = -b.nodes / SPEED
    v2[1:ndof:2] = -1.0 / SPEED
    v2[ndof : 2 * ndof : 2] = 1.0
    return np.column_stack([v1, v2])


def projected_roots(A: np.ndarray, V: np.ndarray) -> np.ndarray:
    """Eigenvalues of A on the quotient by its invariant subspace span(V), exactly."""
    Q, _ = np.linalg.qr(V, mode="complete")
    U = Q[:, V.shape[1] :]
    return np.linalg.eigvals(U.T @ A @ U)


def relative_errors(modal: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """|modal_k - ref| / |ref| for each modal root matched one-to-one to the reference."""
    cost = np.abs(modal[:, None] - reference[None, :]) / np.maximum(np.abs(reference), 1e-3)
    rows, cols = linear_sum_assignment(cost)
    out = np.empty(modal.size)
    out[rows] = cost[rows, cols]
    return out


def modal_roots(b, n_modes: int, qbar: float, gain: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    modes = beam_modes(b, n_modes)
    aero = make_aero(
        modes.cg_station, nose_lift(), points=(PointLift("fins", FIN, FIN_SLOPE),),
        controls=(ControlInput("fins", "pitch", FIN, CONTROL),),
    )  # fmt: skip
    model = build_pitch_model(modes, aero, FLIGHT, seed_loop(gain=gain, sensor_station=GYRO))
    return np.linalg.eigvals(model.state_matrix(qbar))


@pytest.mark.parametrize("qbar", [2e5, 6e5])
def test_inertial_model_has_the_flight_path_pair_as_an_invariant_subspace(qbar: float) -> None:
    """A v1 = 0 and A v2 = v1 exactly (to round-off of the FE matrices, 1e-9 relative)."""
    b = build_beam(20)
    A = inertial_state_matrix(b, qbar, 0.025)
    V = flight_path_subspace(b, A.shape[0])
    scale = np.linalg.norm(A)
    assert np.linalg.norm(A @ V[:, 0]) < 1e-9 * scale
    assert np.linalg.norm(A @ V[:, 1] - V[:, 0]) < 1e-9 * scale


@pytest.mark.parametrize(("qbar", "gain"), [(2e5, 0.025), (6e5, 0.1)])
def test_modal_model_converges_to_the_inertial_fe_model(qbar: float, gain: float) -> None:
    """Independent model (docs/theory.md, "Independent check: the inertial beam model"). With every
    FE mode the mean-axes model
    is the same linear system in other coordinates: roots agree to 1e-7 relative. Truncated
    to six modes, every root below the fourth bending frequency (rigid, bending 1-3,
    actuator, sensor, the loop's zero root) agrees within 0.5 % (the brief's tolerance),
    and the error of the roots below half the first bending frequency (short period,
    loop roots) does not grow as modes are added (1 -> 2 -> 4 -> 6)."""
    b = build_beam(16)
    A = inertial_state_matrix(b, qbar, gain)
    reference = projected_roots(A, flight_path_subspace(b, A.shape[0]))
    full = modal_roots(b, b.M.shape[0] - 2, qbar, gain)
    assert full.size == reference.size
    assert relative_errors(full, reference).max() < 1e-7

    b = build_beam(50)
    A = inertial_state_matrix(b, qbar, gain)
    reference = projected_roots(A, flight_path_subspace(b, A.shape[0]))
    w = beam_modes(b, 4).bending_frequency
    roots = modal_roots(b, 6, qbar, gain)
    low = roots[np.abs(roots) < 0.9 * w[3]]
    assert low.size == 12  # 2 rigid + 3 bending pairs + 2 actuator + 2 sensor + ... (paper's loop)
    assert relative_errors(low, reference).max() < 5e-3
    previous = np.inf
    for n in (1, 2, 4, 6):
        roots = modal_roots(b, n, qbar, gain)
        error = relative_errors(roots[np.abs(roots) < 0.5 * w[0]], reference).max()
        assert error <= previous * (1 + 1e-6)
        previous = error


def test_modes_from_the_structure_solver_give_the_same_roots() -> None:
    """End to end through ``servoelastic.structure.free_free_modes`` (its own mesh and
    quadrature): six modes agree with the independent inertial FE model within 0.5 % below
    the fourth bending frequency, as with this file's own modes."""
    from servoelastic.structure.modes import free_free_modes
    from servoelastic.vehicle import PointMass, Structure

    structure = Structure(
        station=np.array(STATIONS), mass_per_length=np.array(MASS),
        bending_stiffness=np.array(EI),
        point_masses=tuple(PointMass(s, m, j) for s, m, j in POINT_MASSES),
    )  # fmt: skip
    modes = free_free_modes(structure, 6)
    aero = make_aero(
        modes.cg_station, nose_lift(), points=(PointLift("fins", FIN, FIN_SLOPE),),
        controls=(ControlInput("fins", "pitch", FIN, CONTROL),),
    )  # fmt: skip
    qbar, gain = 6e5, 0.1
    model = build_pitch_model(modes, aero, FLIGHT, seed_loop(gain=gain, sensor_station=GYRO))
    roots = np.linalg.eigvals(model.state_matrix(qbar))
    b = build_beam(50)
    A = inertial_state_matrix(b, qbar, gain)
    reference = projected_roots(A, flight_path_subspace(b, A.shape[0]))
    low = roots[np.abs(roots) < 0.9 * modes.bending_frequency[3]]
    assert low.size == 12
    assert relative_errors(low, reference).max() < 5e-3

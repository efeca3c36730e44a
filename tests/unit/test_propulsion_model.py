"""Thrust in the linear model: gimbal = control surface of equal force, flight-path term,
follower coupling, loaded modes (servoelastic.propulsion.modal, model.pitch)."""

from __future__ import annotations

import copy
import tomllib
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from servoelastic.aero.model import aerodynamics
from servoelastic.case.load import load_case_document
from servoelastic.model.build import channel_model
from servoelastic.model.pitch import build_pitch_model
from servoelastic.propulsion.modal import loaded_frequencies, thrust_terms
from servoelastic.structure.modes import free_free_modes

CASE = Path(__file__).parents[1] / "data" / "model_basic.toml"
THRUST = 20000.0
QBAR = 50e3


def _document(steer_with_fins: bool = True, **propulsion) -> dict:
    doc = tomllib.loads(CASE.read_text())
    if not steer_with_fins:
        doc["aerodynamics"]["fin_set"][0]["control"] = ["roll"]
    if propulsion:
        doc["propulsion"] = propulsion
    return doc


def _built(doc: dict):
    vehicle = load_case_document(copy.deepcopy(doc))
    modes = free_free_modes(vehicle.structure, vehicle.analysis.bending_modes)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    return vehicle, modes, aero


def _roots(model, qbar: float) -> np.ndarray:
    return np.sort_complex(np.linalg.eigvals(model.state_matrix(qbar)))


def test_gimbal_loop_equals_the_loop_with_a_surface_of_equal_force() -> None:
    """Axial load off: a gimbal (force T delta at the nozzle) and a control surface of
    effectiveness T / qbar at the same station give the same closed-loop roots at qbar
    (same matrices: rounding only, 1e-9), and differ at 2 qbar (the gimbal's force does
    not scale with the dynamic pressure, the surface's does)."""
    vehicle, modes, aero = _built(
        _document(False, thrust=THRUST, gimbal=[{"channels": ["pitch", "yaw"]}])
    )
    terms = thrust_terms(vehicle.structure, vehicle.propulsion, modes, "pitch", axial=False)
    assert terms.gimbals and not terms.stiffness.any()
    gimbal = build_pitch_model(modes, aero, vehicle.flight, vehicle.control["pitch"], thrust=terms)

    doc = _document(False)
    doc["aerodynamics"]["control_surface"] = [
        {"channels": ["pitch", "yaw"], "station": 5.0, "effectiveness": THRUST / QBAR}
    ]
    s_vehicle, s_modes, s_aero = _built(doc)
    surface = channel_model(s_vehicle, s_modes, s_aero, "pitch")
    np.testing.assert_allclose(_roots(gimbal, QBAR), _roots(surface, QBAR), rtol=1e-9, atol=1e-9)
    assert not np.allclose(_roots(gimbal, 2 * QBAR), _roots(surface, 2 * QBAR), rtol=1e-6)


def test_gimbal_alone_closes_the_pitch_loop_through_the_case() -> None:
    """No fin steers pitch: the case is valid with a gimbal and the loop's A0 carries the
    nozzle force (its loop-break A1 has no control column: nothing scales with qbar)."""
    vehicle, modes, aero = _built(
        _document(False, thrust=THRUST, gimbal=[{"channels": ["pitch", "yaw"]}])
    )
    model = channel_model(vehicle, modes, aero, "pitch")
    actuator = [i for i, label in enumerate(model.state_labels) if label == "actuator"]
    n_air = 2 + 2 * modes.n_bending
    assert np.abs(model.loop.A0[:n_air, actuator]).max() > 0.0
    assert np.abs(model.loop.A1[:n_air, actuator]).max() == 0.0


def test_flight_path_term_is_thrust_minus_drag_over_m_u() -> None:
    """alpha' gains -(T - D) alpha / (m u): the thrust tilted by alpha from the velocity."""
    vehicle, modes, aero = _built(_document(thrust=THRUST, drag=3000.0))
    bare = build_pitch_model(modes, aero, vehicle.flight)
    powered = channel_model(replace(vehicle, control={}), modes, aero, "pitch")
    change = powered.A0[0, 0] - bare.A0[0, 0]
    assert change == pytest.approx(-(THRUST - 3000.0) / (modes.mass * vehicle.flight.speed))


def test_thrust_turns_the_bent_body_follower_or_not() -> None:
    """About the CG the thrust at the nozzle's bent position and the nose drag give
    ``I q' = T w_e(s_n) - D w_e(0) + (s_n - s_cg) F`` with the follower's lateral force
    ``F = -T phi_j'(s_n) zeta_j``, which also pushes: ``m u alpha' = F``; a thrust along the
    body axis keeps the offset moment and has no ``F`` (docs/theory.md, Thrust; the whole
    model is checked against an FE model in tests/validation/test_thrust_fe_model.py)."""
    drag = 3000.0
    vehicle, modes, aero = _built(_document(thrust=THRUST, drag=drag))
    follower = channel_model(replace(vehicle, control={}), modes, aero, "pitch")
    fixed_vehicle = replace(
        vehicle, control={}, propulsion=replace(vehicle.propulsion, follower=False)
    )
    fixed = channel_model(fixed_vehicle, modes, aero, "pitch")
    iz = slice(2, 2 + modes.n_bending)
    slope = modes.bending_slope(5.0)[:, 0]
    offset = THRUST * modes.bending_shape(5.0)[:, 0] - drag * modes.bending_shape(0.0)[:, 0]
    lateral = -THRUST * slope
    expected = (offset + (5.0 - modes.cg_station) * lateral) / modes.pitch_inertia
    np.testing.assert_allclose(follower.A0[1, iz], expected, rtol=1e-12)
    np.testing.assert_allclose(fixed.A0[1, iz], offset / modes.pitch_inertia, rtol=1e-12)
    push = lateral / (modes.mass * vehicle.flight.speed)  # positive down, like -lift
    np.testing.assert_allclose(follower.A0[0, iz], push, rtol=1e-12)
    assert np.abs(push).min() > 0.0
    assert not fixed.A0[0, iz].any()
    # the follower stiffness is non-symmetric, the geometric one symmetric
    k_follower = thrust_terms(vehicle.structure, vehicle.propulsion, modes).stiffness
    k_fixed = thrust_terms(fixed_vehicle.structure, fixed_vehicle.propulsion, modes).stiffness
    assert not np.allclose(k_follower, k_follower.T)
    np.testing.assert_allclose(k_fixed, k_fixed.T, atol=1e-9 * np.abs(k_fixed).max())


def test_loaded_frequencies_fall_under_compression() -> None:
    vehicle, modes, _ = _built(_document(thrust=THRUST, follower=False))
    terms = thrust_terms(vehicle.structure, vehicle.propulsion, modes)
    loaded = loaded_frequencies(modes, terms)
    assert np.all(np.abs(loaded.imag) < 1e-9 * np.abs(loaded))
    assert np.all(loaded.real < modes.bending_frequency)
    zero = thrust_terms(vehicle.structure, replace(vehicle.propulsion, thrust=0.0), modes)
    np.testing.assert_allclose(loaded_frequencies(modes, zero).real, modes.bending_frequency)


@pytest.mark.parametrize("follower", [False, True])
def test_restrained_stiffness_is_the_loaded_one_the_model_uses(follower: bool) -> None:
    """With thrust, the restrained problem's stiffness (``elastic_stiffness``, for
    ``det(K - qbar A_e) = 0``) is the loaded stiffness the free-flight model's bending rows
    use, ``zeta_dot' = -M^-1 (M w^2 + K_T) zeta + ...``: ``-M A0[zeta_dot, zeta]``, and it
    differs from the unloaded ``M w^2`` by the thrust's own terms. Exact to rounding."""
    vehicle, modes, aero = _built(_document(thrust=THRUST, follower=follower))
    model = channel_model(vehicle, modes, aero, "pitch")
    n = modes.n_bending
    M = np.asarray(modes.bending_generalized_mass)
    w = np.asarray(modes.bending_frequency)
    rows = -M[:, None] * model.A0[2 + n : 2 + 2 * n, 2 : 2 + n]
    scale = np.abs(rows).max()
    np.testing.assert_allclose(model.elastic_stiffness, rows, rtol=0.0, atol=1e-12 * scale)
    terms = thrust_terms(vehicle.structure, vehicle.propulsion, modes)
    np.testing.assert_allclose(
        model.elastic_stiffness - np.diag(M * w**2), terms.stiffness, rtol=0.0, atol=1e-12 * scale
    )
    assert np.abs(terms.stiffness).max() > 1e-6 * scale


@pytest.mark.parametrize("distribution", ["nose", "length"])
def test_thrust_terms_do_not_depend_on_where_the_stations_start(distribution: str) -> None:
    """Invariance: the same vehicle with every station (structure, point masses, grains,
    nozzle) 0.7 m further aft has the same thrust terms (the drag at the nose or spread
    over the length, measured from the first station, not from zero). The modes are solved
    again on the shifted mesh, so each mode's sign is matched first. 1e-9 relative:
    rounding of two eigensolutions."""
    vehicle, modes, _ = _built(
        _document(thrust=THRUST, drag=3000.0, drag_distribution=distribution, follower=True)
    )
    shift = 0.7
    structure = replace(
        vehicle.structure,
        station=vehicle.structure.station + shift,
        point_masses=tuple(
            replace(p, station=p.station + shift) for p in vehicle.structure.point_masses
        ),
        propellant=tuple(
            replace(g, start=g.start + shift, end=g.end + shift)
            for g in vehicle.structure.propellant
        ),
    )
    propulsion = replace(
        vehicle.propulsion, nozzle_station=vehicle.propulsion.nozzle_station + shift
    )
    moved = free_free_modes(structure, vehicle.analysis.bending_modes)
    here = thrust_terms(vehicle.structure, vehicle.propulsion, modes)
    there = thrust_terms(structure, propulsion, moved)
    sign = np.sign(modes.bending_shape(modes.first_station)[:, 0])
    sign *= np.sign(moved.bending_shape(moved.first_station)[:, 0])
    scale = np.abs(here.stiffness).max()
    np.testing.assert_allclose(
        there.stiffness * np.outer(sign, sign), here.stiffness, rtol=0.0, atol=1e-9 * scale
    )
    for a, b in (
        (there.offset_moment, here.offset_moment),
        (there.lateral_force, here.lateral_force),
    ):
        np.testing.assert_allclose(a * sign, b, rtol=0.0, atol=1e-9 * np.abs(b).max())
    assert np.abs(here.offset_moment).max() > 0.0

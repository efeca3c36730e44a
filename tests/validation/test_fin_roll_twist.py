"""The body's twist at the fin's root in the coupled roll channel (docs/theory.md, "Flexible
fins coupled with the body"): its sign, checked against the roll channel's own convention.

The sign is defined by the rigid-fin roll model (docs/theory.md, "Roll aerodynamics";
``model/roll.py``): a fin set at station ``s_j`` sees the local roll rate ``p_j = p + sum_k
theta_k(s_j) gamma_k'``. The first test reads that convention off the rigid-fin airframe's
own roll damping, independently of the fin coupling. The independent model of the others is
a rigid root section carried by the body's local roll at the fin station: a panel point at
radius ``r + y`` moves along the plate's normal by ``(r + y)(psi + sum_k theta_k(s_f)
gamma_k) + w`` and sees the incidence ``-(r + y)(p + sum_k theta_k(s_f) gamma_k')/u``. Its
two equations, written pointwise on the planform's Gauss rule (not from the planform moments
the code uses):

- each fin mode ``m_i eta_i'' + int rho h phi_i (r + y) psi_f'' dA = qbar a_k int phi_i
  alpha dA``, ``psi_f'' = p' + sum_k theta_k(s_f) gamma_k''`` the root's roll acceleration;
- each torsion mode ``J_k gamma_k'' + N theta_k(s_f) int rho h (r + y) w'' dA = N
  theta_k(s_f) qbar int (r + y) f dA``, the fin lift's virtual work through the root.

The body is the bundled example with the four 3.2 mm plates carried by its tables (a point
mass from :func:`servoelastic.model.fin_mass.plate_inertia`), 5 bending and 2 torsion modes,
loops open, at its Mach 4.7 flight and qbar = 80 kPa. Flipping the twist's sign in the roll
coupling's carried motion or its carried incidence (``model/fin_channels.py``,
``roll_fin_terms``) fails these tests (checked); the tolerances are round-off of an
eigen-solve and a linear solve (relative 1e-8 of the largest term).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from servoelastic.aero.body import body_radius_at
from servoelastic.aero.model import aerodynamics
from servoelastic.case import load_case
from servoelastic.fins.aero import pressure_factors
from servoelastic.model.fin_channels import flexible_fins
from servoelastic.model.fin_mass import plate_inertia
from servoelastic.model.roll import build_roll_model
from servoelastic.structure.modes import free_free_modes
from servoelastic.vehicle import PointMass
from servoelastic.vehicle.fins import FinPlate

QBAR = 8.0e4
PLATE = FinPlate.isotropic(0.0032, 18.6e9, 0.12, 1850.0, damping_ratio=0.02, modes=8)


@pytest.fixture(scope="module")
def setup():
    base = replace(load_case(None), control={})
    aero_in = base.aerodynamics
    assert aero_in is not None and aero_in.body is not None
    (tail,) = (replace(fs, plate=PLATE) for fs in aero_in.fin_sets)
    radius = body_radius_at(aero_in.body, tail.root_leading_edge + 0.5 * tail.root_chord)
    own = plate_inertia(tail, radius)
    lump = PointMass(own.station, own.mass, own.pitch_inertia, own.roll_inertia)
    structure = replace(base.structure, point_masses=(*base.structure.point_masses, lump))
    vehicle = replace(base, structure=structure, aerodynamics=replace(aero_in, fin_sets=(tail,)))
    modes = free_free_modes(vehicle.structure, 5, 2)
    assert vehicle.aerodynamics is not None and vehicle.flight is not None
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    fins = flexible_fins(vehicle)
    rigid = build_roll_model(modes, aero, vehicle.flight)
    coupled = build_roll_model(modes, aero, vehicle.flight, fins=fins)
    return vehicle, modes, aero, fins[0], rigid, coupled


def test_the_roll_models_twist_convention_is_the_local_roll_rate(setup) -> None:
    """The rigid-fin roll model damps ``p_j = p + theta_k(s_j) gamma_k'``: on the ``p`` row
    of its ``A1`` the ``gamma_dot_k`` entry is ``theta_k(s_j)`` times the ``p`` entry (the
    fin set the only roll damper). This is the sign the fin's root must follow."""
    _, modes, aero, _, rigid, _ = setup
    (damper,) = aero.roll_dampers
    theta = np.atleast_2d(modes.torsion_twist(np.array([damper.station])))[:, 0]
    n = modes.n_torsion
    row = rigid.A1[0]
    assert row[0] < 0.0  # the fins damp the roll rate
    assert row[1 + n : 1 + 2 * n] == pytest.approx(theta * row[0], rel=1e-12)
    assert np.all(np.abs(theta) > 0.1)  # both torsion modes twist the tail


def test_the_fin_modes_feel_the_local_roll_at_their_root(setup) -> None:
    """A unit ``p``, ``gamma_k`` or ``gamma_dot_k`` with the fin at rest: each fin mode is
    driven by the root's roll acceleration ``psi_f''`` (inertia) and by the carried incidence
    ``-(r + y)(p + theta_k(s_f) gamma_k')/u`` (a roll angle or twist changes no incidence)."""
    vehicle, modes, _, fin, _, coupled = setup
    flight = vehicle.flight
    fin_modes = fin.integrals.modes
    x, y, weight = fin_modes.quadrature(32)
    w, _, _ = fin_modes.shapes(x, y)
    rho_h = 1850.0 * 0.0032 * weight
    radius = fin.body_radius + y
    theta_f = np.atleast_2d(modes.torsion_twist(np.array([fin.station])))[:, 0]
    n, nf, u = modes.n_torsion, fin_modes.count, flight.speed
    a_k, _ = pressure_factors(flight.mach)
    start = 1 + 2 * n
    A = coupled.state_matrix(QBAR)
    columns = [(0, 1.0)]  # p: local roll rate 1
    columns += [(1 + k, 0.0) for k in range(n)]  # gamma_k: no rate
    columns += [(1 + n + k, theta_f[k]) for k in range(n)]  # gamma_dot_k: theta_k(s_f)
    for column, rate in columns:
        dx = A[:, column]
        root = dx[0] + theta_f @ dx[1 + n : start]  # the root's roll acceleration
        eta_dd = dx[start + nf : start + 2 * nf]
        lhs = fin_modes.generalized_mass * eta_dd + (w * rho_h) @ (radius * root)
        rhs = QBAR * a_k * (w @ (weight * (-radius * rate / u)))
        scale = max(np.max(np.abs(rhs)), np.max(np.abs(fin_modes.generalized_mass * eta_dd)))
        assert np.allclose(lhs, rhs, rtol=1e-8, atol=1e-8 * scale), column


def test_each_torsion_mode_takes_the_fin_through_the_twist_at_its_root(setup) -> None:
    """A unit fin displacement (and velocity), the body at rest: torsion mode ``k`` is
    driven by the fin's lift moment and its relative inertia, both through the twist
    ``theta_k(s_f)`` at the root, in the sense the rigid roll takes them (N = 4 panels)."""
    vehicle, modes, _, fin, _, coupled = setup
    flight = vehicle.flight
    fin_modes = fin.integrals.modes
    x, y, weight = fin_modes.quadrature(32)
    w, dwdx, _ = fin_modes.shapes(x, y)
    rho_h = 1850.0 * 0.0032 * weight
    radius = fin.body_radius + y
    theta_f = np.atleast_2d(modes.torsion_twist(np.array([fin.station])))[:, 0]
    n, nf, u, N = modes.n_torsion, fin_modes.count, flight.speed, 4.0
    a_k, a_c = pressure_factors(flight.mach)
    start = 1 + 2 * n
    A = coupled.state_matrix(QBAR)
    lifts = ((start, -a_k * dwdx[0] * weight), (start + nf + 1, -a_c * w[1] / u * weight))
    for column, lift in lifts:
        dx = A[:, column]
        fin_w = dx[start + nf : start + 2 * nf] @ w  # the fin's relative acceleration
        moment = N * QBAR * np.sum(radius * lift)  # the fin lift's moment about the axis
        inertia = N * np.sum(rho_h * radius * fin_w)
        for k in range(n):
            modal = modes.torsion_generalized_inertia[k] * dx[1 + n + k] + theta_f[k] * inertia
            assert modal == pytest.approx(theta_f[k] * moment, rel=1e-8, abs=1e-9 * abs(moment))

"""The commanded terms of a hinged control fin in the pitch channel (model/fin_channels.py),
each against docs/theory.md's statement ("Flexible fins coupled with the body", the module
notes of model/fin_channels.py), written here on the planform's quadrature points rather
than from the planform moments the code uses:

- the actuator's spring ``k (theta - delta)`` on the rotation ``theta = sum_i r_i eta_i``
  gives mode ``i`` the generalised force ``k r_i delta``: ``control_static = k r``;
- the rigid fins' control force stays on the body, so the strip lift of the commanded
  rotation comes off it: ``w = (x_h - x) delta``, ``dw/dx = -delta``, the load
  ``-qbar a_k dw/dx = qbar a_k delta`` per unit area, its work along the body's carried
  motion ``Psi`` taken off: ``control_body_k = -a_k int Psi_k(x, y) dA``;
- the hinge rotor turns with the fin's rotation and with the section's slope (``q' +
  phi_j'(s_f) zeta_j''``): the inertia coupling gains ``I_r r_i (0, 1, phi_j'(s_f))``.

A sign or a factor flipped in any one of them fails here (the open-loop limit test in
tests/validation/test_fin_coupled.py sends no command through the spring).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from servoelastic.aero.model import aerodynamics
from servoelastic.case import load_case
from servoelastic.fins.aero import pressure_factors
from servoelastic.model.fin_channels import flexible_fins, pitch_body_rows, pitch_fin_terms
from servoelastic.model.fin_coupling import fin_rows
from servoelastic.model.pitch import pitch_airframe
from servoelastic.structure.modes import free_free_modes
from servoelastic.vehicle.fins import FinPlate

STIFFNESS, ROTOR = 400.0, 3e-3  # N m/rad, kg m^2: the rotation mode is the lowest of the six


@pytest.fixture(scope="module")
def hinged():
    vehicle = load_case(None)
    hinged_plate = FinPlate.isotropic(
        0.0032, 18.6e9, 0.12, 1850.0, modes=6, coupled=True, root="hinged",
        hinge_station=0.4, actuator_stiffness=STIFFNESS, hinge_inertia=ROTOR,
    )  # fmt: skip
    aero = vehicle.aerodynamics
    assert aero is not None and "pitch" in aero.fin_sets[0].control
    sets = (replace(aero.fin_sets[0], plate=hinged_plate), *aero.fin_sets[1:])
    vehicle = replace(vehicle, aerodynamics=replace(aero, fin_sets=sets))
    (fin,) = flexible_fins(vehicle)
    assert "rotation-1" in fin.integrals.modes.kinds
    modes = free_free_modes(vehicle.structure, 4, 1)
    return fin, modes


def test_the_spring_carries_the_command(hinged) -> None:
    fin, modes = hinged
    terms = pitch_fin_terms(fin, modes, 600.0, 2.0, "pitch", closed=True)
    r = np.asarray(fin.integrals.modes.rotation)
    np.testing.assert_allclose(terms.control_static, STIFFNESS * r, rtol=1e-14)
    assert np.max(np.abs(r)) > 0.1  # the rotation mode turns the fin
    np.testing.assert_array_equal(terms.control, 0.0)  # no rigid turn of the plate itself
    opened = pitch_fin_terms(fin, modes, 600.0, 2.0, "pitch", closed=False)
    np.testing.assert_array_equal(opened.control_static, 0.0)
    np.testing.assert_array_equal(opened.control_body, 0.0)


def test_the_commanded_strip_lift_comes_off_the_body(hinged) -> None:
    fin, modes = hinged
    mach, speed = 2.0, 600.0
    a_k, _ = pressure_factors(mach)
    terms = pitch_fin_terms(fin, modes, speed, mach, "pitch", closed=True)
    x, _, weight = fin.integrals.modes.quadrature(24)  # the pitch motion is uniform in y
    n = modes.n_bending
    s_f, s_le, s_cg = fin.station, fin.root_leading_edge, modes.cg_station
    phi = np.asarray(modes.bending_shape(np.array([s_f]))).reshape(n)
    slope = np.asarray(modes.bending_slope(np.array([s_f]))).reshape(n)
    # the carried motion along +w (up) per body acceleration: heave, pitch, each bending mode
    up = np.vstack(
        [
            -np.ones_like(x),
            -((s_le - s_cg) + x),
            *(-(phi[j] + (s_le - s_f) * slope[j] + slope[j] * x) for j in range(n)),
        ]
    )
    expected = -a_k * up @ weight
    np.testing.assert_allclose(terms.control_body, expected, rtol=1e-12, atol=1e-15)


def test_the_rotor_turns_with_the_fin_and_the_section(hinged) -> None:
    fin, modes = hinged
    terms = pitch_fin_terms(fin, modes, 600.0, 2.0, "pitch", closed=True)
    rigid = replace(fin, integrals=replace(fin.integrals, hinge_inertia=0.0))
    without = pitch_fin_terms(rigid, modes, 600.0, 2.0, "pitch", closed=True)
    r = np.asarray(fin.integrals.modes.rotation)
    slope = np.asarray(modes.bending_slope(np.array([fin.station]))).reshape(modes.n_bending)
    rotor = np.array([0.0, 1.0, *slope])
    np.testing.assert_allclose(terms.inertia - without.inertia, ROTOR * np.outer(r, rotor))


def test_the_commanded_terms_join_the_rows_as_the_other_loads(hinged) -> None:
    """In the channel's rows (``fin_rows``, accelerations of their own state, before ``E`` is
    solved for), the spring's command and the strip lift taken off the body are scaled as
    every other load: on a fin mode's row the generalised force over its generalised mass
    (as the fin's own aerodynamic stiffness), on body row ``k`` by ``n_p / (D_k mult_k)``
    (as the fin's elastic lift on the body); the rigid airframe's own command stays."""
    fin, modes = hinged
    speed, mach = 600.0, 2.0
    vehicle = load_case(None)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    airframe = pitch_airframe(modes, aero, speed)
    body = pitch_body_rows(modes, speed)
    terms = pitch_fin_terms(fin, modes, speed, mach, "pitch", closed=True)
    assert np.max(np.abs(terms.control_static)) > 0.0 and np.max(np.abs(terms.control_body)) > 0.0
    rows = fin_rows(airframe, body, (terms,))
    nb, n = airframe.A0.shape[0], terms.count
    ie, ir = slice(nb, nb + n), slice(nb + n, nb + 2 * n)
    cols = np.asarray(body.cols)
    on_fin = 1.0 / terms.mass
    on_body = terms.weight / (body.scale * body.mult)
    # the scalings, read from the fin's own loads the rows carry
    np.testing.assert_allclose(rows.A1[ir, ie], on_fin[:, None] * terms.stiffness, rtol=1e-14)
    np.testing.assert_allclose(rows.A1[cols, ie], on_body[:, None] * terms.lift, rtol=1e-14)
    # the command through the spring, on the fin's rows only (the airframe has no static part)
    assert airframe.static_control is None and rows.static is not None
    expected_static = np.zeros(rows.static.size)
    expected_static[ir] = on_fin * terms.control_static
    np.testing.assert_allclose(rows.static, expected_static, rtol=1e-14, atol=0.0)
    # the commanded strip lift off the body, beside the rigid fins' command
    added = rows.control.copy()
    added[:nb] -= airframe.control
    expected = np.zeros(rows.control.size)
    expected[cols] = on_body * terms.control_body
    np.testing.assert_allclose(added, expected, rtol=1e-12, atol=1e-12 * np.max(np.abs(expected)))

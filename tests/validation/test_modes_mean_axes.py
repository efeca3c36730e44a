"""Mean axes and orthogonality of the free-free modes of a non-uniform vehicle with
point masses, checked by quadrature independent of the finite-element mass matrix.

Source: the mean-axes conditions of Bilimoria & Schmidt (the paper's ref. [6];
docs/theory.md, "Mean axes"): zero linear and angular momentum of the elastic motion,
``int m phi ds + sum m_p phi(s_p) = 0`` and
``int m (s - s_cg) phi ds + sum [m_p (s_p - s_cg) phi(s_p) + I_p phi'(s_p)] = 0``
(the last term is the point masses' own rotary inertia, part of the model), and for
torsion ``int I_x theta ds + sum J_p theta(s_p) = 0``; orthogonality of normal modes
with respect to the same kinetic energy.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from servoelastic.case import load_case
from servoelastic.structure.modes import free_free_modes

CASE = Path(__file__).parents[1] / "data" / "structure_nonuniform.toml"


@pytest.fixture(scope="module")
def vehicle():
    structure = load_case(CASE).structure
    return structure, free_free_modes(structure, 6, 6)


def _quadrature(nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """5-point Gauss rule on every element: exact for the degree-7 integrands below
    (linear table times two cubics), independent of the code's element matrices."""
    x, w = np.polynomial.legendre.leggauss(5)
    a, b = nodes[:-1, None], nodes[1:, None]
    s = 0.5 * (a + b) + 0.5 * (b - a) * x[None, :]
    return s.ravel(), (0.5 * (b - a) * w[None, :]).ravel()


def test_bending_modes_carry_no_momentum(vehicle) -> None:
    """Both mean-axes integrals vanish to 1e-11 of their absolute-value scale
    (rounding; the elastic modes are projected out of the rigid ones exactly)."""
    structure, modes = vehicle
    s, w = _quadrature(modes.nodes)
    m = np.interp(s, structure.station, structure.mass_per_length)
    phi = modes.bending_shape(s)
    pm = structure.point_masses
    sp = np.array([p.station for p in pm])
    mp = np.array([p.mass for p in pm])
    ip = np.array([p.pitch_inertia for p in pm])
    phi_p = modes.bending_shape(sp)
    slope_p = modes.bending_slope(sp)
    arm, arm_p = s - modes.cg_station, sp - modes.cg_station
    linear = phi @ (m * w) + phi_p @ mp
    angular = phi @ (m * arm * w) + phi_p @ (mp * arm_p) + slope_p @ ip
    scale_lin = np.abs(phi) @ (m * w) + np.abs(phi_p) @ mp
    scale_ang = np.abs(phi) @ (m * np.abs(arm) * w) + np.abs(phi_p) @ (mp * np.abs(arm_p))
    assert np.all(np.abs(linear) <= 1e-11 * scale_lin)
    assert np.all(np.abs(angular) <= 1e-11 * scale_ang)


def test_bending_modes_are_orthogonal_with_their_generalised_mass(vehicle) -> None:
    """int m phi_i phi_j + sum (m_p phi_i phi_j + I_p phi_i' phi_j') = delta_ij M_i,
    to 1e-10 relative (the quadrature is exact; rounding only)."""
    structure, modes = vehicle
    s, w = _quadrature(modes.nodes)
    m = np.interp(s, structure.station, structure.mass_per_length)
    phi = modes.bending_shape(s)
    sp = np.array([p.station for p in structure.point_masses])
    phi_p, slope_p = modes.bending_shape(sp), modes.bending_slope(sp)
    mp = np.array([p.mass for p in structure.point_masses])
    ip = np.array([p.pitch_inertia for p in structure.point_masses])
    gram = (phi * (m * w)) @ phi.T + (phi_p * mp) @ phi_p.T + (slope_p * ip) @ slope_p.T
    expected = np.diag(modes.bending_generalized_mass)
    np.testing.assert_allclose(gram, expected, atol=1e-10 * expected.max())


def test_torsion_modes_carry_no_angular_momentum(vehicle) -> None:
    """int I_x theta ds + sum J_p theta(s_p) = 0 and torsion orthogonality, to 1e-11
    (5-point Gauss is exact for linear I_x times two quadratics)."""
    structure, modes = vehicle
    s, w = _quadrature(modes.nodes)
    ix = np.interp(s, structure.station, structure.roll_inertia_per_length)
    theta = modes.torsion_twist(s)
    sp = np.array([p.station for p in structure.point_masses])
    jp = np.array([p.roll_inertia for p in structure.point_masses])
    theta_p = modes.torsion_twist(sp)
    momentum = theta @ (ix * w) + theta_p @ jp
    scale = np.abs(theta) @ (ix * w) + np.abs(theta_p) @ jp
    assert np.all(np.abs(momentum) <= 1e-11 * scale)
    gram = (theta * (ix * w)) @ theta.T + (theta_p * jp) @ theta_p.T
    expected = np.diag(modes.torsion_generalized_inertia)
    np.testing.assert_allclose(gram, expected, atol=1e-10 * expected.max())


def test_modes_satisfy_their_own_rayleigh_quotient(vehicle) -> None:
    """omega_i^2 M_i = int EI phi_i''^2 ds, an independent check of the eigenpairs.

    The curvature is a central difference of the slope, which is quadratic inside an
    element, so the difference is exact but for rounding (eps / step ~ 1e-8 relative);
    the 5-point rule is exact; tolerance 1e-6."""
    structure, modes = vehicle
    s, w = _quadrature(modes.nodes)
    ei = np.interp(s, structure.station, structure.bending_stiffness)
    # Gauss points are interior, so s -/+ step stays inside one element
    step = 1e-6 * np.min(np.diff(modes.nodes))
    lo = np.clip(s - step, modes.first_station, modes.last_station)
    hi = np.clip(s + step, modes.first_station, modes.last_station)
    curvature = (modes.bending_slope(hi) - modes.bending_slope(lo)) / (hi - lo)
    strain = (curvature**2) @ (ei * w)
    kinetic = modes.bending_frequency**2 * modes.bending_generalized_mass
    np.testing.assert_allclose(strain, kinetic, rtol=1e-6)

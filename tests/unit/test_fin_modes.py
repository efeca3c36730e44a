"""Fin modes (fins/modes.py): the shapes and masses the flutter analysis takes, the quadrature,
the hinged fin's limits, the names of the modes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from servoelastic.fins.kinds import mode_kinds, sign_changes
from servoelastic.fins.modes import FinGeometry, FinModes, fin_modes
from servoelastic.vehicle import FinSet
from servoelastic.vehicle.fins import FinPlate

GEOMETRY = FinGeometry(root_chord=0.25, tip_chord=0.1, span=0.15, sweep=0.12)
TAPERED = FinPlate(0.004, 0.002, e1=30e9, e2=18e9, g12=5e9, nu12=0.2, density=1850.0)


def _hinged(stiffness: float, e_scale: float = 1.0, rotor: float = 2e-4) -> FinPlate:
    return FinPlate.isotropic(
        0.003,
        18.6e9 * e_scale,
        0.12,
        1850.0,
        root="hinged",
        hinge_station=0.4,
        actuator_stiffness=stiffness,
        hinge_inertia=rotor,
    )


def _mass_matrix(modes: FinModes, plate: FinPlate) -> np.ndarray:
    """int rho h w_i w_j dA by the planform's quadrature and shapes() (exact: the integrand
    is a polynomial of degree 2 (order + 2) + 1 in the mapped coordinates, integrated there
    by a rule of that order)."""
    x, y, weights = modes.quadrature(2 * modes.order + 8)
    w = modes.shapes(x, y)[0]
    h = plate.root_thickness + (plate.tip_thickness - plate.root_thickness) * y / GEOMETRY.span
    return (w * (plate.density * h * weights)) @ w.T


def test_generalised_masses_are_the_shapes_masses() -> None:
    """int rho h w_i w_j dA over the shapes() is diag(generalized_mass): the shapes are
    mass-orthogonal and the masses belong to the shapes as returned (largest |w| = 1)."""
    modes = fin_modes(GEOMETRY, TAPERED, 8)
    mass = _mass_matrix(modes, TAPERED)
    assert np.diag(mass) == pytest.approx(modes.generalized_mass, rel=1e-9)
    off = mass - np.diag(np.diag(mass))
    assert np.max(np.abs(off)) < 1e-9 * np.max(modes.generalized_mass)
    # a thin plate's modal mass is a fraction of the plate's mass (1/4 for a uniform beam)
    total = TAPERED.density * 0.003 * GEOMETRY.area
    assert 0.05 * total < modes.generalized_mass[0] < 0.5 * total


def test_shapes_normalised_and_slopes_are_derivatives() -> None:
    """The largest |w| over the planform is 1 (positive), and dw/dx, dw/dy are the
    derivatives of w (central differences, 1e-6 m)."""
    modes = fin_modes(GEOMETRY, TAPERED, 6)
    xi, eta = np.meshgrid(np.linspace(0, 1, 41), np.linspace(0, 1, 41), indexing="ij")
    x, y = GEOMETRY.trapezoid().to_physical(xi.ravel(), eta.ravel())
    w = modes.shapes(x, y)[0]
    assert np.max(w, axis=1) == pytest.approx(1.0, abs=2e-3)
    assert np.all(np.max(np.abs(w), axis=1) < 1.0 + 2e-3)
    px, py = np.array([0.15, 0.2]), np.array([0.05, 0.12])
    _, w_x, w_y = modes.shapes(px, py)
    step = 1e-6
    dx = (modes.shapes(px + step, py)[0] - modes.shapes(px - step, py)[0]) / (2 * step)
    dy = (modes.shapes(px, py + step)[0] - modes.shapes(px, py - step)[0]) / (2 * step)
    assert w_x == pytest.approx(dx, rel=1e-5, abs=1e-6)
    assert w_y == pytest.approx(dy, rel=1e-5, abs=1e-6)


def test_root_is_clamped() -> None:
    """w = dw/dx = dw/dy = 0 along the root chord (y = 0)."""
    modes = fin_modes(GEOMETRY, TAPERED, 5)
    x = np.linspace(0.0, GEOMETRY.root_chord, 7)
    for values in modes.shapes(x, np.zeros_like(x)):
        assert np.max(np.abs(values)) < 1e-12


def test_quadrature_exact_on_the_trapezoid() -> None:
    """Area (c_r + c_t) b / 2, and the first and second moments of the trapezoid in closed
    form: int y dA = b^2 (c_r + 2 c_t) / 6; int x^2 y^2 dA from the exact antiderivative."""
    modes = fin_modes(GEOMETRY, TAPERED, 1)
    x, y, w = modes.quadrature(4)
    c_r, c_t, b, s = 0.25, 0.1, 0.15, 0.12
    assert np.sum(w) == pytest.approx(0.5 * (c_r + c_t) * b, rel=1e-14)
    assert np.sum(w * y) == pytest.approx(b**2 * (c_r + 2 * c_t) / 6, rel=1e-14)

    def lead(t: float) -> float:
        return s * t / b

    def trail(t: float) -> float:
        return c_r + (s + c_t - c_r) * t / b

    ys = np.linspace(0.0, b, 20001)
    inner = (np.array([trail(t) for t in ys]) ** 3 - np.array([lead(t) for t in ys]) ** 3) / 3
    exact = np.trapezoid(inner * ys**2, ys)  # converged Simpson-level check, 1e-8
    assert np.sum(w * x**2 * y**2) == pytest.approx(exact, rel=1e-7)


def test_stiff_actuator_is_the_clamped_fin() -> None:
    """A hinged fin on an actuator 1e6 x stiffer than the plate's root torsion has the clamped
    fin's modes (the hinge rotation's share of the elastic modes ~ 1e-6)."""
    clamped = fin_modes(GEOMETRY, FinPlate.isotropic(0.003, 18.6e9, 0.12, 1850.0), 6)
    hinged = fin_modes(GEOMETRY, _hinged(1e10), 6)
    assert hinged.frequencies == pytest.approx(clamped.frequencies, rel=1e-5)
    assert hinged.kinds == clamped.kinds
    assert np.max(np.abs(hinged.rotation)) < 1e-4


def test_soft_actuator_stiff_plate_rotation_frequency() -> None:
    """A plate 1e4 x stiffer on a soft actuator: the rotation mode is the rigid fin on the
    spring, omega = sqrt(k / (I_fin + I_rotor)), I_fin = int rho h (x - x_h)^2 dA about the
    hinge line (here by the quadrature, exact for the quadratic integrand); 1e-4 covers the
    plate's residual flexibility, (omega / omega_elastic)^2 ~ 1e-5."""
    k, rotor = 50.0, 2e-4
    plate = _hinged(k, e_scale=1e4, rotor=rotor)
    modes = fin_modes(GEOMETRY, plate, 3)
    x, _, weights = modes.quadrature(4)
    fin_inertia = float(np.sum(plate.density * 0.003 * weights * (x - 0.4 * 0.25) ** 2))
    assert modes.frequencies[0] == pytest.approx(math.sqrt(k / (fin_inertia + rotor)), rel=1e-4)
    assert modes.kinds[0] == "rotation-1"
    assert "rotation-2" not in modes.kinds
    # the shape is the rigid rotation: w = (x_h - x) theta, leading edge up
    px = np.array([0.0, 0.1, 0.25])
    w, w_x, _ = modes.shapes(px, np.full(3, 0.05))
    assert w[0] == pytest.approx(modes.rotation[0] * (0.1 - px), rel=1e-3, abs=1e-4)
    assert w_x[0] == pytest.approx(-modes.rotation[0], rel=1e-3)
    # its generalised mass includes the rotor: (I_fin + I_rotor) theta^2
    assert modes.generalized_mass[0] == pytest.approx(
        (fin_inertia + rotor) * modes.rotation[0] ** 2, rel=1e-4
    )


def test_rotor_inertia_lowers_the_rotation_mode() -> None:
    """More rotor inertia, lower rotation frequency (it enters the mass, not the stiffness)."""
    light = fin_modes(GEOMETRY, _hinged(50.0, rotor=1e-4), 1).frequencies[0]
    heavy = fin_modes(GEOMETRY, _hinged(50.0, rotor=1e-3), 1).frequencies[0]
    assert heavy < 0.8 * light


def test_square_plate_kinds() -> None:
    """The cantilever square plate's first five: 1st bending, 1st torsion, 2nd bending,
    chordwise bending (two nodal lines along the span), 2nd torsion (Leissa 1973, fig. of the
    C-F-F-F nodal patterns)."""
    modes = fin_modes(
        FinGeometry(1.0, 1.0, 1.0, 0.0), FinPlate.isotropic(1e-3, 70e9, 0.3, 2700.0), 5
    )
    assert modes.kinds == ("bending-1", "torsion-1", "bending-2", "chordwise-1", "torsion-2")


def test_kinds_from_synthetic_shapes_and_unique() -> None:
    """Nodal counting on analytic shapes: w = eta^2 (bending-1), eta^2 (1 - 2 xi)
    (torsion-1), eta^2 (eta - 0.6) (bending-2); a repeated family gets the next index."""
    g = np.linspace(0, 1, 21)
    xi, eta = np.meshgrid(g, g, indexing="ij")
    shapes = np.array([eta**2, eta**2 * (1 - 2 * xi), eta**2 * (eta - 0.6), eta**2]).reshape(4, -1)
    shapes /= np.max(np.abs(shapes), axis=1, keepdims=True)
    assert mode_kinds(shapes, 21) == ("bending-1", "torsion-1", "bending-2", "bending-3")
    assert mode_kinds(shapes[:1], 21, np.array([0.9])) == ("rotation-1",)
    assert sign_changes(np.array([1.0, 0.01, -0.01, 0.5, -1.0])) == 1


def test_geometry_of_a_fin_set() -> None:
    """FinGeometry.of maps the fin set's tip offset to the sweep."""
    fin_set = FinSet("tail", 4, 2.0, 0.3, 0.1, 0.12, 0.15)
    assert FinGeometry.of(fin_set) == FinGeometry(0.3, 0.1, 0.12, 0.15)


def test_hinged_generalised_masses_include_the_rotor() -> None:
    """A hinged fin on a mid-stiffness actuator (rotation and bending mixed): the shapes from
    shapes() (rigid rotation (x_h - x) theta plus the plate) and the rotor's I_r theta_i
    theta_j are mass-orthogonal with diag = generalized_mass. A wrong sign of the rotation's
    mass coupling gives non-orthogonal shapes."""
    plate = _hinged(300.0, rotor=2e-4)
    modes = fin_modes(GEOMETRY, plate, 6)
    assert np.max(np.abs(modes.rotation)) > 1.0  # the rotation takes part (rad per m)
    x, y, weights = modes.quadrature(2 * modes.order + 8)
    w = modes.shapes(x, y)[0]
    mass = (w * (plate.density * 0.003 * weights)) @ w.T + 2e-4 * np.outer(
        modes.rotation, modes.rotation
    )
    assert np.diag(mass) == pytest.approx(modes.generalized_mass, rel=1e-9)
    off = mass - np.diag(np.diag(mass))
    assert np.max(np.abs(off)) < 1e-9 * np.max(modes.generalized_mass)


def test_coupling_mass_moments_weigh_the_tapered_thickness() -> None:
    # fins.coupling.coupling_integrals against an independent tensor Gauss rule over the
    # trapezoid (tests/fin_fixtures.py), the plate's thickness linear from 4 mm at the root
    # to 2 mm at the tip: mass_moments[:, j] = int rho t(y) w_i (1, x, y)_j dA. A thickness
    # taken at y * b instead of y / b (b = 0.15 m) moves the entries by 3 to 70 % (54 % of the
    # largest).
    from fin_fixtures import Trapezoid, trapezoid_rule
    from servoelastic.fins.coupling import coupling_integrals

    modes = fin_modes(GEOMETRY, TAPERED, 4)
    got = coupling_integrals(modes, TAPERED)
    x, y, weight = trapezoid_rule(
        Trapezoid(GEOMETRY.root_chord, GEOMETRY.tip_chord, GEOMETRY.span, GEOMETRY.sweep), 24
    )
    w, dwdx, _ = modes.shapes(x, y)
    t = 0.004 + (0.002 - 0.004) * y / GEOMETRY.span
    fields = np.vstack([np.ones_like(x), x, y])
    np.testing.assert_allclose(got.mass_moments, (w * 1850.0 * t * weight) @ fields.T, rtol=1e-9)
    np.testing.assert_allclose(got.area_moments, (w * weight) @ fields.T, rtol=1e-9)
    np.testing.assert_allclose(got.slope_moments, (dwdx * weight) @ fields.T, rtol=1e-9, atol=1e-15)
    area = 0.5 * (GEOMETRY.root_chord + GEOMETRY.tip_chord) * GEOMETRY.span
    assert got.planform_moments[0] == pytest.approx(area, rel=1e-12)


def test_the_span_count_reads_both_chordwise_edges() -> None:
    # a first bending shape whose sign changes across the span only along the trailing edge
    # row (xi = 1): the count takes the larger of the two edges, so it is bending-2, not -1
    points = 9
    eta = np.linspace(0.0, 1.0, points)
    grid = np.tile(eta**2, (points, 1))
    grid[-1] = np.where(eta < 0.5, -eta, eta)  # the trailing edge row changes sign
    assert mode_kinds(grid.reshape(1, -1), points) == ("bending-2",)
    assert mode_kinds(np.tile(eta**2, (points, 1)).reshape(1, -1), points) == ("bending-1",)


def test_the_planform_area_is_the_trapezoids() -> None:
    assert GEOMETRY.area == pytest.approx(0.5 * (0.25 + 0.1) * 0.15, rel=1e-15)


def test_a_hinged_fins_modes_peak_at_plus_one_with_the_rotation() -> None:
    # fins/modes.py normalises each mode to a largest deflection of +1 over the planform,
    # the hinge rotation's rigid turn (x_h - x) theta included, as FinModes.shapes gives it
    modes = fin_modes(GEOMETRY, _hinged(50.0), 4)
    assert modes.hinge_x is not None and np.max(np.abs(modes.rotation)) > 0.0
    x, y, _ = modes.quadrature(24)
    w, _, _ = modes.shapes(x, y)
    for row in w:
        k = int(np.argmax(np.abs(row)))
        assert row[k] > 0.0
        # the peak lies on an edge: 0.97 to 0.99 at the interior quadrature points
        assert row[k] == pytest.approx(1.0, abs=0.05)

"""Element and global matrices of the beam and shaft elements."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from servoelastic.structure import fem, torsion
from servoelastic.structure.massprops import mass_properties
from servoelastic.structure.modes import rigid_bending_vectors
from servoelastic.vehicle import PointMass, Structure


def _beam(**kw) -> Structure:
    base = dict(
        station=np.array([0.0, 0.6, 2.0]),
        mass_per_length=np.array([2.0, 5.0, 3.0]),
        bending_stiffness=np.array([1e4, 4e4, 2e4]),
        torsional_stiffness=np.array([5e3, 1e4, 8e3]),
        roll_inertia_per_length=np.array([0.01, 0.03, 0.02]),
        point_masses=(PointMass(1.1, 2.0, 0.05, 0.01), PointMass(2.0, 1.0, 0.02, 0.0)),
    )
    base.update(kw)
    return Structure(**base)


def test_uniform_element_matches_textbook() -> None:
    """One uniform element: K = EI/h^3 [[12, 6h, -12, 6h], ...] and the consistent mass
    m h / 420 [[156, 22h, 54, -13h], ...] (Przemieniecki, Theory of Matrix Structural
    Analysis, Eqs. 5.116 and 11.32)."""
    h, ei, m = 0.7, 3.0e4, 2.5
    s = Structure(np.array([0.0, h]), np.array([m, m]), np.array([ei, ei]))
    k, mm = fem.bending_matrices(s, fem.build_mesh(s, 1))
    k_ref = (
        ei
        / h**3
        * np.array(
            [
                [12, 6 * h, -12, 6 * h],
                [6 * h, 4 * h**2, -6 * h, 2 * h**2],
                [-12, -6 * h, 12, -6 * h],
                [6 * h, 2 * h**2, -6 * h, 4 * h**2],
            ]
        )
    )
    m_ref = (
        m
        * h
        / 420
        * np.array(
            [
                [156, 22 * h, 54, -13 * h],
                [22 * h, 4 * h**2, 13 * h, -3 * h**2],
                [54, 13 * h, 156, -22 * h],
                [-13 * h, -3 * h**2, -22 * h, 4 * h**2],
            ]
        )
    )
    np.testing.assert_allclose(k.toarray(), k_ref, rtol=1e-13)
    np.testing.assert_allclose(mm.toarray(), m_ref, rtol=1e-13, atol=1e-15)


def test_linear_properties_integrated_exactly() -> None:
    """Tapered element: every entry equals an adaptive quadrature of its integrand."""
    s = Structure(np.array([0.0, 1.3]), np.array([1.0, 4.0]), np.array([2e3, 9e3]))
    mesh = fem.build_mesh(s, 1)
    k, mm = fem.bending_matrices(s, mesh)
    h = 1.3

    def n(x: float) -> np.ndarray:
        return fem.hermite_basis(np.array(x / h), np.array(h))

    def b(x: float) -> np.ndarray:
        return fem.hermite_basis_curvature(np.array(x / h), np.array(h))

    for i in range(4):
        for j in range(4):
            kij = quad(
                lambda x, i=i, j=j: (
                    np.interp(x, s.station, s.bending_stiffness) * b(x)[i] * b(x)[j]
                ),
                0,
                h,
            )[0]
            mij = quad(
                lambda x, i=i, j=j: np.interp(x, s.station, s.mass_per_length) * n(x)[i] * n(x)[j],
                0,
                h,
            )[0]
            assert k.toarray()[i, j] == pytest.approx(kij, rel=1e-11, abs=1e-9)
            assert mm.toarray()[i, j] == pytest.approx(mij, rel=1e-11, abs=1e-12)


def test_mesh_has_every_key_station_and_the_asked_size() -> None:
    s = _beam()
    mesh = fem.build_mesh(s, 37)
    assert mesh.nodes.size - 1 == 37
    for station in (0.0, 0.6, 1.1, 2.0):
        assert np.min(np.abs(mesh.nodes - station)) == 0.0
    assert np.all(np.diff(mesh.nodes) > 0)
    # fewer elements than intervals: one element per interval
    assert fem.build_mesh(s, 1).nodes.size - 1 == 3
    assert fem.build_mesh(s).nodes.size - 1 == fem.DEFAULT_ELEMENTS


def test_rigid_modes_strain_free_and_carry_the_mass_properties() -> None:
    """K r = 0 for heave and pitch; R^T M R = diag(mass, pitch inertia about the CG)."""
    s = _beam()
    mesh = fem.build_mesh(s, 40)
    k, m = fem.bending_matrices(s, mesh)
    props = mass_properties(s)
    rigid = rigid_bending_vectors(mesh, props.cg_station)
    assert np.max(np.abs(k @ rigid)) <= 1e-9 * abs(k).max()
    gram = rigid.T @ (m @ rigid)
    np.testing.assert_allclose(
        gram, np.diag([props.mass, props.pitch_inertia]), rtol=1e-12, atol=1e-12 * props.mass
    )


def test_torsion_rigid_roll() -> None:
    """K 1 = 0 and 1^T M 1 = roll inertia; each quadratic element integrates exactly."""
    s = _beam()
    mesh = fem.build_mesh(s, 25)
    k, m = torsion.torsion_matrices(s, mesh)
    ones = np.ones(k.shape[0])
    assert np.max(np.abs(k @ ones)) <= 1e-10 * abs(k).max()
    assert ones @ (m @ ones) == pytest.approx(mass_properties(s).roll_inertia, rel=1e-13)


def test_torsion_without_data_raises() -> None:
    s = _beam(torsional_stiffness=None, roll_inertia_per_length=None)
    with pytest.raises(ValueError, match="torsional_stiffness"):
        torsion.torsion_matrices(s, fem.build_mesh(s, 10))


def test_energy_matches_matrix_quadratic_form() -> None:
    """The curvature-based energy equals X^T K X (coarse mesh: no cancellation)."""
    s = _beam()
    mesh = fem.build_mesh(s, 12)
    k, _ = fem.bending_matrices(s, mesh)
    x = np.random.default_rng(1).standard_normal((k.shape[0], 3))
    np.testing.assert_allclose(fem.bending_energy(s, mesh, x), x.T @ (k @ x), rtol=1e-10)
    kt, _ = torsion.torsion_matrices(s, mesh)
    y = np.random.default_rng(2).standard_normal((kt.shape[0], 3))
    np.testing.assert_allclose(torsion.torsion_energy(s, mesh, y), y.T @ (kt @ y), rtol=1e-10)


@pytest.mark.parametrize(
    ("total", "intervals", "counts"),
    [
        (11, [1.0, 1.0, 1.0], [4, 4, 3]),  # two left after the floors: one each, in order
        (12, [1.0, 2.0, 2.5], [2, 4, 6]),  # 2.18, 4.36, 5.45: remainders .18, .36, .45
        (6, [0.1, 0.1, 5.9], [1, 1, 4]),  # the floor of one each taken back from the long one
    ],
)
def test_elements_go_by_largest_remainders(total, intervals, counts) -> None:
    """The intervals share the elements in proportion to their lengths, the ones left after
    the floors going to the largest remainders, one each (docstring of ``build_mesh``)."""
    got = fem._allocate(total, np.array(intervals))
    assert got.tolist() == counts and int(got.sum()) == total


def test_the_merge_gap_is_a_fraction_of_the_length_between_the_ends() -> None:
    """``MERGE_GAP`` (1e-7) of the body's length, from its first to its last station: on a
    body from 1.0 to 3.0 m (2e-7 m), a point mass 1e-7 m past a station shares its node and
    one 3e-7 m past another keeps its own (a gap doubled, divided by the length, or taken
    from the ends' sum instead of their difference moves one of them)."""
    assert fem.MERGE_GAP == 1e-7
    s = _beam(
        station=np.array([1.0, 1.6, 2.5, 3.0]),
        mass_per_length=np.array([2.0, 5.0, 3.0, 3.0]),
        bending_stiffness=np.array([1e4, 4e4, 2e4, 2e4]),
        torsional_stiffness=np.array([5e3, 1e4, 8e3, 8e3]),
        roll_inertia_per_length=np.array([0.01, 0.03, 0.02, 0.02]),
        point_masses=(PointMass(1.6 + 1e-7, 1.0), PointMass(2.5 + 3e-7, 0.5)),
    )
    np.testing.assert_array_equal(fem.key_stations(s), [1.0, 1.6, 2.5, 2.5 + 3e-7, 3.0])


def test_a_station_finds_its_node_within_twice_the_merge_gap() -> None:
    """``node_index`` takes a station within ``2 MERGE_GAP`` of the length (first to last
    node) of a node as that node, where a merged key station lies, and refuses one further:
    on a mesh from 1.0 to 3.0 m, 4e-7 m."""
    mesh = fem.Mesh(nodes=np.array([1.0, 1.5, 2.2, 3.0]))
    assert fem.node_index(mesh, 2.2 + 3e-7) == 2
    assert fem.node_index(mesh, 1.5 - 3e-7) == 1
    with pytest.raises(ValueError, match=r"^station 2\.2000005\d* m is not a node of the mesh$"):
        fem.node_index(mesh, 2.2 + 5e-7)


def test_close_key_stations_share_a_node() -> None:
    """A point mass 1e-8 L from the nose or from a table station is put on that node
    (a sliver element would ruin the conditioning); frequencies are unaffected."""
    s = _beam(point_masses=(PointMass(1e-8, 1.0), PointMass(0.6 + 1e-9, 0.5)))
    keys = fem.key_stations(s)
    np.testing.assert_array_equal(keys, [0.0, 0.6, 2.0])
    from servoelastic.structure.modes import free_free_modes

    exact = _beam(point_masses=(PointMass(0.0, 1.0), PointMass(0.6, 0.5)))
    np.testing.assert_allclose(
        free_free_modes(s, 3, 2).bending_frequency,
        free_free_modes(exact, 3, 2).bending_frequency,
        rtol=1e-7,
    )


def test_torsion_dofs_sit_at_the_nodes_and_the_element_middles() -> None:
    """The quadratic torsion elements' dofs, in order: each node, then its element's middle
    (only the starting vectors of the torsion solve use these stations, so the modes alone
    would not notice a wrong one)."""
    mesh = fem.Mesh(nodes=np.array([1.0, 2.0, 4.0, 4.5]))
    assert torsion.torsion_size(mesh) == 7
    np.testing.assert_array_equal(torsion.dof_stations(mesh), [1.0, 1.5, 2.0, 3.0, 4.0, 4.25, 4.5])

"""Torsion finite elements: quadratic (three-node) elements with consistent roll inertia.

Degrees of freedom are interleaved ``[t0, m0, t1, m1, ..., t_n]`` (rad): ``t_i`` the twist
at mesh node ``i``, ``m_e`` the twist at the middle of element ``e``. Quadratic elements
make the frequencies converge as h^4 (the order of the bending elements) on any table,
where linear elements give h^2; the shape may kink at element ends, as it must at a
point mass with roll inertia (a concentrated inertia torque).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy import sparse

from servoelastic.structure.fem import (
    GAUSS_POINTS,
    GAUSS_WEIGHTS,
    Mesh,
    add_diagonal,
    assemble,
    gauss_point_energy,
    gauss_stations,
    node_index,
    table,
)
from servoelastic.structure.grain import grain_roll_inertia_per_length
from servoelastic.vehicle import FloatArray, Structure


def quadratic_basis(xi: FloatArray) -> FloatArray:
    """Shape functions at ``xi`` in [0, 1] for dofs (start, middle, end), shape (3, ...)."""
    return np.stack([(1.0 - xi) * (1.0 - 2.0 * xi), 4.0 * xi * (1.0 - xi), xi * (2.0 * xi - 1.0)])


def quadratic_basis_slope(xi: FloatArray, h: FloatArray) -> FloatArray:
    """d/ds of :func:`quadratic_basis` for elements of length ``h`` (m), 1/m."""
    return np.stack([(4.0 * xi - 3.0) / h, (4.0 - 8.0 * xi) / h, (4.0 * xi - 1.0) / h])


def torsion_size(mesh: Mesh) -> int:
    """Number of torsion dofs: nodes plus element middles."""
    return 2 * mesh.n_nodes - 1


def dof_stations(mesh: Mesh) -> FloatArray:
    """Station of every torsion dof, m (nodes and element middles, interleaved)."""
    out = np.empty(torsion_size(mesh))
    out[0::2] = mesh.nodes
    out[1::2] = 0.5 * (mesh.nodes[:-1] + mesh.nodes[1:])
    return out


def _require_data(structure: Structure) -> tuple[FloatArray, FloatArray]:
    if structure.torsional_stiffness is None or structure.roll_inertia_per_length is None:
        raise ValueError(
            "torsion modes need structure.torsional_stiffness and structure.roll_inertia_per_length"
        )
    return structure.torsional_stiffness, structure.roll_inertia_per_length


def torsion_matrices(structure: Structure, mesh: Mesh) -> tuple[sparse.csr_array, sparse.csr_array]:
    """Global torsion stiffness (N m/rad) and consistent roll-inertia (kg m^2) matrices.

    The 4-point Gauss rule is exact: GJ (linear) times two slopes (linear) is cubic, the
    roll inertia per length (linear) times two quadratics is quintic. Point masses add
    their roll inertia on their node's dof.

    Raises
    ------
    ValueError
        If the structure has no torsional stiffness or roll inertia per length.
    """
    gj_table, inertia_table = _require_data(structure)
    h = mesh.lengths[:, None]
    s = gauss_stations(mesh)
    xi = np.broadcast_to(GAUSS_POINTS[None, :], s.shape)
    n = quadratic_basis(xi)
    dn = quadratic_basis_slope(xi, h)
    weight = GAUSS_WEIGHTS[None, :] * h
    gj = table(structure, gj_table, s)
    ip = table(structure, inertia_table, s) + grain_roll_inertia_per_length(structure, s)
    k_el = np.einsum("ieg,jeg,eg->eij", dn, dn, gj * weight)
    m_el = np.einsum("ieg,jeg,eg->eij", n, n, ip * weight)
    size = torsion_size(mesh)
    index = [2 * node_index(mesh, pm.station) for pm in structure.point_masses]
    values = [pm.roll_inertia for pm in structure.point_masses]
    inertia = add_diagonal(assemble(m_el, 2, size), index, values)
    return assemble(k_el, 2, size), inertia


def torsion_energy(structure: Structure, mesh: Mesh, twists: FloatArray) -> FloatArray:
    """Torsion stiffness projected on ``twists`` (n_dofs, p): ``int GJ t_i' t_j' ds``, N m.

    From the twist rates at the Gauss points (see :func:`.fem.bending_energy` for why).
    """
    return torsion_energy_operator(structure, mesh)(twists)


def torsion_energy_operator(structure: Structure, mesh: Mesh) -> Callable[[FloatArray], FloatArray]:
    """:func:`torsion_energy` as a function of the twists only, its operator built once
    (see :func:`.fem.bending_energy_operator`)."""
    gj_table, _ = _require_data(structure)
    h = mesh.lengths[:, None]
    s = gauss_stations(mesh)
    xi = np.broadcast_to(GAUSS_POINTS[None, :], s.shape)
    dn = quadratic_basis_slope(xi, h)  # (3, n_el, n_g)
    dof = 2 * np.arange(mesh.n_nodes - 1)[:, None] + np.arange(3)[None, :]
    weight = table(structure, gj_table, s) * GAUSS_WEIGHTS[None, :] * h
    return gauss_point_energy(dn, dof, weight, torsion_size(mesh))

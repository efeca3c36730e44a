"""Finite elements of the free-free beam: the mesh and the bending (Hermite cubic) elements.

Pure functions that build the mesh and assemble the global stiffness and consistent
mass matrices from a :class:`~servoelastic.vehicle.Structure`. Stations ``s`` are metres
aft of the nose tip; bending degrees of freedom are interleaved ``[w0, w0', w1, w1', ...]``
(m, rad). Torsion elements are in :mod:`.torsion`.

Properties are linear between table stations and every table station is a node, so
within each element ``EI``, ``m``, ``GJ`` and the roll inertia per length are linear;
the Gauss rule below integrates the element matrices of such elements exactly.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import sparse

from servoelastic.structure.grain import grain_ends, grain_mass_per_length
from servoelastic.vehicle import FloatArray, Structure

#: Elements of the default mesh. Bending (Hermite cubics) and torsion (quadratic
#: elements) both converge as h^4: on a uniform beam the relative frequency error of
#: bending mode n is about (beta_n h)^4 / 1440, 6e-7 for mode 6 with 120 elements.
#: 200 leave a margin of two orders below the promised 1e-5 for the first six modes of
#: non-uniform tables with point masses (tests/validation/test_modes_convergence.py).
#: Every solve is banded, so the cost is ~10 ms.
DEFAULT_ELEMENTS = 200

#: Key stations closer than this fraction of the length are merged into one node.
MERGE_GAP = 1e-7

#: Gauss-Legendre rule on [0, 1]: 4 points integrate polynomials of degree 7 exactly,
#: the degree of (linear m) x (cubic N) x (cubic N) in the consistent mass matrix.
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(4)
GAUSS_POINTS: FloatArray = 0.5 * (_GAUSS_X + 1.0)
GAUSS_WEIGHTS: FloatArray = 0.5 * _GAUSS_W


@dataclass(frozen=True)
class Mesh:
    """Node stations (m), increasing; element ``e`` spans ``nodes[e] .. nodes[e + 1]``."""

    nodes: FloatArray

    @property
    def n_nodes(self) -> int:
        return int(self.nodes.size)

    @property
    def lengths(self) -> FloatArray:
        """Element lengths, m."""
        return np.diff(self.nodes)


def key_stations(structure: Structure) -> FloatArray:
    """Stations that must be nodes: every table station, point-mass station and grain end, m."""
    points = [pm.station for pm in structure.point_masses] + grain_ends(structure)
    keys = np.unique(np.concatenate([structure.station, np.asarray(points, dtype=float)]))
    # A sliver element (two key stations a hair apart) ruins the conditioning (its EI/h^3
    # dwarfs the rest: rounding reaches 2e-9 at 1e-7 L and the solve fails at 1e-8 L), so
    # stations closer than MERGE_GAP * L share one node. Moving a point mass by d changes
    # frequencies by up to ~1.5 d / L (a mass at the nose tip), 1.5e-7 at most.
    gap = MERGE_GAP * (keys[-1] - keys[0])
    kept = [float(keys[0])]
    for key in keys[1:-1]:
        if key - kept[-1] > gap and keys[-1] - key > gap:
            kept.append(float(key))
    kept.append(float(keys[-1]))  # the body ends are always nodes
    return np.asarray(kept)


def build_mesh(structure: Structure, elements: int | None = None) -> Mesh:
    """Mesh the body with nodes at every key station, elements distributed by length.

    Parameters
    ----------
    structure : Structure
        The beam; its ``elements`` is used when ``elements`` is None.
    elements : int or None
        Number of elements; ``None`` takes ``structure.elements`` or, failing that,
        :data:`DEFAULT_ELEMENTS`. The intervals between key stations share them in
        proportion to their lengths (largest remainders, at least one each), equal
        elements within an interval; the mesh has exactly
        ``max(elements, number of intervals)`` elements.

    Returns
    -------
    Mesh
    """
    target = elements if elements is not None else structure.elements
    if target is None:
        target = DEFAULT_ELEMENTS
    if target < 1:
        raise ValueError(f"elements = {target!r}: need at least one element")
    keys = key_stations(structure)
    intervals = np.diff(keys)
    counts = _allocate(max(int(target), intervals.size), intervals)
    pieces = [
        keys[i] + intervals[i] * np.arange(counts[i]) / counts[i] for i in range(intervals.size)
    ]
    nodes = np.concatenate([*pieces, keys[-1:]])
    return Mesh(nodes=nodes)


def _allocate(total: int, intervals: FloatArray) -> NDArray[np.int_]:
    """Split ``total`` elements over intervals in proportion to length, at least 1 each."""
    share = total * intervals / intervals.sum()
    counts = np.maximum(1, np.floor(share).astype(int))
    remainder = share - counts
    for _ in range(total - int(counts.sum())):
        i = int(np.argmax(remainder))
        counts[i] += 1
        remainder[i] -= 1.0
    while counts.sum() > total:  # the floor of 1 took elements from elsewhere
        i = int(np.argmin(np.where(counts > 1, remainder, np.inf)))
        counts[i] -= 1
        remainder[i] += 1.0
    return counts


def gauss_stations(mesh: Mesh) -> FloatArray:
    """Gauss-point stations, shape (n_elements, n_gauss), m."""
    return mesh.nodes[:-1, None] + mesh.lengths[:, None] * GAUSS_POINTS[None, :]


def table(structure: Structure, values: FloatArray, s: FloatArray) -> FloatArray:
    return np.interp(s, structure.station, values)


def hermite_basis(xi: FloatArray, h: FloatArray) -> FloatArray:
    """Hermite cubic shape functions at ``xi`` in [0, 1] of elements of length ``h`` (m).

    Returns shape (4, ...) for the dofs ``[w_a, w_a', w_b, w_b']`` (``w'`` in rad).
    """
    xi2 = xi * xi
    xi3 = xi2 * xi
    return np.stack(
        [
            1.0 - 3.0 * xi2 + 2.0 * xi3,
            h * (xi - 2.0 * xi2 + xi3),
            3.0 * xi2 - 2.0 * xi3,
            h * (xi3 - xi2),
        ]
    )


def hermite_basis_slope(xi: FloatArray, h: FloatArray) -> FloatArray:
    """d/ds of :func:`hermite_basis`, shape (4, ...), 1/m (translation) and - (slope)."""
    xi2 = xi * xi
    return np.stack(
        [
            (-6.0 * xi + 6.0 * xi2) / h,
            1.0 - 4.0 * xi + 3.0 * xi2,
            (6.0 * xi - 6.0 * xi2) / h,
            3.0 * xi2 - 2.0 * xi,
        ]
    )


def hermite_basis_curvature(xi: FloatArray, h: FloatArray) -> FloatArray:
    """d^2/ds^2 of :func:`hermite_basis`, shape (4, ...), 1/m^2 and 1/m."""
    return np.stack(
        [
            (-6.0 + 12.0 * xi) / h**2,
            (-4.0 + 6.0 * xi) / h,
            (6.0 - 12.0 * xi) / h**2,
            (6.0 * xi - 2.0) / h,
        ]
    )


def assemble(element_matrices: FloatArray, stride: int, size: int) -> sparse.csr_array:
    """Add element matrices (n_el, k, k) into the sparse global matrix of a chain whose
    element ``e`` owns dofs ``stride * e .. stride * e + k - 1``."""
    n_el, k, _ = element_matrices.shape
    dof = stride * np.arange(n_el)[:, None] + np.arange(k)[None, :]
    rows = np.broadcast_to(dof[:, :, None], element_matrices.shape).ravel()
    cols = np.broadcast_to(dof[:, None, :], element_matrices.shape).ravel()
    # coo -> csr sums duplicate entries, which is the assembly
    return sparse.coo_array((element_matrices.ravel(), (rows, cols)), shape=(size, size)).tocsr()


def add_diagonal(
    matrix: sparse.csr_array, index: list[int], values: list[float]
) -> sparse.csr_array:
    size = matrix.shape[0]
    extra = sparse.coo_array((values, (index, index)), shape=(size, size)).tocsr()
    return (matrix + extra).tocsr()


def node_index(mesh: Mesh, station: float) -> int:
    """Index of the node at ``station`` (m); the station must be a node."""
    i = int(np.argmin(np.abs(mesh.nodes - station)))
    if not np.isclose(
        mesh.nodes[i], station, rtol=0.0, atol=2 * MERGE_GAP * (mesh.nodes[-1] - mesh.nodes[0])
    ):
        raise ValueError(f"station {station!r} m is not a node of the mesh")
    return i


def bending_matrices(structure: Structure, mesh: Mesh) -> tuple[sparse.csr_array, sparse.csr_array]:
    """Global bending stiffness (N m^2 -> N/m, ...) and consistent mass (kg) matrices.

    The remaining propellant adds its uniform mass per length over each grain (see
    :mod:`.grain`). Point masses add their mass on the translation dof and their own pitch inertia
    (kg m^2) on the slope dof of their node. The distributed rotary inertia of the
    cross-sections is neglected (Euler-Bernoulli).

    Returns
    -------
    stiffness, mass : scipy.sparse.csr_array, shape (2 n_nodes, 2 n_nodes)
    """
    h = mesh.lengths[:, None]
    s = gauss_stations(mesh)
    xi = np.broadcast_to(GAUSS_POINTS[None, :], s.shape)
    ei = table(structure, structure.bending_stiffness, s)
    m = table(structure, structure.mass_per_length, s) + grain_mass_per_length(structure, s)
    n = hermite_basis(xi, h)  # (4, n_el, n_g)
    b = hermite_basis_curvature(xi, h)
    weight = GAUSS_WEIGHTS[None, :] * h  # (n_el, n_g)
    k_el = np.einsum("ieg,jeg,eg->eij", b, b, ei * weight)
    m_el = np.einsum("ieg,jeg,eg->eij", n, n, m * weight)
    stiffness = assemble(k_el, 2, 2 * mesh.n_nodes)
    index: list[int] = []
    values: list[float] = []
    for pm in structure.point_masses:
        i = node_index(mesh, pm.station)
        index += [2 * i, 2 * i + 1]
        values += [pm.mass, pm.pitch_inertia]
    mass = add_diagonal(assemble(m_el, 2, 2 * mesh.n_nodes), index, values)
    return stiffness, mass


def bending_energy(structure: Structure, mesh: Mesh, shapes: FloatArray) -> FloatArray:
    """Stiffness matrix projected on ``shapes``: ``X^T K X`` (N m), from curvatures.

    Evaluating ``int EI w_i'' w_j'' ds`` from the curvatures at the Gauss points avoids
    the cancellation of ``X^T (K X)`` for smooth shapes (K's entries grow as EI/h^3
    while a smooth shape's strain energy does not), so Rayleigh-Ritz frequencies stay
    accurate to ~1e-11 even on fine meshes.

    Parameters
    ----------
    shapes : ndarray, shape (2 n_nodes, p)
        Bending dof vectors as columns.
    """
    return bending_energy_operator(structure, mesh)(shapes)


def bending_energy_operator(structure: Structure, mesh: Mesh) -> Callable[[FloatArray], FloatArray]:
    """:func:`bending_energy` as a function of the shapes only, its operator built once.

    The curvatures at the Gauss points are a sparse linear map of the dofs (four dofs per
    element), so the subspace iteration's every pass costs one sparse product and one
    small dense one instead of rebuilding the basis and the stiffness table.
    """
    h = mesh.lengths[:, None]
    s = gauss_stations(mesh)
    xi = np.broadcast_to(GAUSS_POINTS[None, :], s.shape)
    b = hermite_basis_curvature(xi, h)  # (4, n_el, n_g)
    dof = 2 * np.arange(mesh.n_nodes - 1)[:, None] + np.arange(4)[None, :]
    weight = table(structure, structure.bending_stiffness, s) * GAUSS_WEIGHTS[None, :] * h
    return gauss_point_energy(b, dof, weight, 2 * mesh.n_nodes)


def gauss_point_energy(
    basis: FloatArray, dof: NDArray[np.int_], weight: FloatArray, size: int
) -> Callable[[FloatArray], FloatArray]:
    """``X -> sum_eg weight_eg (D X)_eg,u (D X)_eg,v``: the energy ``X^T K X`` of a field
    whose derivative at Gauss point ``g`` of element ``e`` is ``sum_k basis[k, e, g] X[dof[e,
    k]]``.

    Parameters
    ----------
    basis : ndarray, shape (k, n_el, n_g)
        The shape functions' derivative at the Gauss points.
    dof : ndarray of int, shape (n_el, k)
        Global dof of each element's local dof.
    weight : ndarray, shape (n_el, n_g)
        Stiffness times Gauss weight times element length.
    size : int
        Number of global dofs.
    """
    k, n_el, n_g = basis.shape
    rows = np.broadcast_to(np.arange(n_el * n_g).reshape(n_el, 1, n_g), (n_el, k, n_g))
    cols = np.broadcast_to(dof[:, :, None], (n_el, k, n_g))
    values = np.moveaxis(basis, 0, 1)  # (n_el, k, n_g), matching rows and cols
    derivative = sparse.csr_array(
        (values.ravel(), (rows.ravel(), cols.ravel())), shape=(n_el * n_g, size)
    )
    w = weight.reshape(-1, 1)

    def energy(shapes: FloatArray) -> FloatArray:
        field = derivative @ shapes  # (n_el * n_g, p)
        return np.asarray(field.T @ (w * field))

    return energy

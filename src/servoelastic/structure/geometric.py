"""Geometric stiffness of the beam under an axial load, and the follower-force term.

An axial compression ``P(s)`` (N) softens bending: the strain energy of a deflection
``w`` loses ``1/2 int P w'^2 ds``. On the Hermite mesh of :mod:`.fem` that is the
consistent matrix

    K_g = int P(s) N'(s)^T N'(s) ds         (N/m on translations; subtracted from K)

A thrust ``T`` that turns with the nozzle's slope (a follower force) has a lateral
component ``-T w'(s_n)`` at the nozzle station ``s_n``; its virtual work
``-T w'(s_n) dw(s_n)`` adds the non-symmetric term ``K_f[w(s_n), w'(s_n)] = T``, so the
loaded beam is ``M w'' + (K - K_g + K_f) w = 0``. A thrust fixed along the body axis has
no such term. See docs/thrust.md and docs/theory.md (Thrust).

The compression is evaluated at Gauss points: the 4-point rule is exact for ``P``
quadratic within an element (mass per length linear) as long as ``P``'s steps (nozzle,
point masses) fall on nodes.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy import sparse

from servoelastic.structure.fem import (
    GAUSS_POINTS,
    GAUSS_WEIGHTS,
    Mesh,
    assemble,
    gauss_stations,
    hermite_basis_slope,
    node_index,
)
from servoelastic.structure.modes import ModalResult
from servoelastic.vehicle import FloatArray

#: ``P(s)``: axial compression (N, positive in compression) at stations (m).
Compression = Callable[[FloatArray], FloatArray]


def geometric_stiffness(mesh: Mesh, compression: Compression) -> sparse.csr_array:
    """``K_g = int P N'^T N' ds`` on the bending dofs, shape (2 n_nodes, 2 n_nodes).

    Parameters
    ----------
    mesh : Mesh
    compression : callable
        ``P(s)`` in N (compression positive) at an array of stations in m.

    Returns
    -------
    scipy.sparse.csr_array
        Symmetric; positive semi-definite when ``P >= 0`` (subtract it from ``K``).
    """
    h = mesh.lengths[:, None]
    s = gauss_stations(mesh)
    xi = np.broadcast_to(GAUSS_POINTS[None, :], s.shape)
    d = hermite_basis_slope(xi, h)  # (4, n_el, n_g)
    p = np.asarray(compression(s.ravel()), dtype=float).reshape(s.shape)
    k_el = np.einsum("ieg,jeg,eg->eij", d, d, p * GAUSS_WEIGHTS[None, :] * h)
    return assemble(k_el, 2, 2 * mesh.n_nodes)


def follower_stiffness(mesh: Mesh, thrust: float, nozzle_station: float) -> sparse.csr_array:
    """The follower thrust's load stiffness: ``T`` at (row ``w(s_n)``, column ``w'(s_n)``).

    ``nozzle_station`` (m) must be a node of ``mesh``. Non-symmetric; add it to ``K``.
    """
    i = node_index(mesh, nozzle_station)
    size = 2 * mesh.n_nodes
    return sparse.coo_array(([float(thrust)], ([2 * i], [2 * i + 1])), shape=(size, size)).tocsr()


def modal_geometric_stiffness(
    modes: ModalResult, compression: Compression, breakpoints: FloatArray
) -> FloatArray:
    """``G_ij = int P phi_i' phi_j' ds`` on the bending modes (N m per unit coordinates).

    Integrated with the 4-point Gauss rule on every interval between the mesh nodes and
    ``breakpoints`` (m: where ``P`` steps or kinks), exact for ``P`` quadratic there.

    Returns
    -------
    ndarray, shape (N, N)
        Symmetric; subtract it from the generalised stiffness ``diag(M_i w_i^2)``.
    """
    inside = breakpoints[(breakpoints > modes.first_station) & (breakpoints < modes.last_station)]
    edges = np.unique(np.concatenate([modes.nodes, inside]))
    h = np.diff(edges)
    s = (edges[:-1, None] + h[:, None] * GAUSS_POINTS[None, :]).ravel()
    weight = (h[:, None] * GAUSS_WEIGHTS[None, :]).ravel()
    slope = modes.bending_slope(s)
    p = np.asarray(compression(s), dtype=float)
    return np.einsum("ig,jg,g->ij", slope, slope, p * weight)


def modal_follower_stiffness(
    modes: ModalResult, thrust: float, nozzle_station: float
) -> FloatArray:
    """``F_ij = T phi_i(s_n) phi_j'(s_n)`` (N m per unit coordinates); add it to ``K``."""
    phi = modes.bending_shape(nozzle_station)[:, 0]
    slope = modes.bending_slope(nozzle_station)[:, 0]
    return float(thrust) * np.outer(phi, slope)


__all__ = [
    "Compression",
    "follower_stiffness",
    "geometric_stiffness",
    "modal_follower_stiffness",
    "modal_geometric_stiffness",
]

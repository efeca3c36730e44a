"""Structural zero roots (docs/theory.md, "Structural zero roots"): found exactly, deflated before
any eigenvalue work.

A root that sits at zero for *every* dynamic pressure is not a stability event. In this
project it comes from a pole-zero cancellation in the loop (the actuator integrator behind
the rate sensor's zero at ``s = 0``: a steady turn held by a constant deflection) or from a
state nothing depends on (an angle whose rate is a state). Either way the pencil
``A0 + qbar*A1`` is singular for all ``qbar``, with a *constant* null vector:

- a common left null vector ``w``: ``w^T A0 = w^T A1 = 0`` (a combination of states whose
  rate is identically zero; the cancelled integrator is of this kind), or
- a common right null vector ``v``: ``A0 v = A1 v = 0`` (a state nothing depends on).

With ``T = [Q, w]`` orthogonal, ``T^T A T`` is block triangular with a zero diagonal block,
so the remaining roots are exactly those of ``Q^T A Q``. We deflate repeatedly (a Jordan
chain of structural zeros reveals its next vector only after the first is removed) and do
every sweep, tracking and refinement on the deflated pencil, where no structural zero is
left to be confused with a root moving through the origin.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from servoelastic.stability.eigen import svd_full
from servoelastic.vehicle import FloatArray

#: Singular values below this fraction of the largest mark a common null vector. Structural
#: zeros are exact in the model's algebra, so they show up at round-off (~1e-16 relative);
#: a genuine near-singularity of the physics is many orders larger.
NULL_RTOL = 1e-11

#: A root is "at zero" at a grid point when ``|lambda| <= ZERO_RTOL * rho``, ``rho`` the
#: spectral radius there (1/s). LAPACK's ``geev`` balances and is backward stable, so a
#: simple root is accurate to ``eps * ||A_bal|| * kappa`` with ``||A_bal||`` of order ``rho``
#: for these models; the rigid-body double zero at ``qbar = 0`` is defective and shows up as
#: ``+-sqrt(eps * rho)``. 1e-7 sits above both for ``rho`` in 1e-1..1e6 1/s, and a growth
#: rate that small (1e-4 1/s at rho = 1e3 1/s) is physically nothing. The same band is the
#: "neutral" band in which a real part counts as neither stable nor unstable.
ZERO_RTOL = 1e-7


@dataclass(frozen=True)
class Deflation:
    """The pencil with its structural zeros removed.

    Attributes
    ----------
    basis : ndarray, shape (n, m)
        Orthonormal basis ``Q``; the reduced pencil is ``Q^T A0 Q + qbar Q^T A1 Q``.
    A0, A1 : ndarray, shape (m, m)
        The reduced matrices.
    null_vectors : ndarray, shape (n, n - m)
        One (left or right) null vector per structural zero, in full state coordinates.
    """

    basis: FloatArray
    A0: FloatArray
    A1: FloatArray
    null_vectors: FloatArray

    @property
    def n_structural(self) -> int:
        """Number of structural zero roots."""
        return int(self.null_vectors.shape[1])


def _null_space(M: FloatArray) -> FloatArray:
    """Orthonormal basis of the right null space of ``M`` at :data:`NULL_RTOL`."""
    if M.size == 0:
        return np.zeros((M.shape[1], 0))
    _, sigma, vh = svd_full(M)  # scipy.linalg.svd(M, full_matrices=True), to the bit
    top = sigma[0] if sigma.size else 0.0
    if top == 0.0:
        return np.eye(M.shape[1])
    rank = int(np.sum(sigma > NULL_RTOL * top))
    return np.asarray(vh[rank:].conj().T)


#: Deflations :func:`deflate_structural` keeps, by the bits of their matrices, before the
#: store is emptied. A run deflates one model several times (a spinning envelope point's
#: local crossing, its sweep and its exact seeds; a channel's sweep and its exact
#: crossings): 126 deflations of 77 matrices in the spinning example's analysis.
KEPT_DEFLATIONS = 64

_KEPT: dict[bytes, Deflation] = {}


def deflate_structural(A0: FloatArray, A1: FloatArray) -> Deflation:
    """Remove every root of ``A0 + qbar*A1`` that is zero for all ``qbar`` with a constant
    null vector (see the module notes).

    The same matrices (shape and bits) give the same :class:`Deflation` object, computed
    once while it is kept (:data:`KEPT_DEFLATIONS`); its arrays are read-only.

    Parameters
    ----------
    A0, A1 : ndarray, shape (n, n)
        State matrix at zero dynamic pressure (1/s) and its derivative (1/(s Pa)).
    """
    # copies: the kept arrays are never the caller's (a pencil without structural zeros
    # is its own deflation)
    a0 = np.array(A0, dtype=float)
    a1 = np.array(A1, dtype=float)
    key = np.array(a0.shape + a1.shape, dtype=np.int64).tobytes() + a0.tobytes() + a1.tobytes()
    kept = _KEPT.get(key)
    if kept is not None:
        return kept
    deflation = _deflate(a0, a1)
    for array in (deflation.basis, deflation.A0, deflation.A1, deflation.null_vectors):
        array.flags.writeable = False
    if len(_KEPT) >= KEPT_DEFLATIONS:
        _KEPT.clear()
    _KEPT[key] = deflation
    return deflation


def _deflate(a0: FloatArray, a1: FloatArray) -> Deflation:
    """:func:`deflate_structural`, computed."""
    n = a0.shape[0]
    basis = np.eye(n)
    nulls: list[FloatArray] = []
    while a0.shape[0] > 0:
        # balance the two halves so the null test does not depend on the unit of qbar
        n0 = np.linalg.norm(a0)
        n1 = np.linalg.norm(a1)
        s = n0 / n1 if n1 > 0 and n0 > 0 else 1.0
        vec = _null_space(np.hstack([a0, s * a1]).T)  # a left null vector first
        if not vec.shape[1]:
            vec = _null_space(np.vstack([a0, s * a1]))
        if vec.shape[1] == 0:
            break
        # remove one direction at a time: after it goes, the next vector of a chain appears
        v = vec[:, :1]
        q_full, _ = np.linalg.qr(np.hstack([v, np.eye(a0.shape[0])]))
        q = q_full[:, 1 : a0.shape[0]]
        nulls.append(basis @ v[:, 0])
        basis = basis @ q
        a0 = q.T @ a0 @ q
        a1 = q.T @ a1 @ q
    null_vectors = np.array(nulls).T if nulls else np.zeros((n, 0))
    return Deflation(basis=basis, A0=a0, A1=a1, null_vectors=null_vectors)


def zero_tolerance(roots: np.ndarray) -> FloatArray:
    """The per-point zero/neutral band ``ZERO_RTOL * max |lambda|`` (1/s), shape roots[..., 0]."""
    rho = np.max(np.abs(roots), axis=-1) if roots.shape[-1] else np.zeros(roots.shape[:-1])
    return np.asarray(ZERO_RTOL * np.maximum(rho, np.finfo(float).tiny))


__all__ = [
    "KEPT_DEFLATIONS",
    "NULL_RTOL",
    "ZERO_RTOL",
    "Deflation",
    "deflate_structural",
    "zero_tolerance",
]

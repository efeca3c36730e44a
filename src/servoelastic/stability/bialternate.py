"""The bialternate pencil whose real eigenvalues are the flutter candidates, and the same
pencil with its structurally infinite eigenvalues removed first.

``2A (.) I`` of ``A = A0 + qbar A1`` is the pencil ``B0 + qbar B1`` (``B_k = 2A_k (.) I``,
:func:`bialternate_sum`), whose real finite generalised eigenvalues are every ``qbar`` at
which two roots of ``A`` sum to zero (:mod:`servoelastic.stability.exact`). Its QZ is most
of the cost of the exact onsets, and a part of it is spent on eigenvalues that are infinite
by structure: ``A1`` (the aerodynamics) acts on a few states only (the bundled pitch
channel: rank 7 of 15 deflated states), and every pair ``(p, q)`` of directions that
``A1`` does not reach gives a zero row of ``B1``.

:func:`reduced_pencil` removes them exactly, by orthogonal transformations only:

1. ``A1 = U S V^T``; the similarity ``U^T A U`` (orthogonal, so ``2A (.) I`` is similar
   too and its eigenvalues are unchanged) makes the rows ``r..n-1`` of ``U^T A1 U`` the
   products ``s_i v_i^T U`` of the singular values below :data:`RANK_RTOL` of the largest;
   they are set to zero (a change of ``A1`` below its own rounding);
2. then ``B1`` has a zero row for every pair of those ``n - r`` directions,
   ``(n - r)(n - r - 1)/2`` rows (28 of 105 for the bundled pitch channel). On those rows
   the pencil is ``B0`` alone, ``B0[zero] x = 0``: with the full QR ``B0[zero]^T = Q R``,
   ``x = Q[:, m:] y``, and the finite eigenvalues of ``(B0, -B1)`` are those of
   ``(B0[rest] Q[:, m:], -B1[rest] Q[:, m:])``, a pencil of ``m`` fewer rows and columns
   (77 for the bundled pitch channel: its QZ 1.4 ms against 2.5 ms, ``python
   benchmarks/bench_study.py``'s stage table).

If ``B0[zero]`` has not full row rank the pencil is singular on those rows for every
``qbar``, the reduction would drop eigenvalues the full QZ returns, and the full pencil is
used. The candidates then differ from the full pencil's at rounding; they are only starting
points of Newton's method (:func:`servoelastic.stability.exact._axis_pairs`), which polishes
both to the same crossing (``tests/unit/test_stability_bialternate.py``).

:func:`shifted_candidates` gets the same finite eigenvalues from one standard eigenproblem
of that reduced size, about a shift ``sigma`` inside the range. With ``C = B0 + sigma B1``
regular and ``R`` the rows of ``B1`` that are not zero, ``(B0 + qbar B1) x = 0`` is
``w = -(qbar - sigma) N w`` for ``w = B1[R] x`` and ``N = B1[R] C^-1[:, R]`` (``x`` is
``-(qbar - sigma) C^-1`` of ``B1 x``, which is zero outside ``R``). So every finite
``qbar`` is ``sigma - 1/mu`` for an eigenvalue ``mu != 0`` of ``N`` (77 x 77 for the
bundled pitch channel), and the infinite ones are its zero eigenvalues. An LU of ``C``, one
solve and LAPACK's ``dgeev`` cost about three fifths of the reduced pencil's QZ with its QR
(``python benchmarks/bench_study.py --candidates``). Where ``C`` is singular or nearly (the
shift within :data:`SHIFT_RTOL` of the range of an eigenvalue, or the pencil singular for
every ``qbar``), ``N`` has an eigenvalue that large, or one not finite, and the caller takes
the QZ. The eigenvalues nearest the shift are the most accurate; in the range they are the
full pencil's to 1e-9 of it on the bundled and synthetic pencils
(``tests/unit/test_stability_bialternate_shifted.py``), and to 1.2e-11 of it on 61 study
samples' pitch pencils (the same command).
"""

from __future__ import annotations

from functools import cache

import numpy as np
import scipy.linalg

from servoelastic.stability.eigen import svd_full
from servoelastic.vehicle import FloatArray

#: Singular values of ``A1`` below this fraction of the largest are rounding (the bundled
#: pitch channel: 6.5e-12 is the smallest kept, 8.6e-20 the largest dropped).
RANK_RTOL = 1e-15

#: ``|R_ii|`` below this fraction of ``max |B0|`` marks ``B0[zero]`` rank deficient.
ROW_RANK_RTOL = 1e-10

#: :func:`shifted_candidates` declines where a generalised eigenvalue lies within this
#: fraction of the range of its shift (the others then rounded by more than ``1e-10`` of
#: the range).
SHIFT_RTOL = 1e-6


def bialternate_sum(A: FloatArray) -> FloatArray:
    """``2A (.) I``, shape ``(n(n-1)/2,) * 2``: its eigenvalues are ``lambda_i + lambda_j``,
    ``i < j``.

    Built as the Kronecker sum ``A (x) I + I (x) A`` restricted to the antisymmetric
    matrices, on the orthonormal basis ``(E_pq - E_qp)/sqrt 2`` (``p > q``): the Kronecker
    sum maps ``X`` to ``A X + X A^T``, which keeps ``X`` antisymmetric. Entry by entry
    (``p > q``, ``r > s``) this is Govaerts' formula ``a_pr d_qs + a_qs d_pr - a_ps d_qr -
    a_qr d_ps``, evaluated here all at once.
    """
    n = A.shape[0]
    p, q = np.tril_indices(n, -1)
    eye = np.eye(n)
    # (A X + X A^T)_{pq} for X = E_rs - E_sr, the four Kronecker-delta terms of the formula
    out = (
        A[p][:, p] * eye[q][:, q]
        + A[q][:, q] * eye[p][:, p]
        - A[p][:, q] * eye[q][:, p]
        - A[q][:, p] * eye[p][:, q]
    )
    return np.asarray(out)


@cache
def _scatter(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where the entries of ``A`` go in ``2A (.) I``: flat destinations, flat sources in
    ``A`` and signs. For the row pair ``(p, q)`` (``p > q``) and each free index ``k``, the
    four terms of Govaerts' formula: ``+a_pk`` at the pair ``(k, q)`` (``k > q``), ``+a_qk``
    at ``(p, k)`` (``k < p``), ``-a_pk`` at ``(q, k)`` (``k < q``), ``-a_qk`` at ``(k, p)``
    (``k > p``)."""
    p, q = np.tril_indices(n, -1)
    size = p.size
    pair = np.zeros((n, n), dtype=np.intp)
    pair[p, q] = np.arange(size)
    row = np.repeat(np.arange(size), n)
    P, Q = np.repeat(p, n), np.repeat(q, n)
    k = np.tile(np.arange(n), size)
    terms = (
        (k > Q, pair[np.maximum(k, Q), np.minimum(k, Q)], P, 1.0),
        (k < P, pair[P, np.minimum(k, P)], Q, 1.0),
        (k < Q, pair[Q, np.minimum(k, Q)], P, -1.0),
        (k > P, pair[np.maximum(k, P), np.minimum(k, P)], Q, -1.0),
    )
    dest = np.concatenate([row[ok] * size + col[ok] for ok, col, _, _ in terms])
    source = np.concatenate([a[ok] * n + k[ok] for ok, _, a, _ in terms])
    sign = np.concatenate([np.full(np.count_nonzero(ok), v) for ok, _, _, v in terms])
    return dest, source, sign


def bialternate_scattered(A: FloatArray) -> FloatArray:
    """:func:`bialternate_sum` built by scattering the entries of ``A`` (no dense products
    with the identity; 12 us against 138 us at 15 states): the same values (the diagonal's
    two terms summed in the same order), but a zero may have the other sign, which LAPACK's
    reflections can see, so :func:`full_pencil` keeps :func:`bialternate_sum`
    (``tests/unit/test_stability_bialternate.py``)."""
    n = A.shape[0]
    size = n * (n - 1) // 2
    dest, source, sign = _scatter(n)
    values = sign * np.asarray(A, dtype=float).ravel()[source]
    out = np.bincount(dest, weights=values, minlength=size * size)
    return np.asarray(out, dtype=float).reshape(size, size)


def full_pencil(A0: FloatArray, A1: FloatArray) -> tuple[FloatArray, FloatArray]:
    """``(2A0 (.) I, 2A1 (.) I)``."""
    return bialternate_sum(A0), bialternate_sum(A1)


def reduced_pencil(A0: FloatArray, A1: FloatArray) -> tuple[FloatArray, FloatArray]:
    """A pencil with the finite generalised eigenvalues of :func:`full_pencil`, without the
    infinite ones that the rank of ``A1`` implies (the module notes); the full pencil when
    no row goes or the rows that would go are dependent."""
    n = A0.shape[0]
    if n < 3 or not np.any(A1):
        return full_pencil(A0, A1)
    B0, B1, rank = _rotated(A0, A1)
    if n - rank < 2:  # no pair of unreached directions, no zero row
        return full_pencil(A0, A1)
    zero = ~np.any(B1, axis=1)
    m = int(np.count_nonzero(zero))
    Q, R = scipy.linalg.qr(B0[zero].T)
    diagonal = np.abs(np.diag(R))
    scale = max(float(np.max(np.abs(B0))), np.finfo(float).tiny)
    if diagonal.size < m or not np.all(diagonal > ROW_RANK_RTOL * scale):
        return full_pencil(A0, A1)
    rest = Q[:, m:]
    return B0[~zero] @ rest, B1[~zero] @ rest


def shifted_candidates(
    A0: FloatArray, A1: FloatArray, shift: float, span: float
) -> np.ndarray | None:
    """The finite generalised eigenvalues of :func:`full_pencil` (Pa, to rounding; ``inf``
    for the infinite ones left) from one standard eigenproblem instead of a QZ (the module
    notes), or ``None`` where one lies within :data:`SHIFT_RTOL` of ``span`` of the shift
    (``B0 + shift B1`` singular or nearly).

    Parameters
    ----------
    A0, A1 : ndarray, shape (n, n)
        The deflated state matrix at zero dynamic pressure (1/s) and its derivative
        (1/(s Pa)).
    shift : float
        The dynamic pressure ``sigma`` (Pa) about which the pencil is inverted: the
        eigenvalues nearest it are the most accurate.
    span : float
        The width of the range of interest (Pa).
    """
    n = A0.shape[0]
    if n < 2 or not np.any(A1):
        return np.zeros(0, dtype=complex)
    B0, B1, _ = _rotated(A0, A1)
    reached = np.any(B1, axis=1)
    lu, pivots, info = scipy.linalg.lapack.dgetrf(B0 + shift * B1)
    if info != 0:  # an exact zero pivot: the shift is an eigenvalue
        return None
    # Y = C^-T B1[R]^T, so N = B1[R] C^-1 restricted to the columns R is Y[R]^T
    Y, _ = scipy.linalg.lapack.dgetrs(lu, pivots, np.asfortranarray(B1[reached].T), trans=1)
    mu = np.linalg.eigvals(Y[reached].T)  # LAPACK's dgeev as scipy's, with less overhead
    # an eigenvalue qbar near the shift is a large mu, and rounds the others by
    # eps |mu| (qbar - shift)^2: declined, as a singular C (or pencil) is
    if not np.all(np.isfinite(mu)) or np.max(np.abs(mu), initial=0.0) * SHIFT_RTOL * span > 1.0:
        return None
    with np.errstate(divide="ignore"):
        return np.asarray(shift - 1.0 / mu)


def _rotated(A0: FloatArray, A1: FloatArray) -> tuple[FloatArray, FloatArray, int]:
    """``(2a0 (.) I, 2a1 (.) I)`` of ``a_k = U^T A_k U`` (``A1 = U S V^T``), the rows of
    ``a1`` beyond its rank zeroed (step 1 of the module notes), and that rank."""
    U, S, _ = svd_full(A1)  # scipy.linalg.svd(A1), to the bit
    rank = int(np.count_nonzero(S > RANK_RTOL * S[0]))
    a0 = U.T @ A0 @ U
    a1 = U.T @ A1 @ U
    a1[rank:, :] = 0.0
    return bialternate_scattered(a0), bialternate_scattered(a1), rank


def candidates(A0: FloatArray, A1: FloatArray, *, reduced: bool = False) -> np.ndarray:
    """Generalised eigenvalues ``mu`` of the bialternate pencil, ``det(B0 + mu B1) = 0``
    (Pa; ``inf``/``nan`` for infinite ones): of the full pencil, or of
    :func:`reduced_pencil` when ``reduced`` (the same finite ones, to rounding)."""
    B0, B1 = reduced_pencil(A0, A1) if reduced else full_pencil(A0, A1)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.asarray(scipy.linalg.eigvals(B0, -B1))


__all__ = [
    "RANK_RTOL",
    "ROW_RANK_RTOL",
    "SHIFT_RTOL",
    "bialternate_scattered",
    "bialternate_sum",
    "candidates",
    "full_pencil",
    "reduced_pencil",
    "shifted_candidates",
]

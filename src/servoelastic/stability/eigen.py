"""``scipy.linalg.eig(A, left=True, right=True)`` of a small real (or complex) matrix, without
its per-call overhead, to the bit.

Newton's method on an axis crossing (:func:`servoelastic.stability.exact._newton`) needs
the eigenvalues and one left and one right eigenvector of a 10-20 state matrix, five times
per crossing. ``scipy.linalg.eig`` spends more than half of such a call outside LAPACK
(validation, the workspace query, and a Python loop that unpacks every complex pair of
eigenvectors, of which one is used): measured 151 us against 64 us for its ``dgeev`` on
15 states (one BLAS thread). :func:`eig_lr` calls the same LAPACK routine with the same
workspace and unpacks only the columns asked for, the way scipy unpacks them, so values
and vectors are scipy's bit for bit (``tests/unit/test_stability_eigen.py``). A complex
matrix (a spinning channel's half-size form, :mod:`servoelastic.stability.axisymmetric`)
goes to ``zgeev``, whose vectors need no unpacking.
:func:`svd_full` does the same for the structural deflation's SVDs, and
:func:`pencil_eigvals` for the generalised eigenvalues alone (a study's gain margin).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
from scipy.linalg import blas, lapack

from servoelastic.vehicle import FloatArray

_GEEV, _GEEV_LWORK = lapack.get_lapack_funcs(("geev", "geev_lwork"), (np.zeros((1, 1)),))
_ZGEEV, _ZGEEV_LWORK = lapack.get_lapack_funcs(
    ("geev", "geev_lwork"), (np.zeros((1, 1), dtype=complex),)
)
_GESDD, _GESDD_LWORK = lapack.get_lapack_funcs(("gesdd", "gesdd_lwork"), (np.zeros((1, 1)),))


@cache
def _lwork(n: int, left: bool, complex_: bool = False) -> int:
    # scipy's workspace: the LAPACK query, truncated to an integer (float64)
    query = _ZGEEV_LWORK if complex_ else _GEEV_LWORK
    work, info = query(n, compute_vl=int(left), compute_vr=1)
    if info != 0:  # pragma: no cover - LAPACK refuses only a negative size
        raise ValueError(f"geev workspace query failed (info={info})")
    return int(work.real)


@dataclass(frozen=True)
class Eigen:
    """Eigenvalues of a matrix and LAPACK's eigenvectors, packed for a real matrix.

    Attributes
    ----------
    values : ndarray of complex, shape (n,)
        As ``scipy.linalg.eig`` returns them (1/s for a state matrix).
    packed_left, packed_right : ndarray, shape (n, n)
        ``dgeev``'s real eigenvectors (a complex pair as its real and imaginary columns),
        or ``zgeev``'s complex ones for a complex matrix; ``packed_left`` is empty when
        left vectors were not computed.
    """

    values: np.ndarray
    packed_left: np.ndarray
    packed_right: np.ndarray

    def left(self, k: int) -> np.ndarray:
        """Left eigenvector ``k``, equal to column ``k`` of scipy's ``vl``."""
        return _column(self.values, self.packed_left, k)

    def right(self, k: int) -> np.ndarray:
        """Right eigenvector ``k``, equal to column ``k`` of scipy's ``vr``."""
        return _column(self.values, self.packed_right, k)


def eig_lr(A: np.ndarray, left: bool = True) -> Eigen:
    """Eigenvalues and eigenvectors of the square ``A`` by LAPACK ``dgeev`` (``zgeev`` for
    a complex ``A``), as ``scipy.linalg.eig(A, left=left, right=True)`` computes them.

    A complex matrix is the half-size form of a spinning channel
    (:mod:`servoelastic.stability.axisymmetric`): ``zgeev``'s vectors are complex already,
    and scipy returns them as they are (``Eigen.packed_left``, ``packed_right``).

    Raises
    ------
    ValueError
        For a matrix that is not finite, or when ``geev`` does not converge.
    """
    if np.iscomplexobj(A):
        c = np.asarray_chkfinite(A, dtype=complex)
        w, vl, vr, info = _ZGEEV(
            c,
            lwork=_lwork(c.shape[0], left, True),
            compute_vl=int(left),
            compute_vr=1,
            overwrite_a=False,
        )
        if info != 0:
            raise ValueError(f"eig algorithm (geev) did not converge (info={info})")
        return Eigen(values=w, packed_left=vl, packed_right=vr)
    a = np.asarray_chkfinite(A, dtype=float)
    n = a.shape[0]
    wr, wi, vl, vr, info = _GEEV(
        a, lwork=_lwork(n, left), compute_vl=int(left), compute_vr=1, overwrite_a=False
    )
    if info != 0:
        raise ValueError(f"eig algorithm (geev) did not converge (info={info})")
    return Eigen(values=wr + 1j * wi, packed_left=vl, packed_right=vr)


_GGEV = lapack.get_lapack_funcs("ggev", (np.zeros((1, 1)),))
# scipy.linalg.norm's BLAS routine for a vector (its lookup costs more than the norm)
_NRM2_REAL = blas.get_blas_funcs("nrm2", dtype=np.float64, ilp64="preferred")
_NRM2_COMPLEX = blas.get_blas_funcs("nrm2", dtype=np.complex128, ilp64="preferred")


@dataclass(frozen=True)
class PencilEigen:
    """Generalised eigenvalues of a real pencil and LAPACK's packed eigenvectors.

    Attributes
    ----------
    values : ndarray of complex, shape (n,)
        ``alpha / beta`` as ``scipy.linalg.eig(A, B)`` returns them (``inf`` for
        ``beta = 0``, ``nan`` for ``alpha = beta = 0``).
    packed_left, packed_right : ndarray, shape (n, n)
        ``dggev``'s real eigenvectors, not normalised.
    """

    values: np.ndarray
    packed_left: FloatArray
    packed_right: FloatArray

    def left(self, chosen: np.ndarray) -> np.ndarray:
        """``vl[:, chosen]`` of scipy's ``vl`` (``chosen`` a boolean mask): unpacked, the
        chosen columns of unit 2-norm, laid out as scipy's (Fortran order)."""
        return _chosen(self.values, self.packed_left, chosen)

    def right(self, chosen: np.ndarray) -> np.ndarray:
        """``vr[:, chosen]`` of scipy's ``vr``."""
        return _chosen(self.values, self.packed_right, chosen)


def _chosen(values: np.ndarray, packed: FloatArray, chosen: np.ndarray) -> np.ndarray:
    """The chosen columns of scipy's ``_make_complex_eigvecs(values, packed)`` (LAPACK's
    real vectors when every eigenvalue is real, else complex, a pair ``j, j + 1`` being
    ``packed[:, j] +- 1j packed[:, j + 1]``), each divided by its BLAS 2-norm (scipy's
    normalisation): only those columns unpacked and normalised, the same numbers, laid out
    as scipy's (a boolean index of the Fortran-ordered vectors)."""
    columns = np.flatnonzero(chosen)
    imag = values.imag
    if np.all(imag == 0.0):
        vectors = packed[:, chosen]
    else:
        start = (imag > 0.0) | np.append(imag[1:] < 0.0, False)  # scipy's mask
        if np.any(start[:-1] & start[1:]):  # pragma: no cover - not LAPACK's order
            raise ValueError("eigenvalues not in conjugate pairs")
        vectors = np.array(packed[:, chosen], dtype=complex)
        for j, k in enumerate(columns):
            if start[k]:  # the first of a pair: packed[:, k] + 1j packed[:, k + 1]
                vectors.imag[:, j] = packed[:, k + 1]
            elif k > 0 and start[k - 1]:  # the second: the first's conjugate
                vectors.real[:, j] = packed[:, k - 1]
                vectors.imag[:, j] = -packed[:, k]
    nrm2 = _NRM2_COMPLEX if np.iscomplexobj(vectors) else _NRM2_REAL
    for j in range(columns.size):
        # scipy's own in-place division of the column by its BLAS 2-norm
        vectors[:, j] /= nrm2(vectors[:, j])
    return vectors


def pencil_eig_lr(A: FloatArray, B: FloatArray) -> PencilEigen:
    """``scipy.linalg.eig(A, B, left=True, right=True)`` of a real pencil by the same
    ``dggev`` call and workspace, the eigenvectors unpacked and normalised only for
    the columns asked for (scipy normalises every column in a Python loop: 0.41 ms against
    0.04 ms for ``dggev`` at 15 states), to the bit (``tests/unit/test_stability_eigen.py``).

    Raises
    ------
    ValueError
        For matrices that are not finite, or when ``dggev`` fails.
    """
    alpha, beta, vl, vr = _ggev(A, B, vectors=True)
    # scipy's _make_eigvals: alpha / beta, inf where beta = 0, nan where both are
    values = np.empty_like(alpha)
    alpha_zero, beta_zero = alpha == 0, beta == 0
    values[~beta_zero] = alpha[~beta_zero] / beta[~beta_zero]
    values[~alpha_zero & beta_zero] = np.inf
    both = alpha_zero & beta_zero
    values[both] = np.nan if np.all(alpha.imag == 0) else complex(np.nan, np.nan)
    return PencilEigen(values=values, packed_left=vl, packed_right=vr)


@cache
def _ggev_lwork(n: int) -> int:
    # scipy's workspace for eig(a, b) and eigvals(a, b): the query with both vectors (the
    # wrapper's defaults), truncated to an integer, which depends on the size alone
    zeros = np.zeros((n, n))
    query = _GGEV(zeros, zeros, lwork=-1)
    return int(query[-2][0].real)


def pencil_eigvals(A: FloatArray, B: FloatArray) -> tuple[np.ndarray, FloatArray]:
    """``alpha, beta = scipy.linalg.eigvals(A, B, homogeneous_eigvals=True)`` of a real
    pencil (``alpha`` complex, ``beta`` real) by the same ``dggev`` call and workspace, to
    the bit (``tests/unit/test_stability_eigen.py``), without scipy's per-call overhead
    (its validation, batching wrapper and workspace query): less than half of
    ``scipy.linalg.eigvals``'s CPU for 17 rows (``python benchmarks/bench_study.py
    --phase-zeros`` times both).

    Raises
    ------
    ValueError
        For matrices that are not finite, or when ``dggev`` fails.
    """
    alpha, beta, _, _ = _ggev(A, B, vectors=False)
    return alpha, beta


def _ggev(
    A: FloatArray, B: FloatArray, vectors: bool
) -> tuple[np.ndarray, FloatArray, FloatArray, FloatArray]:
    """``dggev`` of a real pencil as scipy calls it (finite inputs, its workspace):
    ``alpha`` (complex), ``beta``, and the packed left and right vectors (with
    ``vectors``)."""
    a = np.asarray_chkfinite(A, dtype=float)
    b = np.asarray_chkfinite(B, dtype=float)
    v = int(vectors)
    alphar, alphai, beta, vl, vr, _, info = _GGEV(a, b, v, v, _ggev_lwork(a.shape[0]), 0, 0)
    if info != 0:
        raise ValueError(f"generalized eig algorithm (ggev) failed (info={info})")
    return alphar + 1j * alphai, beta, vl, vr


@cache
def _svd_lwork(m: int, n: int) -> int:
    work, info = _GESDD_LWORK(m, n, compute_uv=1, full_matrices=1)
    if info != 0:  # pragma: no cover - LAPACK refuses only a negative size
        raise ValueError(f"dgesdd workspace query failed (info={info})")
    return int(work.real)


def svd_full(M: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``scipy.linalg.svd(M, full_matrices=True)`` of a real nonempty matrix by the same
    ``dgesdd`` call and workspace, to the bit (30 us less per call; the structural
    deflation makes four or more per channel).

    Raises
    ------
    ValueError
        For a matrix that is not finite, or when ``dgesdd`` does not converge.
    """
    a = np.asarray_chkfinite(M, dtype=float)
    u, s, vt, info = _GESDD(
        a, compute_uv=1, lwork=_svd_lwork(*a.shape), full_matrices=1, overwrite_a=False
    )
    if info != 0:
        raise ValueError(f"SVD did not converge (dgesdd info={info})")
    return u, s, vt


def _column(values: np.ndarray, packed: FloatArray, k: int) -> np.ndarray:
    """Column ``k`` of scipy's ``_make_complex_eigvecs(values, packed)``: real when every
    eigenvalue is real (scipy then returns LAPACK's real vectors), else complex, a pair
    ``j, j + 1`` (``Im values[j] > 0``) being ``packed[:, j] +- 1j packed[:, j + 1]``;
    ``zgeev``'s complex vectors (a complex matrix's) are not packed."""
    if np.iscomplexobj(packed):
        return np.array(packed[:, k])
    imag = values.imag
    if np.all(imag == 0.0):
        return np.array(packed[:, k])
    n = values.size
    pair_start = (imag > 0.0) | np.append(imag[1:] < 0.0, False)  # scipy's mask
    if np.any(pair_start[:-1] & pair_start[1:]):  # pragma: no cover - not LAPACK's order
        raise ValueError("eigenvalues not in conjugate pairs")
    out = np.array(packed[:, k], dtype=complex)
    if pair_start[k] and k + 1 < n:
        out.imag = packed[:, k + 1]
    elif k > 0 and pair_start[k - 1]:
        out.real = packed[:, k - 1]
        out.imag = -packed[:, k]
    return out


__all__ = ["Eigen", "PencilEigen", "eig_lr", "pencil_eig_lr", "pencil_eigvals", "svd_full"]

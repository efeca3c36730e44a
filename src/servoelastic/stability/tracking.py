"""Following each root continuously along a grid: an assignment between neighbouring points.

A first pass pairs root ``i`` at point ``k`` with root ``j`` at ``k+1`` at the cost of their
relative distance ``|l_i - m_j| / (|l_i| + |m_j| + floor)`` plus, when eigenvectors are given,
``1 - |v_i^H w_j|`` (unit vectors). Corrector passes then pair each branch's linear
*prediction* ``2 l_k - l_{k-1}`` with the roots at ``k+1``, the miss measured in units of the
branch's own last step, plus a small eigenvector term (:data:`CORRELATION_WEIGHT`): distance
alone is ambiguous where roots pass through the same point, eigenvectors alone mislead
through a resonance and are parallel where a pair coalesces on the real axis; the prediction
resolves both. All costs are computed at once for the whole grid (and a batch of grids); the
row-wise minimum is taken where it is already a permutation (almost every step) and the
Hungarian algorithm (``scipy.optimize.linear_sum_assignment``) only on the others.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import linear_sum_assignment

IntArray = NDArray[np.intp]

#: Weight of the eigenvector term in the corrector passes. Small on purpose: through a
#: resonance (a mode whose frequency passes another's) a forced eigenvector turns quickly
#: and its correlation points to the wrong root, while the prediction does not.
CORRELATION_WEIGHT = 0.1

#: Relative floor of a branch's step scale, so a branch that does not move is not made
#: infinitely stiff against its own round-off.
STEP_FLOOR = 1e-3

#: Relative floor of the distance normaliser (fraction of the spectral radius), so that
#: two roots both near zero are not infinitely far apart in relative terms.
DISTANCE_FLOOR = 1e-6


def _relative_distance(a: np.ndarray, b: np.ndarray, rho: np.ndarray) -> np.ndarray:
    floor = DISTANCE_FLOOR * rho + np.finfo(float).tiny
    return np.asarray(np.abs(a - b) / (np.abs(a) + np.abs(b) + floor))


def _correlation_cost(left: np.ndarray, right: np.ndarray) -> np.ndarray:
    corr = np.abs(np.matmul(np.swapaxes(left, -1, -2).conj(), right))
    return np.asarray(1.0 - np.minimum(corr, 1.0))


def _assign(cost: np.ndarray, raw: IntArray | None = None) -> IntArray:
    """Row-wise minimum where it is a permutation, Hungarian algorithm elsewhere.

    ``raw[b, k, i]``: the root (as solved) that row ``i`` of step ``k`` stands for (the
    corrector passes' rows are branches); the Hungarian algorithm is given the rows in
    that order, so that where two assignments cost the same (two roots equal to rounding)
    the one taken depends on the roots alone, not on the order the branches came in: the
    pairing of a step is then decided by the points around it alone
    (:data:`servoelastic.margins.chains.DECIDING_POINTS`).
    """
    n = cost.shape[-1]
    match = np.argmin(cost, axis=-1)
    bad = np.any(np.sort(match, axis=-1) != np.arange(n), axis=-1)
    for b, k in zip(*np.nonzero(bad), strict=True):
        by_root = np.arange(n) if raw is None else np.argsort(raw[b, k])
        rows, cols = linear_sum_assignment(cost[b, k][by_root])
        match[b, k, by_root[rows]] = cols
    return np.asarray(match, dtype=np.intp)


def _compose(match: IntArray, previous: IntArray | None) -> IntArray:
    """Chain step matches into an order. ``match[b, k, i]`` is the raw index at ``k+1`` of
    the branch that is ``previous``'s branch ``i`` at ``k`` (raw index ``i`` if None).

    ``order[k+1] = M_k[order[k]]`` is a prefix composition of index maps, computed by a
    log-depth (Hillis-Steele) scan, ``ceil(log2(nq))`` vectorised passes instead of a Python
    loop over the grid; integer indexing, so the order is exactly the loop's.
    """
    nb, steps, n = match.shape
    if previous is None:
        start = np.broadcast_to(np.arange(n), (nb, n))
        maps = match
    else:
        # position of each new branch among the previous order's branches at k
        inverse = np.argsort(previous, axis=-1)
        start = previous[:, 0]
        maps = np.take_along_axis(match, inverse[:, :steps], axis=-1)
    order = np.concatenate([start[:, None, :], maps], axis=1).astype(np.intp)
    # row offsets into the flattened maps: f[g[i]] for every row at once by one np.take
    offsets = (np.arange(steps + 1) * n)[None, :, None] + (np.arange(nb) * (steps + 1) * n)[
        :, None, None
    ]
    shift = 1
    while shift <= steps:
        # prefix[j] = prefix[j] o prefix[j - shift]: (f o g)[i] = f[g[i]]
        order[:, shift:] = np.take(order, order[:, :-shift] + offsets[:, shift:])
        shift *= 2
    return order


def track(
    roots: NDArray[np.complex128],
    vectors: NDArray[np.complex128] | None = None,
    passes: int = 2,
    ordered_start: bool = False,
) -> IntArray:
    """Column order that makes each column one continuous branch.

    Parameters
    ----------
    roots : ndarray, shape (..., nq, n)
        Eigenvalues as computed (any order at each point).
    vectors : ndarray, shape (..., nq, n, n), optional
        Matching unit eigenvectors (columns).
    passes : int
        Corrector passes after the first. The first pass compares each root with the roots
        at the next point; each further pass compares the linear *prediction* of each branch
        from its last two points (``2 l_k - l_{k-1}``) instead, the miss measured in units
        of the branch's last step, plus :data:`CORRELATION_WEIGHT` times the eigenvector
        term; this resolves two roots passing through the same point (a crossing, or a
        resonance) where neither distance nor eigenvectors alone do.
    ordered_start : bool
        The first two points are already in branch order (the last two points of the
        previous block, :func:`track_in_blocks`): their step is the identity.

    Returns
    -------
    ndarray of int, shape (..., nq, n)
        ``order`` such that ``take_along_axis(roots, order, -1)[..., k, j]`` is branch ``j``
        at point ``k``; branch ``j`` is root ``j`` at the first point.
    """
    *lead, nq, n = roots.shape
    flat = roots.reshape(-1, nq, n)
    vflat = None if vectors is None else vectors.reshape(-1, nq, n, n)
    rho = np.max(np.abs(flat), axis=-1)[:, 1:, None, None]
    corr = None
    if vflat is not None:
        corr = _correlation_cost(vflat[:, :-1], vflat[:, 1:])
    cost = _relative_distance(flat[:, :-1, :, None], flat[:, 1:, None, :], rho)
    if corr is not None:
        cost = cost + corr
    if ordered_start:
        cost[:, 0] = 1.0 - np.eye(n)
    first_step = cost[:, :1].copy()
    order = _compose(_assign(cost), None)
    for _ in range(passes):
        tracked = np.take_along_axis(flat, order, axis=-1)
        step = np.concatenate([np.zeros_like(tracked[:, :1]), np.diff(tracked, axis=1)[:, :-1]], 1)
        predicted = tracked[:, :-1] + step
        # miss distance in units of the branch's own last step: O(1) discriminations
        scale = np.abs(step) + STEP_FLOOR * np.abs(predicted) + DISTANCE_FLOOR * rho[..., 0]
        cost = np.abs(predicted[..., :, None] - flat[:, 1:, None, :]) / scale[..., :, None]
        if corr is not None:
            # the tracked vectors at k are the solved ones in branch order: their
            # correlation with the roots at k + 1 is the first pass's, rows in that order
            tracked_corr = np.take_along_axis(corr, order[:, :-1, :, None], axis=-2)
            cost = cost + CORRELATION_WEIGHT * tracked_corr
        # the first step has no previous one to predict from (its "prediction" is the root
        # itself, a distance-only match): keep the first pass's cost there
        cost[:, :1] = first_step
        new = _compose(_assign(cost, order[:, :-1]), order)
        if np.array_equal(new, order):
            break
        order = new
    return order.reshape(*lead, nq, n)


#: Overlap of consecutive blocks of :func:`track_in_blocks`: the corrector's prediction
#: needs a branch's last two points.
OVERLAP = 2


def track_in_blocks(
    solve: Callable[[int, int], tuple[NDArray[np.complex128], NDArray[np.complex128] | None]],
    nq: int,
    step: int,
    orders: list[IntArray] | None = None,
    ordered_start: bool = False,
) -> tuple[NDArray[np.complex128], NDArray[np.complex128] | None]:
    """Tracked roots of a grid solved and tracked block by block (bounded memory).

    Parameters
    ----------
    solve : callable(start, stop) -> (values, vectors or None)
        Eigenvalues ``(..., stop - start, n)`` and optionally unit eigenvectors
        ``(..., stop - start, n, n)`` of grid points ``start:stop``.
    nq : int
        Grid points.
    step : int
        Grid points solved per block (at least 2).
    orders : list, optional
        Receives, block by block, the branch order of each point in the indices of what
        ``solve`` returned for it (``(..., points, n)``; concatenated along the points they
        are the whole grid's ``order``: branch ``j`` at point ``k`` is root
        ``order[k, j]`` of point ``k`` as solved).
    ordered_start : bool
        The grid's first two points are already in branch order (:func:`track`).

    Returns
    -------
    roots : ndarray, shape (..., nq, n)
        The roots in branch order (branch ``j`` is root ``j`` at the first point).
    first_vectors : ndarray, shape (..., n, n), or None
        The eigenvectors at the first point in branch order (``None`` without vectors).

    Notes
    -----
    Each block after the first starts with the last :data:`OVERLAP` points of the one
    before, already in branch order (their step is held to the identity), so the corrector's
    prediction runs on across the seam; only the eigenvectors of one block are held. A grid
    of at most ``step`` points is one block: exactly :func:`track` on the whole grid.
    """
    pieces: list[NDArray[np.complex128]] = []
    first_vectors = None
    for piece, first, order in tracked_pieces(solve, nq, step, ordered_start):
        pieces.append(piece)
        if first is not None:
            first_vectors = first
        if orders is not None:
            orders.append(order)
    return np.concatenate(pieces, axis=-2), first_vectors


def tracked_pieces(
    solve: Callable[[int, int], tuple[NDArray[np.complex128], NDArray[np.complex128] | None]],
    nq: int,
    step: int,
    ordered_start: bool = False,
) -> Iterator[tuple[NDArray[np.complex128], NDArray[np.complex128] | None, IntArray]]:
    """:func:`track_in_blocks` one block at a time, solved only when asked for: yields each
    block's new tracked roots ``(..., points, n)``, the first point's eigenvectors in branch
    order (with the first block, when ``solve`` gives vectors; else ``None``) and the block's
    new branch order; concatenated, the pieces are :func:`track_in_blocks`'s roots.
    ``ordered_start``: the first two points are already in branch order."""
    step = max(int(step), OVERLAP)
    carry: tuple[NDArray[np.complex128], NDArray[np.complex128] | None] | None = None
    start = 0
    while start < nq:
        stop = min(nq, start + step)
        values, vectors = solve(start, stop)
        if carry is not None:
            values = np.concatenate([carry[0], values], axis=-2)
            if vectors is not None and carry[1] is not None:
                vectors = np.concatenate([carry[1], vectors], axis=-3)
        order = track(values, vectors, ordered_start=carry is not None or ordered_start)
        tracked = np.take_along_axis(values, order, axis=-1)
        tracked_vectors = None
        first_vectors = None
        if vectors is not None:
            # only the carried points' and the first point's vectors are kept
            if carry is None:
                first_vectors = np.take_along_axis(
                    vectors[..., 0, :, :], order[..., 0, None, :], -1
                )
            tracked_vectors = np.take_along_axis(
                vectors[..., -OVERLAP:, :, :], order[..., -OVERLAP:, None, :], axis=-1
            )
        new = slice(None) if carry is None else slice(OVERLAP, None)
        yield tracked[..., new, :], first_vectors, order[..., new, :]
        carry = (tracked[..., -OVERLAP:, :], tracked_vectors)
        start = stop


__all__ = [
    "CORRELATION_WEIGHT",
    "DISTANCE_FLOOR",
    "OVERLAP",
    "STEP_FLOOR",
    "track",
    "track_in_blocks",
    "tracked_pieces",
]

"""The kernels of a margin row's continuation (:mod:`servoelastic.margins.continuation`): a
loop's roots along a path of loop-term factors, solved once each; the chain of nearest
roots along a path and its unclear steps; the points of a row's lattice; the tracker's
own pairing of one lattice step from the points that decide it.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from servoelastic.margins.frequency_response import OpenLoop

#: Each step of a followed root that is not clear of the others by 1 / ``CLEAR_RATIO``
#: times its move is split in ``SPLIT`` at lattice points
#: (:mod:`~servoelastic.margins.continuation`).
SPLIT = 2
CLEAR_RATIO = 0.25

#: ``factor_of(t)``: the loop-term factors (gain factors, phase rotations) along the path.
Factors = Callable[[np.ndarray], np.ndarray]


def tracked_roots(loop: OpenLoop, factors: np.ndarray) -> np.ndarray:
    """Roots (1/s) of ``A + factors[k] gain B C`` in branch order (sweep tracker)."""
    return _tracked(_roots(loop, factors))


def _roots(loop: OpenLoop, factors: np.ndarray) -> np.ndarray:
    """Roots (1/s) of ``A + factors[k] gain B C`` in LAPACK's order, shape (k, n)."""
    loop_product = loop.gain * np.outer(loop.B, loop.C)
    stack = loop.A[None] + factors[:, None, None] * loop_product[None]
    return np.asarray(np.linalg.eigvals(stack).astype(complex))


def _tracked(values: np.ndarray) -> np.ndarray:
    from servoelastic.stability.tracking import track

    return np.asarray(np.take_along_axis(values, track(values), axis=-1))


class SolvedRoots:
    """The roots of one loop's ``A + f gain B C`` already solved, by the bits of ``f``.

    The matrix of a factor is built from the factor alone, element by element, so one
    factor (its dtype and bytes) is one matrix and its eigenvalues are the same numbers
    whichever path holds it: a refined path, a row's own path, its lattice
    (``tests/unit/test_margins_continuation_cache.py``). The lattices themselves are kept,
    so the same lattice is the same factors. ``solved`` counts the eigenproblems solved.
    """

    def __init__(self, loop: OpenLoop) -> None:
        self.loop = loop
        self.solved = 0
        self._rows: dict[bytes, np.ndarray] = {}
        self._lattices: dict[tuple[Factors, float, int], np.ndarray] = {}

    def roots(self, factors: np.ndarray) -> np.ndarray:
        """:func:`_roots` of ``factors``, solving only the factors not solved before."""
        factors = np.asarray(factors)
        tag = factors.dtype.str.encode()
        keys = [tag + f.tobytes() for f in factors]
        new = {k: i for i, k in enumerate(keys) if k not in self._rows}
        if new:
            values = _roots(self.loop, factors[list(new.values())])
            self._rows.update(zip(new, values, strict=True))
            self.solved += len(new)
        return np.stack([self._rows[k] for k in keys])

    def tracked(self, factors: np.ndarray) -> np.ndarray:
        """:func:`tracked_roots` of ``factors``."""
        return _tracked(self.roots(factors))

    def lattice(self, factor_of: Factors, span: float, points: int) -> np.ndarray:
        """``factor_of(linspace(0, span, points))``, computed once."""
        key = (factor_of, float(span), int(points))
        if key not in self._lattices:
            self._lattices[key] = np.asarray(factor_of(np.linspace(0.0, span, points)))
        return self._lattices[key]


def unclear_steps(tracked: np.ndarray, j: int) -> np.ndarray:
    """The steps ``k`` (point ``k`` to ``k+1``) of branch ``j`` that are not unambiguous: it
    moves by at least :data:`CLEAR_RATIO` of the distance from its last root to some other
    root of the next point, or from its new root to some other root of the last point."""
    if tracked.shape[1] < 2:
        return np.zeros(0, dtype=np.intp)
    # the rule is :func:`_chain_unclear`'s, on the chain that stays in column j (|x - y|
    # and |y - x| are the same floats, so these are the distances it measured itself)
    dist = step_distances(tracked)
    return _chain_unclear(dist, np.full(tracked.shape[0], j, dtype=np.intp))


def step_distances(values: np.ndarray) -> np.ndarray:
    """``|values[s, a] - values[s + 1, b]|`` (1/s), shape (k - 1, n, n), of roots
    ``values`` (k, n) at the points of a path: every root to every root of the next point."""
    return np.asarray(np.abs(values[:-1, :, None] - values[1:, None, :]))


def nearest_chain(
    values: np.ndarray, dist: np.ndarray, omega: float, nearest_old: np.ndarray | None = None
) -> tuple[complex, np.ndarray]:
    """The chain of nearest roots from the root nearest ``j omega`` (rad/s) at the last
    point of ``values`` back to the first: its root there, and its unclear steps.

    Parameters
    ----------
    values : ndarray, shape (k, n), complex
        Roots (1/s) at the path's points, in any order at each point (LAPACK's).
    dist : ndarray, shape (k - 1, n, n)
        ``|values[s, a] - values[s + 1, b]|`` (1/s) for each step ``s``.
    omega : float
        The crossing frequency, rad/s.
    nearest_old : ndarray of int, shape (k - 1, n), optional
        ``argmin(dist, axis=1)``, each root's nearest at the point before (or that of a
        longer path whose first ``k`` points these are: the rows of a shared path).

    Returns
    -------
    start : complex
        The chain's root at the first point.
    unclear : ndarray of int
        The steps of the chain that are not clear (:func:`unclear_steps`, on the chain).

    Notes
    -----
    Where a branch's every step is clear, it is this chain: a clear step moves the root by
    less than a quarter of its distance to every other root, at either end, so its two
    roots are each other's nearest; the tracker's branch that ends at the root is therefore
    this chain wherever the tracker's branch is clear, and a clear chain is the branch the
    tracker should follow. The chain needs no tracking of the other roots (one distance
    array per pass, shared by a path's rows), and its unclear steps are refined as the
    tracker's were. The test of each step reads its distances from ``dist`` (the same
    numbers :func:`unclear_steps` computes on the chain).
    """
    k = values.shape[0]
    index = np.empty(k, dtype=np.intp)
    index[-1] = int(np.argmin(np.abs(values[-1] - 1j * omega)))
    if k == 1:
        return complex(values[0, index[0]]), np.zeros(0, dtype=np.intp)
    if nearest_old is None:
        nearest_old = np.argmin(dist, axis=1)  # (k - 1, n): each root's nearest before
    chain = int(index[-1])
    for s in range(k - 2, -1, -1):
        chain = int(nearest_old[s, chain])
        index[s] = chain
    return complex(values[0, index[0]]), _chain_unclear(dist[: k - 1], index)


def _chain_unclear(dist: np.ndarray, index: np.ndarray) -> np.ndarray:
    """:func:`unclear_steps` of the chain of roots ``index[s]`` at each point ``s`` (its
    distances ``dist``, shape (k - 1, n, n), as in :func:`nearest_chain`)."""
    steps, n = dist.shape[0], dist.shape[1]
    if n < 2:
        return np.zeros(0, dtype=np.intp)
    s = np.arange(steps)
    old, new = index[:-1], index[1:]
    from_old = dist[s, old, :].copy()  # |old root - every root of the next point|
    to_new = dist[s, :, new].copy()  # |every root of the last point - new root|
    move = from_old[s, new]
    from_old[s, new] = np.inf  # the other roots only
    to_new[s, old] = np.inf
    ahead = np.min(from_old, axis=1)
    behind = np.min(to_new, axis=1)
    return np.flatnonzero(~(move < CLEAR_RATIO * np.minimum(ahead, behind)))


def fine_points(span: float, step: float) -> int:
    """Points of the lattice of a row at ``span``: equal steps of at most ``step``, at
    least two."""
    return max(int(np.ceil(abs(span) / step)), 2) + 1


def _inner(a: float, b: float) -> list[int]:
    """The lattice points that split the step from position ``a`` to ``b`` in
    :data:`SPLIT` (the integers nearest its ``SPLIT - 1`` inner divisions, strictly
    inside); empty for a step with no lattice point inside, a lattice step."""
    lo, hi = math.floor(a) + 1, math.ceil(b) - 1
    if lo > hi:
        return []
    # float arithmetic as numpy's on each division (IEEE, half to even in round)
    cuts = [float(a) + (float(b) - float(a)) * j / SPLIT for j in range(1, SPLIT)]
    return sorted({min(max(round(c), lo), hi) for c in cuts})


#: Lattice points before a lattice step that decide the tracker's pairing there, with its
#: own point and the next: :func:`servoelastic.stability.tracking.track`'s first pass pairs
#: the roots of neighbouring points, each corrector pass predicts from the previous pass's
#: pairing one step back, so after its two corrector passes the pairing of the step from
#: point ``p`` to ``p + 1`` is decided by the points ``p - 2`` to ``p + 1`` alone.
DECIDING_POINTS = 2


def lattice_step_pairing(solved: SolvedRoots, lattice: np.ndarray, p: int) -> np.ndarray:
    """The tracker's pairing, on the whole ``lattice``, of the step from its point ``p`` to
    ``p + 1``: ``pairing[b]`` is the root (LAPACK's index) at point ``p`` of the branch
    whose root at ``p + 1`` is ``b``, from the points ``p - 2`` to ``p + 1`` alone
    (:data:`DECIDING_POINTS`; ``tests/unit/test_margins_windowed_fallback.py`` checks it
    against the whole lattice tracked, step by step)."""
    from servoelastic.stability.tracking import track

    lo = max(p - DECIDING_POINTS, 0)
    order = track(solved.roots(lattice[lo : p + 2]))
    pairing = np.empty(order.shape[1], dtype=np.intp)
    pairing[order[-1]] = order[-2]
    return pairing


__all__ = [
    "CLEAR_RATIO",
    "DECIDING_POINTS",
    "SPLIT",
    "Factors",
    "SolvedRoots",
    "fine_points",
    "lattice_step_pairing",
    "nearest_chain",
    "step_distances",
    "tracked_roots",
    "unclear_steps",
]

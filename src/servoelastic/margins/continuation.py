"""Following the roots of a loop ``A + f(t) gain B C`` along a one-parameter path in ``t``.

A margin row is named after the root that its change of the loop (a gain factor, a phase
rotation; :mod:`~servoelastic.margins.crossing_roots`) carries onto the imaginary axis: the
roots are followed from ``t = 0`` (the nominal closed loop) to the row's ``t`` by the
sweep's tracker on eigenvalues alone (:func:`servoelastic.stability.tracking.track`), and
the row takes the root it started from.

The fine path of a row is its lattice: ``t`` from 0 to the row's end in equal steps of at
most ``step`` (:func:`_fine_root`, the definition). A continuation is first tried on a part
of that lattice: every :data:`COARSE`-th point, then the points of the lattice inside the
steps on which the followed root is not clear of the others (:func:`unclear_steps`), each
such step split in :data:`SPLIT`; a row whose root is clear at every step of its path takes
its start from there (the rule: a root that moves by less than :data:`CLEAR_RATIO` of its
distance to every other root, either way, is the same branch at both ends of the step, so
every clear path follows the same branch). Where an unclear step is already a step of the
lattice, the row is continued on the whole lattice; the points already solved are not
solved again (:class:`SolvedRoots`: the same factor, bit for bit, is the same matrix and so
the same eigenvalues), so falling back to the definition costs only the lattice points the
path did not hold.

:func:`continued_roots` follows the rows of one loop on one shared path: the rows of a
margin study's point all continue the same family (``A + f gain B C`` for the gain rows,
``A + e^(-j phi) gain B C`` for the phase rows), so one path on the farthest row's lattice,
with every row's end on it, replaces one path per row; a phase lead (``phi < 0``) is the
conjugate of a lag on a real loop, and joins the lags' path (``mirrored``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from servoelastic.margins.frequency_response import OpenLoop

#: A continuation is first tried on every ``COARSE``-th point of its lattice (steps this
#: many times the fine one); each step of a followed root that is not clear of the others
#: by 1 / :data:`CLEAR_RATIO` times its move is split in :data:`SPLIT` at lattice points,
#: until every step is clear or an unclear one is a lattice step. A 160 dB gain-stabilised
#: row of a 66-state loop (a 1 kHz bending mode of the 30-mode example) is 544 eigenproblems
#: on the fine steps and a few tens this way. Halving (``SPLIT = 2``) adds only the points
#: an unclear step needs (docs/performance.md, "Margin names on the fine lattice").
COARSE = 32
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
    dist = np.abs(tracked[:-1, :, None] - tracked[1:, None, :])
    return _chain_unclear(dist, np.full(tracked.shape[0], j, dtype=np.intp))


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


def continued_root(
    loop: OpenLoop,
    factor_of: Factors,
    span: float,
    step: float,
    omega: float,
    solved: SolvedRoots | None = None,
    mirrored: bool = False,
) -> complex:
    """The root of ``A + factor_of(0) gain B C`` that the tracker follows, through the loops
    ``A + factor_of(t) gain B C`` for ``t`` from 0 to ``span`` in steps of at most ``step``,
    to the root nearest ``j omega`` (rad/s) at ``factor_of(span)``.

    Tried first on every :data:`COARSE`-th point of the row's lattice: where every step of
    the followed branch is unambiguous (:func:`unclear_steps`) the start is kept; the
    unclear steps longer than a lattice step are split in :data:`SPLIT` at lattice points
    and the branch is tracked again, until it is clear. Where an unclear step is already a
    lattice step the continuation is redone on the whole lattice, the definition
    (:func:`_fine_root`). One row of :func:`continued_roots`.
    """
    return continued_roots(loop, factor_of, [span], step, [omega], solved, mirrored)[0]


def continued_roots(
    loop: OpenLoop,
    factor_of: Factors,
    spans: Sequence[float],
    step: float,
    omegas: Sequence[float],
    solved: SolvedRoots | None = None,
    mirrored: bool = False,
) -> list[complex]:
    """:func:`continued_root` of every row ``(spans[i], omegas[i])`` of one loop, on one
    shared path per direction of ``t``.

    The path lies on the lattice of the farthest row's ``t`` (rows with ``t < 0`` on a
    second one) and holds every row's end. Each row is checked on its own part of the path,
    from 0 to its end: its start is kept where its followed root is clear there; the unclear
    steps of the rows not yet clear are split (the unclear steps of one row, for a single
    row). A row whose unclear step is already a lattice step takes its own path, alone;
    alone, its whole lattice. ``solved``: the roots already solved of this loop (shared by
    every path of a loop's rows, and with their lattices).

    ``mirrored``: the family is its own mirror, ``factor_of(-t) = conj(factor_of(t))`` on a
    real loop (a phase rotation), so the roots at ``-t`` are the conjugates of those at
    ``t``: a row at ``t < 0`` is the conjugate of the row at ``|t|`` and ``-omega``, and
    joins the positive path (:func:`_mirrored_start`); not on its fallbacks.
    """
    solved = SolvedRoots(loop) if solved is None else solved
    out: list[complex | None] = [None] * len(spans)
    flip = [mirrored and float(t) < 0.0 for t in spans]
    run = [
        (abs(float(t)), -float(w)) if f else (float(t), float(w))
        for t, w, f in zip(spans, omegas, flip, strict=True)
    ]
    for sign in (1.0, -1.0):
        rows = [i for i, (t, _) in enumerate(run) if (t >= 0.0) == (sign > 0.0)]
        if rows:
            _shared_path(solved, factor_of, run, step, rows, out, {i for i in rows if flip[i]})
    # the rows left: alone on their own paths; a row alone, its whole lattice
    if len(spans) == 1:
        return [
            out[0]
            if out[0] is not None
            else _fine_root(solved.loop, factor_of, float(spans[0]), step, float(omegas[0]), solved)
        ]
    return [
        value
        if value is not None
        else continued_root(
            solved.loop, factor_of, float(spans[i]), step, float(omegas[i]), solved, mirrored
        )
        for i, value in enumerate(out)
    ]


def _mirrored_start(nominal: np.ndarray, start: complex) -> complex | None:
    """The nominal root (1/s) a mirrored row starts from: the conjugate of its mirror's
    start, which is a root of the same real nominal loop, matched to the nearest of
    ``nominal`` (the roots at ``t = 0`` as solved); ``None`` where that is not clear (a
    second root within 1 / :data:`CLEAR_RATIO` times the distance: coincident roots), and
    the row is continued on its own path."""
    gaps = np.abs(nominal - np.conj(start))
    first, second = np.argsort(gaps)[:2] if gaps.size > 1 else (int(np.argmin(gaps)), None)
    if second is not None and not gaps[first] < CLEAR_RATIO * gaps[second]:
        return None
    return complex(nominal[first])


def _shared_path(
    solved: SolvedRoots,
    factor_of: Factors,
    run: list[tuple[float, float]],
    step: float,
    rows: list[int],
    out: list[complex | None],
    flipped: set[int],
) -> None:
    """The rows ``rows`` (of one sign; ``run[i]`` their ``(t, omega)``) on one path of the
    farthest one's lattice; ``out[i]`` set for every row found clear (for a row of
    ``flipped``, a mirrored one, its own start: :func:`_mirrored_start`)."""
    spans = [run[i][0] for i in rows]
    omegas = {i: run[i][1] for i in rows}
    far = max(abs(t) for t in spans)
    span = spans[int(np.argmax([abs(t) for t in spans]))]
    fine = fine_points(far, step)
    lattice = solved.lattice(factor_of, span, fine)
    n = fine - 1
    # path points by position in lattice steps: lattice points at the integers, each row's
    # end at its own t (an integer position is that lattice point: the farthest row's end)
    ends = {
        i: abs(t) / far * n if far > 0.0 else float(n) for i, t in zip(rows, spans, strict=True)
    }
    end_factors = {
        i: np.asarray(factor_of(np.array([t])))[0] for i, t in zip(rows, spans, strict=True)
    }
    coarse = max(int(np.ceil(far / (COARSE * step))), 2)
    points = {int(k) for k in np.round(np.linspace(0.0, n, coarse + 1))}
    pending = list(rows)
    while pending:
        x = np.array(sorted(points | {e for i, e in ends.items() if e != round(e)}))
        # the lattice's own factors at its points, each row's end factor at its end
        whole = x == np.round(x)
        factors = np.empty(x.size, dtype=lattice.dtype)
        factors[whole] = lattice[x[whole].astype(np.intp)]
        for j in np.flatnonzero(~whole):
            factors[j] = end_factors[_end_at(ends, x[j])]
        values = solved.roots(factors)
        # distances of every root to every root of the next point, for every row's chain
        dist = np.abs(values[:-1, :, None] - values[1:, None, :])
        nearest_old = np.argmin(dist, axis=1)
        split: set[int] = set()
        still = []
        for i in pending:
            k = int(np.searchsorted(x, ends[i]))
            start, unclear = nearest_chain(values[: k + 1], dist[:k], omegas[i], nearest_old)
            if unclear.size == 0:
                out[i] = _mirrored_start(values[0], start) if i in flipped else start
                continue
            inner = [_inner(x[s], x[s + 1]) for s in unclear]
            if all(inner):
                split.update(p for points_in in inner for p in points_in)
                still.append(i)
            # rows with an unclear lattice step leave the shared path (their own path below)
        pending = still
        points |= split


def _end_at(ends: dict[int, float], position: float) -> int:
    return next(i for i, e in ends.items() if e == position)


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


def _fine_root(
    loop: OpenLoop,
    factor_of: Factors,
    span: float,
    step: float,
    omega: float,
    solved: SolvedRoots | None = None,
) -> complex:
    """The tracked start of the root nearest ``j omega`` at ``span`` on the row's whole
    lattice (steps of at most ``step``), the definition :func:`continued_root` falls back
    to."""
    solved = SolvedRoots(loop) if solved is None else solved
    tracked = solved.tracked(solved.lattice(factor_of, span, fine_points(span, step)))
    j = int(np.argmin(np.abs(tracked[-1] - 1j * omega)))
    return complex(tracked[0, j])


__all__ = [
    "CLEAR_RATIO",
    "COARSE",
    "SPLIT",
    "SolvedRoots",
    "continued_root",
    "continued_roots",
    "fine_points",
    "nearest_chain",
    "tracked_roots",
    "unclear_steps",
]

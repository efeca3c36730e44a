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
lattice, the row takes the tracker's own pairing of that step, which the four lattice
points around it decide (:func:`~servoelastic.margins.chains.lattice_step_pairing`), and
goes on with its chain of nearest roots elsewhere (:func:`_windowed_root`): the
definition's start from those points instead of every lattice point. The points already
solved are not solved again (:class:`SolvedRoots`: the same factor, bit for bit, is the
same matrix and so the same eigenvalues).

:func:`continued_roots` follows the rows of one loop on one shared path: the rows of a
margin study's point all continue the same family (``A + f gain B C`` for the gain rows,
``A + e^(-j phi) gain B C`` for the phase rows), so one path on the farthest row's lattice,
with every row's end on it, replaces one path per row; a phase lead (``phi < 0``) is the
conjugate of a lag on a real loop, and joins the lags' path (``mirrored``).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from servoelastic.margins.chains import (
    CLEAR_RATIO,
    DECIDING_POINTS,
    SPLIT,
    Factors,
    SolvedRoots,
    _inner,
    fine_points,
    lattice_step_pairing,
    nearest_chain,
    step_distances,
    tracked_roots,
    unclear_steps,
)
from servoelastic.margins.frequency_response import OpenLoop

#: A continuation is first tried on every ``COARSE``-th point of its lattice (steps this
#: many times the fine one); each step of a followed root that is not clear of the others
#: by 1 / :data:`CLEAR_RATIO` times its move is split in :data:`SPLIT` at lattice points,
#: until every step is clear or an unclear one is a lattice step. A 160 dB gain-stabilised
#: row of a 66-state loop (a 1 kHz bending mode of the 30-mode example) is 544 eigenproblems
#: on the fine steps and a few tens this way. Halving (``SPLIT = 2``) adds only the points
#: an unclear step needs (docs/performance.md, "Margin names on the fine lattice").
COARSE = 32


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
    lattice step the tracker's own pairing of that step decides it (:func:`_windowed_root`):
    the start of the definition, the whole lattice tracked (:func:`_fine_root`). One row of
    :func:`continued_roots`.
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
    alone, the tracker's pairing at such steps (:func:`_windowed_root`). ``solved``: the
    roots already solved of this loop (shared by every path of a loop's rows, and with
    their lattices).

    ``mirrored``: the family is its own mirror, ``factor_of(-t) = conj(factor_of(t))`` on a
    real loop (a phase rotation), so the roots at ``-t`` are the conjugates of those at
    ``t``: a row at ``t < 0`` is the conjugate of the row at ``|t|`` and ``-omega``, and
    joins the positive path (:func:`_mirrored_start`), alone too, unless its mirrored start
    is not clear.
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
    # the rows left: alone on their own paths; a row alone, the tracker's own steps at
    # its unclear lattice steps
    if len(spans) == 1:
        if out[0] is not None:
            return [out[0]]
        return [
            _windowed_root(solved, factor_of, float(spans[0]), step, float(omegas[0]), mirrored)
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
    points = _coarse_points(far, step, n)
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
        dist = step_distances(values)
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


def _coarse_points(span: float, step: float, n: int) -> set[int]:
    """The first points of a path on a lattice of ``n`` steps to ``span``: every
    :data:`COARSE`-th lattice step of at most ``step``, at least two steps."""
    coarse = max(int(np.ceil(abs(span) / (COARSE * step))), 2)
    return {int(k) for k in np.round(np.linspace(0.0, n, coarse + 1))}


def _end_at(ends: dict[int, float], position: float) -> int:
    return next(i for i, e in ends.items() if e == position)


def _windowed_root(
    solved: SolvedRoots,
    factor_of: Factors,
    span: float,
    step: float,
    omega: float,
    mirrored: bool = False,
) -> complex:
    """The start of a row left unclear on its own path (:func:`continued_root`): its chain
    of nearest roots on the clear steps, the tracker's own pairing
    (:func:`lattice_step_pairing`) on its unclear lattice steps.

    The path starts as :func:`_shared_path`'s (every :data:`COARSE`-th lattice point); an
    unclear step longer than a lattice step is split in :data:`SPLIT`, an unclear lattice
    step takes the tracker's pairing from the four lattice points that decide it, until
    every other step is clear. Where the chain is clear it is the tracker's branch
    (:func:`nearest_chain`), and where it is not, the tracker's pairing is the whole
    lattice's: the start of :func:`_fine_root` (the whole lattice tracked), from the points
    around the unclear steps instead of every lattice point. A mirrored lead (``mirrored``,
    ``span < 0``) is continued as the conjugate of its lag, as on the shared path, and on
    its own lattice where that start is not clear (:func:`_mirrored_start`).
    """
    if mirrored and span < 0.0:
        start = _windowed_root(solved, factor_of, -span, step, -omega)
        nominal = solved.roots(solved.lattice(factor_of, -span, fine_points(span, step))[:1])
        found = _mirrored_start(nominal[0], start)
        if found is not None:
            return found
    fine = fine_points(span, step)
    lattice = solved.lattice(factor_of, span, fine)
    n = fine - 1
    points = _coarse_points(span, step, n)
    pairings: dict[int, np.ndarray] = {}
    while True:
        x = np.array(sorted(points))
        values = solved.roots(lattice[x])
        dist = step_distances(values)
        nearest_old = np.argmin(dist, axis=1)
        decided = np.zeros(x.size - 1, dtype=bool)
        for s in np.flatnonzero(np.diff(x) == 1):
            if int(x[s]) in pairings:
                nearest_old[s] = pairings[int(x[s])]
                decided[s] = True
        start, unclear = nearest_chain(values, dist, omega, nearest_old)
        unclear = unclear[~decided[unclear]]
        if unclear.size == 0:
            return start
        for s in unclear:
            inner = _inner(float(x[s]), float(x[s + 1]))
            if inner:
                points.update(inner)
                continue
            p = int(x[s])
            pairings[p] = lattice_step_pairing(solved, lattice, p)
            points.update(range(max(p - DECIDING_POINTS, 0), p + 2))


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

"""Following the roots of a loop ``A + f(t) gain B C`` along a one-parameter path in ``t``.

A margin row is named after the root that its change of the loop (a gain factor, a phase
rotation; :mod:`~servoelastic.margins.crossing_roots`) carries onto the imaginary axis: the
roots are followed from ``t = 0`` (the nominal closed loop) to the row's ``t`` by the
sweep's tracker on eigenvalues alone (:func:`servoelastic.stability.tracking.track`), and
the row takes the root it started from. The path is fine (steps of at most ``step``) only
where it has to be: it starts on steps :data:`COARSE` times longer and splits only the steps
on which the followed root is not clear of the others (:func:`unclear_steps`), so a long
path on which the roots barely move costs a few eigenproblems.

:func:`continued_roots` follows the rows of one loop on one shared path: the rows of a
margin study's point all continue the same family (``A + f gain B C`` for the gain rows,
``A + e^(-j phi) gain B C`` for the phase rows), so one tracked path to the farthest row,
with every row's end on it, replaces one path per row.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from servoelastic.margins.frequency_response import OpenLoop

#: A continuation is first tried on steps this many times longer than the fine ones; each
#: step of a followed root that is not clear of the others by 1 / :data:`CLEAR_RATIO` times
#: its move is split in :data:`SPLIT`, until every step is clear or an unclear one is a fine
#: step. A 160 dB gain-stabilised row of a 66-state loop (a 1 kHz bending mode of the
#: 30-mode example) is 544 eigenproblems on the fine steps and a few tens this way.
COARSE = 16
SPLIT = 4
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


class _Solved:
    """The roots of one path's points already solved, by the path parameter ``u``: a
    refined path keeps its points and adds some (:func:`_split`), so each pass of
    :func:`continued_roots` solves only the new ones. The matrix of a point is the same
    array whatever path holds it, so its roots are the same numbers
    (``tests/unit/test_margins_continuation_cache.py``)."""

    def __init__(self, loop: OpenLoop) -> None:
        self.loop = loop
        self.u = np.zeros(0)
        self.values: np.ndarray | None = None

    def tracked(self, u: np.ndarray, factors: np.ndarray) -> np.ndarray:
        """:func:`tracked_roots` of ``factors`` (the factors at the points ``u``)."""
        known = np.isin(u, self.u)
        new = _roots(self.loop, factors[~known])
        if self.values is None:
            values = new
        else:
            values = np.empty((u.size, new.shape[1]), dtype=complex)
            values[~known] = new
            values[known] = self.values[np.searchsorted(self.u, u[known])]
        self.u, self.values = u, values
        return _tracked(values)


def unclear_steps(tracked: np.ndarray, j: int) -> np.ndarray:
    """The steps ``k`` (point ``k`` to ``k+1``) of branch ``j`` that are not unambiguous: it
    moves by at least :data:`CLEAR_RATIO` of the distance from its last root to some other
    root of the next point, or from its new root to some other root of the last point."""
    if tracked.shape[1] < 2:
        return np.zeros(0, dtype=np.intp)
    old, new = tracked[:-1], tracked[1:]
    move = np.abs(new[:, j] - old[:, j])
    others = np.delete(np.arange(tracked.shape[1]), j)
    ahead = np.min(np.abs(new[:, others] - old[:, j, None]), axis=1)
    behind = np.min(np.abs(old[:, others] - new[:, j, None]), axis=1)
    return np.flatnonzero(~(move < CLEAR_RATIO * np.minimum(ahead, behind)))


def continued_root(
    loop: OpenLoop, factor_of: Factors, span: float, step: float, omega: float
) -> complex:
    """The root of ``A + factor_of(0) gain B C`` that the tracker follows, through the loops
    ``A + factor_of(t) gain B C`` for ``t`` from 0 to ``span`` in steps of at most ``step``,
    to the root nearest ``j omega`` (rad/s) at ``factor_of(span)``.

    Tried first on steps :data:`COARSE` times longer: where every step of the followed
    branch is unambiguous (:func:`unclear_steps`) the start is kept; the unclear steps
    longer than the fine ones are split in :data:`SPLIT` and the branch is tracked again,
    until it is clear. Where an unclear step is already a fine one the continuation is redone
    on the fine steps throughout, the definition (the cost of a continuation is its
    eigenproblems, and most of a long path is clear on long steps). One row of
    :func:`continued_roots`.
    """
    return continued_roots(loop, factor_of, [span], step, [omega])[0]


def continued_roots(
    loop: OpenLoop,
    factor_of: Factors,
    spans: Sequence[float],
    step: float,
    omegas: Sequence[float],
) -> list[complex]:
    """:func:`continued_root` of every row ``(spans[i], omegas[i])`` of one loop, on one
    shared path per direction of ``t``.

    The path runs from 0 to the farthest row's ``t`` (rows with ``t < 0`` on a second one)
    and holds every row's end. Each row is checked on its own part of the path, from 0 to its
    end: its start is kept where its followed root is clear there; the unclear steps of the
    rows not yet clear are split (the unclear steps of one row, for a single row). A row
    whose unclear step is already a fine one takes its own path, alone; alone, the fine
    path throughout.
    """
    out: list[complex | None] = [None] * len(spans)
    for sign in (1.0, -1.0):
        rows = [i for i, t in enumerate(spans) if (t >= 0.0) == (sign > 0.0)]
        if not rows:
            continue
        far = max(abs(float(spans[i])) for i in rows)
        ends = {i: abs(float(spans[i])) / far if far > 0.0 else 1.0 for i in rows}
        fine = max(int(np.ceil(far / step)), 2) + 1
        h = 1.0 / (fine - 1)
        u = np.linspace(0.0, 1.0, max(int(np.ceil(far / (COARSE * step))), 2) + 1)
        u = np.unique(np.concatenate([u, list(ends.values())]))
        pending = list(rows)
        solved = _Solved(loop)
        while pending and u.size < fine:
            tracked = solved.tracked(u, factor_of(sign * far * u))
            split: list[int] = []
            still = []
            for i in pending:
                k = int(np.searchsorted(u, ends[i]))
                j = int(np.argmin(np.abs(tracked[k] - 1j * float(omegas[i]))))
                unclear = unclear_steps(tracked[: k + 1], j)
                if unclear.size == 0:
                    out[i] = complex(tracked[0, j])
                elif np.all(u[unclear + 1] - u[unclear] > h * (1.0 + 1e-9)):
                    split.extend(unclear.tolist())
                    still.append(i)
            # rows with an unclear fine step leave the shared path (their own path below)
            pending = still
            if pending:
                u = _split(u, np.unique(np.asarray(split, dtype=np.intp)), h)
    # the rows left: alone on their own paths; a row alone, the fine path
    alone = _fine_root if len(spans) == 1 else continued_root
    return [
        value
        if value is not None
        else alone(loop, factor_of, float(spans[i]), step, float(omegas[i]))
        for i, value in enumerate(out)
    ]


def _fine_root(
    loop: OpenLoop, factor_of: Factors, span: float, step: float, omega: float
) -> complex:
    """The tracked start of the root nearest ``j omega`` at ``span`` on the fine steps
    throughout (at most ``step``), the definition :func:`continued_root` falls back to."""
    fine = max(int(np.ceil(abs(span) / step)), 2) + 1
    tracked = tracked_roots(loop, factor_of(np.linspace(0.0, span, fine)))
    j = int(np.argmin(np.abs(tracked[-1] - 1j * omega)))
    return complex(tracked[0, j])


def _split(u: np.ndarray, steps: np.ndarray, h: float) -> np.ndarray:
    """``u`` with each of ``steps`` (intervals ``u[k], u[k+1]``) split in :data:`SPLIT`
    pieces, or in as many as its length holds fine steps ``h``."""
    lengths = u[steps + 1] - u[steps]
    pieces = np.minimum(SPLIT, np.ceil(lengths / h * (1.0 - 1e-9)).astype(int))
    inner = [
        u[k] + length * np.arange(1, p) / p
        for k, length, p in zip(steps, lengths, pieces, strict=True)
    ]
    return np.sort(np.concatenate([u, *inner]))


__all__ = [
    "CLEAR_RATIO",
    "COARSE",
    "SPLIT",
    "continued_root",
    "continued_roots",
    "tracked_roots",
    "unclear_steps",
]

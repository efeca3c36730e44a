"""The lowest flutter and divergence onsets of a sweep, solved only as far up the grid as
they can lie.

A gain study (and the mode-convergence study) wants, per pencil, only the *lowest* onset of
each kind. The tracking is causal (a prefix of the grid is tracked as the whole grid is,
:func:`.tracking.tracked_pieces`) and so are the sign changes and their refinement, so the
lowest onsets found on a prefix ``q[:K+1]`` are the whole grid's once nothing beyond the
prefix can be lower (:func:`settled`):

- every bracket not yet seen starts at or above ``q[b]``, ``b`` the earliest point at which
  some branch was last off the neutral band (a bracket widens across neutral points);
- the prefix's structural flags are the whole grid's: no moving branch inside the neutral
  band at every point of the prefix (the backstop flag of :func:`.sweep.with_structural`
  is taken over the whole grid and changes which branches are skipped);
- the lowest flutter onset of the prefix lies at or below ``q[b]``;
- the lowest divergence onset too, or the deflated pencil has no generalised eigenvalue
  ``mu`` (``det(A0 + mu A1) = 0``) near the real axis between ``q[b]`` and the grid's end
  (:data:`NEAR_REAL`): a divergence, exact or a root refined to within the neutral band of
  zero, needs the pencil (nearly) singular there.

Otherwise the next block of the grid is solved and the test repeated; on the whole grid the
onsets are exactly the full sweep's. Results are the full sweep's to the bit
(``tests/unit/test_stability_prefix_onsets.py``).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from servoelastic.stability.crossings import Crossing, resolved_crossings
from servoelastic.stability.refinement import RefineCache
from servoelastic.stability.sign_changes import _sides
from servoelastic.stability.structural import Deflation
from servoelastic.stability.sweep import with_structural
from servoelastic.stability.tracking import tracked_pieces
from servoelastic.vehicle import FloatArray

Onsets = tuple[Crossing | None, Crossing | None]

#: A generalised eigenvalue ``mu`` of the deflated pencil with ``|Im mu|`` at most this
#: fraction of the grid's end counts as a possible divergence (at ``Re mu``): a root refined
#: into the neutral band of zero (``|lambda| <= 1.4e-7`` of the spectral radius) needs
#: ``mu`` within about that fraction of the real axis, this is four orders wider.
NEAR_REAL = 1e-3

_KINDS = ("flutter", "divergence")


def lowest_onsets(
    deflation: Deflation,
    q: FloatArray,
    roots: NDArray[np.complex128],
    tol: FloatArray,
    structural: NDArray[np.bool_],
    cache: RefineCache | None = None,
) -> Onsets:
    """The lowest flutter onset and lowest divergence onset, refining as few brackets as
    possible: candidates in order of their bracket start, stopping once a refined value of
    each kind lies below every remaining bracket. ``cache``: the brackets of this pencil
    already refined on a prefix of ``q`` (:class:`.refinement.RefineCache`), reused."""
    best: dict[str, Crossing] = {}
    groups = resolved_crossings(deflation, q, roots, tol, structural, onsets_only=True, cache=cache)
    for group in groups:
        if not group:
            continue
        if all(k in best and best[k].dynamic_pressure <= group[0].lower for k in _KINDS):
            break
        for found in group:
            if not found.onset:
                continue
            current = best.get(found.crossing.kind)
            if current is None or found.crossing.dynamic_pressure < current.dynamic_pressure:
                best[found.crossing.kind] = found.crossing
    return best.get("flutter"), best.get("divergence")


def unseen_start(roots: NDArray[np.complex128], tol: FloatArray, skip: NDArray[np.bool_]) -> int:
    """The lowest grid index at which a bracket beyond the prefix ``roots`` (k, n) can
    start: per non-skipped branch its last point off the neutral band (the last point when
    none is), the smallest of them."""
    side = _sides(roots, tol)[:, ~skip]
    last = roots.shape[0] - 1
    if side.shape[1] == 0:
        return last
    off = side != 0
    # index of the last off-band point per branch (the last point when the branch is
    # neutral throughout: it can only leave the band after it)
    latest = np.where(np.any(off, axis=0), last - np.argmax(off[::-1], axis=0), last)
    return int(np.min(latest))


def divergence_candidates(deflation: Deflation, top: float) -> FloatArray:
    """``Re mu`` of the deflated pencil's finite generalised eigenvalues near the real axis
    (:data:`NEAR_REAL` of ``top``, Pa): the only places a divergence can be (Pa)."""
    if deflation.A0.shape[0] == 0:
        return np.zeros(0)
    with np.errstate(divide="ignore", invalid="ignore"):
        mu = scipy.linalg.eigvals(deflation.A0, -deflation.A1)
    near = np.isfinite(mu) & (np.abs(mu.imag) <= NEAR_REAL * max(abs(top), 1.0))
    return np.asarray(mu.real[near])


def settled(
    onsets: Onsets, q: FloatArray, bound: int, candidates: FloatArray, structural_ok: bool
) -> bool:
    """Whether a prefix's lowest ``onsets`` are the whole grid's (see the module notes):
    ``bound`` from :func:`unseen_start`, ``candidates`` from :func:`divergence_candidates`."""
    if not structural_ok:
        return False
    flutter, divergence = onsets
    floor = float(q[bound])
    if flutter is None or flutter.dynamic_pressure > floor:
        return False
    if divergence is not None:
        return divergence.dynamic_pressure <= floor
    slack = 1e-9 * float(q[-1] - q[0])
    return not np.any((candidates >= floor - slack) & (candidates <= q[-1] + slack))


def worth_refining(
    q: FloatArray, bound: int, candidates: FloatArray, last: tuple[float, bool] | None
) -> bool:
    """A cheap test before a prefix's onsets are refined again: false where :func:`settled`
    cannot newly hold. ``last`` is ``(floor, divergence settled)`` of the previous
    refinement (``None`` before the first). When a possible divergence lies beyond
    ``q[bound]`` and none was settled before, a divergence at or below ``q[bound]`` must be
    a new one, between the previous floor and this one: with no candidate there, false."""
    if last is None:
        return True
    slack = 1e-9 * float(q[-1] - q[0])
    floor = float(q[bound])
    beyond = np.any((candidates >= floor - slack) & (candidates <= q[-1] + slack))
    if not beyond or last[1]:
        return True
    return bool(np.any((candidates > last[0] - slack) & (candidates <= floor + slack)))


def prefix_onsets(
    block: list[Deflation],
    q: FloatArray,
    solve: Callable[[int, int], tuple[NDArray[np.complex128], None]],
    step: int,
) -> list[Onsets]:
    """The lowest onsets of each pencil of ``block`` (one size) on the grid ``q`` (Pa),
    solving blocks of ``step`` points (``solve(start, stop)``: eigenvalues (b, points, m))
    only until every pencil's onsets are :func:`settled`."""
    found: list[Onsets | None] = [None] * len(block)
    last: list[tuple[float, bool] | None] = [None] * len(block)
    candidates = [divergence_candidates(d, float(q[-1])) for d in block]
    # each pencil's prefixes share their refined brackets (the same numbers, once each)
    caches = [RefineCache() for _ in block]
    pieces: list[NDArray[np.complex128]] = []
    for piece, _, _ in tracked_pieces(solve, q.size, step):
        pieces.append(piece)
        moving = np.concatenate(pieces, axis=-2)
        stop = moving.shape[-2]
        for i, deflation in enumerate(block):
            if found[i] is not None:
                continue
            roots, structural, tol = with_structural(moving[i], deflation.n_structural)
            if stop == q.size:
                found[i] = lowest_onsets(deflation, q, roots, tol, structural, caches[i])
                continue
            if np.any(structural[: roots.shape[1] - deflation.n_structural]):
                continue  # a moving branch neutral throughout: its flag may change
            bound = unseen_start(roots, tol, structural)
            if not worth_refining(q, bound, candidates[i], last[i]):
                continue
            onsets = lowest_onsets(deflation, q[:stop], roots, tol, structural, caches[i])
            if settled(onsets, q, bound, candidates[i], True):
                found[i] = onsets
            divergence = onsets[1]
            floor = float(q[bound])
            last[i] = (floor, divergence is not None and divergence.dynamic_pressure <= floor)
        if all(f is not None for f in found):
            break
    return [f for f in found if f is not None]


__all__ = [
    "NEAR_REAL",
    "Onsets",
    "divergence_candidates",
    "lowest_onsets",
    "prefix_onsets",
    "settled",
    "unseen_start",
    "worth_refining",
]

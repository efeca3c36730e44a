"""Exact instability crossings of a tracked root sweep: divergence and flutter, both ways.

A *sign change* of a branch is a grid interval ``[q_a, q_b]`` over which its real part goes
from one side of the neutral band (:data:`.structural.ZERO_RTOL`) to the other, skipping
points inside the band. Each is bracketed and refined:

- both ends real: *divergence*, a real root through zero, so ``det(A0 + qbar A1) = 0``; the
  real generalised eigenvalues of ``(A0, -A1)`` on the deflated pencil give every such
  crossing in the interval exactly, each classified by the slope of its root through zero
  (:mod:`.real_crossings`), so two divergences between two grid points are two entries;
- otherwise *flutter*, a complex pair through the imaginary axis: ``brentq`` on the real
  part of the root of ``A0 + qbar A1`` nearest to the branch's linear continuation across
  the bracket (that root equals the tracked one at both ends, so the bracket holds).

The two members of a pair change sign in the same interval; one entry is reported, named
after the member with positive imaginary part. A branch that starts inside the neutral band
(a root at zero at ``qbar = 0``, like the rigid-body pair of an airframe without aerodynamic
load) and leaves it into the left half plane is not an instability; one that leaves it into
the right half plane is an onset at the start of the range. An interval across which some
root turns between real and complex is swept again locally before refining
(:func:`resolved_crossings`). What the grid cannot show, it does not report: a complex pair
that enters and leaves the right half plane between two grid points is not seen, nor is a
real root that does so in an interval where no branch changes sign.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import linear_sum_assignment

from servoelastic.model.channel import ChannelModel
from servoelastic.stability import blas
from servoelastic.stability.real_crossings import pencil_roots
from servoelastic.stability.refinement import (
    QBAR_RTOL,
    Crossing,
    Found,
    RefineCache,
    _real,
    refine,
    refine_interval,
)
from servoelastic.stability.sign_changes import SignChange, sign_changes
from servoelastic.stability.structural import Deflation, deflate_structural, zero_tolerance
from servoelastic.stability.sweep import RootSweep, mode_name
from servoelastic.vehicle import FloatArray


@dataclass(frozen=True)
class Instability:
    """One crossing of the stability boundary by one branch.

    Attributes
    ----------
    kind : {"divergence", "flutter"}
        ``divergence``: a real root through zero; ``flutter``: a complex pair through the
        imaginary axis (one entry per pair).
    onset : bool
        True when the root enters the right half plane as ``qbar`` rises, False for a
        recovery (it leaves).
    dynamic_pressure : float
        Critical dynamic pressure, Pa, refined to 1e-6 relative or better.
    frequency_hz : float
        ``|Im lambda| / 2 pi`` at the crossing, Hz (0 for divergence).
    branch : str
        The mode the crossing root belongs to: its branch label
        (:attr:`RootSweep.branch_labels`) without the ``" (conj)"`` of a pair's second
        member (:func:`mode_name`), e.g. ``"bending-2"``, ``"rigid #2"``.
    """

    kind: Literal["divergence", "flutter"]
    onset: bool
    dynamic_pressure: float
    frequency_hz: float
    branch: str

    def to_dict(self) -> dict[str, object]:
        """JSON-ready ``{kind, onset, dynamic_pressure, frequency_hz, branch}``."""
        return {
            "kind": self.kind,
            "onset": self.onset,
            "dynamic_pressure": self.dynamic_pressure,
            "frequency_hz": self.frequency_hz,
            "branch": self.branch,
        }


#: Points of the local sweep that resolves an interval where roots turn between real and
#: complex (see :func:`resolved_crossings`).
SUB_POINTS = 33


def resolved_crossings(
    deflation: Deflation,
    q: FloatArray,
    roots: NDArray[np.complex128],
    zero_tolerance: FloatArray,
    skip: NDArray[np.bool_],
    onsets_only: bool = False,
    cache: RefineCache | None = None,
) -> Iterator[list[Found]]:
    """Refined crossings, one list per bracketing interval, by ascending interval start.

    Each interval with a sign change is refined as a whole (:func:`refine_interval`), so
    several crossings between two grid points are each found once. Where some branch
    turns between real and complex across an interval (a pair meeting on the real axis),
    the grid's sign changes are not enough: a pair can recover and one of its real roots
    diverge within the same interval, leaving a single net sign change. Such an interval
    is swept again locally (:data:`SUB_POINTS` points, tracked from the coarse roots at its
    start) and every sign change found there is refined instead. A divergence already
    reported from an earlier, overlapping interval (brackets widen across neutral points)
    is not reported again. ``onsets_only`` drops recoveries outside such intervals (gain
    studies). ``cache``: the refinements of this pencil on this grid's prefixes so far,
    reused and added to (:class:`.refinement.RefineCache`).
    """
    changes = sign_changes(roots, zero_tolerance, skip)
    intervals: dict[tuple[int, int], list[SignChange]] = {}
    for change in changes:
        intervals.setdefault((change.start, change.stop), []).append(change)
    real = _real(roots, zero_tolerance)
    if cache is None:
        exact = pencil_roots(deflation.A0, deflation.A1)
    else:
        if cache.exact is None:
            cache.exact = pencil_roots(deflation.A0, deflation.A1)
        exact = cache.exact
    reported: list[tuple[float, bool]] = []
    for (a, b), group in sorted(intervals.items()):
        mixed = bool(np.any((real[a] != real[b]) & ~skip))
        if mixed and cache is not None:
            key = (a, b, roots[a].tobytes(), skip.tobytes())
            if key not in cache.resolved:
                cache.resolved[key] = _resolve(deflation, q, roots, skip, a, b, exact)
            found = cache.resolved[key]
        elif mixed:
            found = _resolve(deflation, q, roots, skip, a, b, exact)
        else:
            kept = [c for c in group if c.onset or not onsets_only]
            if not kept:
                continue
            found = refine_interval(deflation, q, roots, zero_tolerance, skip, kept, exact, cache)
            if onsets_only:
                found = [f for f in found if f.onset]
        new = [f for f in found if not _seen(f, reported, float(q[b] - q[a]))]
        reported += [(f.crossing.dynamic_pressure, f.onset) for f in new if _is_divergence(f)]
        yield new


def _is_divergence(found: Found) -> bool:
    return found.crossing.kind == "divergence"


def _seen(found: Found, reported: list[tuple[float, bool]], width: float) -> bool:
    if not _is_divergence(found):
        return False
    qc = found.crossing.dynamic_pressure
    return any(abs(qc - q) <= 1e-9 * width and onset == found.onset for q, onset in reported)


def _resolve(
    deflation: Deflation,
    q: FloatArray,
    roots: NDArray[np.complex128],
    skip: NDArray[np.bool_],
    a: int,
    b: int,
    exact: tuple[np.ndarray, np.ndarray],
) -> list[Found]:
    from servoelastic.stability.sweep import tracked_roots

    fine = np.linspace(q[a], q[b], SUB_POINTS)
    moving, _ = tracked_roots(deflation, fine, with_vectors=True)
    m = moving.shape[1]
    # the sub-sweep starts from the same matrix as the coarse point: match its branches
    rows, cols = linear_sum_assignment(np.abs(moving[0][:, None] - roots[a, :m][None, :]))
    aligned = np.empty_like(moving)
    aligned[:, cols] = moving[:, rows]
    full = np.hstack([aligned, np.zeros((fine.size, roots.shape[1] - m), dtype=complex)])
    tol = zero_tolerance(full)
    intervals: dict[tuple[int, int], list[SignChange]] = {}
    for c in sign_changes(full, tol, skip, from_start=False):
        intervals.setdefault((c.start, c.stop), []).append(c)
    return [
        found
        for _, group in sorted(intervals.items())
        for found in refine_interval(deflation, fine, full, tol, skip, group, exact)
    ]


def find_instabilities(model: ChannelModel, sweep: RootSweep) -> tuple[Instability, ...]:
    """Every crossing of the imaginary axis in the sweep's range, refined.

    Parameters
    ----------
    model : ChannelModel
        The model the sweep was made from (same gain).
    sweep : RootSweep
        Its tracked roots.

    Returns
    -------
    tuple of Instability
        Sorted by dynamic pressure (Pa), then branch.
    """
    with blas.one_thread():
        deflation = deflate_structural(model.A0, model.A1)
        found = [
            f
            for group in resolved_crossings(
                deflation,
                sweep.dynamic_pressure,
                sweep.roots,
                sweep.zero_tolerance,
                sweep.structural,
            )
            for f in group
        ]
    return _one_per_pair(found, sweep.branch_labels)


def _one_per_pair(found: list[Found], labels: tuple[str, ...]) -> tuple[Instability, ...]:
    """Drop the negative-frequency member of each flutter pair (same bracket and
    direction); keep everything else."""
    keep = [True] * len(found)
    for i, fi in enumerate(found):
        if fi.crossing.kind != "flutter" or fi.crossing.root.imag >= 0.0:
            continue
        for j, fj in enumerate(found):
            if (
                keep[j]
                and j != i
                and fj.crossing.kind == "flutter"
                and fj.crossing.root.imag > 0.0
                and (fj.lower, fj.upper, fj.onset) == (fi.lower, fi.upper, fi.onset)
            ):
                keep[i] = False
                break
    out = [
        Instability(
            kind=f.crossing.kind,
            onset=f.onset,
            dynamic_pressure=f.crossing.dynamic_pressure,
            frequency_hz=abs(f.crossing.root.imag) / (2.0 * np.pi)
            if f.crossing.kind == "flutter"
            else 0.0,
            branch=mode_name(labels[f.branch]),
        )
        for f, k in zip(found, keep, strict=True)
        if k
    ]
    return tuple(sorted(out, key=lambda i: (i.dynamic_pressure, i.branch)))


__all__ = [
    "QBAR_RTOL",
    "SUB_POINTS",
    "Crossing",
    "Found",
    "Instability",
    "SignChange",
    "find_instabilities",
    "mode_name",
    "refine",
    "refine_interval",
    "resolved_crossings",
    "sign_changes",
]

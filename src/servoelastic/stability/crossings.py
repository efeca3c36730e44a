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
from scipy.optimize import brentq, linear_sum_assignment

from servoelastic.model.channel import ChannelModel
from servoelastic.stability import blas
from servoelastic.stability.real_crossings import pencil_roots, roots_in
from servoelastic.stability.sign_changes import SignChange, sign_changes
from servoelastic.stability.structural import Deflation, deflate_structural, zero_tolerance
from servoelastic.stability.sweep import RootSweep, mode_name
from servoelastic.vehicle import FloatArray

#: Refinement tolerance on the critical dynamic pressure, relative (the issue asks 1e-6).
QBAR_RTOL = 1e-10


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


@dataclass(frozen=True)
class Crossing:
    """A refined crossing: kind, dynamic pressure (Pa), the critical root (1/s)."""

    kind: Literal["divergence", "flutter"]
    dynamic_pressure: float
    root: complex


def refine(
    deflation: Deflation,
    q: FloatArray,
    roots: NDArray[np.complex128],
    zero_tolerance: FloatArray,
    change: SignChange,
) -> Crossing:
    """Refine one sign change by ``brentq`` on the continued root (see the module notes).

    Used for flutter, and as a fallback for a real-ended change with no exact divergence
    in its bracket (a real root that turned complex and back between the grid points).
    """
    a, b = change.start, change.stop
    qa, qb = float(q[a]), float(q[b])
    la, lb = complex(roots[a, change.branch]), complex(roots[b, change.branch])
    # brentq evaluates both ends again, and its root is one of its evaluations: each
    # dynamic pressure's eigenproblem is solved once (the same numbers, to the bit)
    solved: dict[float, complex] = {}

    def continued(qq: float) -> complex:
        if qq in solved:
            return solved[qq]
        t = (qq - qa) / (qb - qa)
        guess = la + t * (lb - la)
        values = np.linalg.eigvals(deflation.A0 + qq * deflation.A1)
        solved[qq] = complex(values[np.argmin(np.abs(values - guess))])
        return solved[qq]

    fa, fb = continued(qa).real, continued(qb).real
    if fa == 0.0:
        qc = qa
    elif fb == 0.0:
        qc = qb
    elif np.sign(fa) == np.sign(fb):
        # the branch left the neutral band at q_a without crossing strictly inside
        qc = qa
    else:
        qc = float(brentq(lambda x: continued(x).real, qa, qb, xtol=1e-300, rtol=QBAR_RTOL))
    root = continued(qc)
    tol = float(np.interp(qc, q, zero_tolerance))
    if abs(root.imag) <= tol:
        return Crossing("divergence", qc, complex(root.real, 0.0))
    return Crossing("flutter", qc, root)


def _secant_zero(la: float, lb: float, qa: float, qb: float) -> float:
    """Where the straight line through ``(qa, la)``, ``(qb, lb)`` is zero (Pa)."""
    span = lb - la
    return qa - la * (qb - qa) / span if span != 0.0 else 0.5 * (qa + qb)


def refine_interval(
    deflation: Deflation,
    q: FloatArray,
    roots: NDArray[np.complex128],
    zero_tolerance: FloatArray,
    skip: NDArray[np.bool_],
    changes: list[SignChange],
    exact: tuple[np.ndarray, np.ndarray],
) -> list[Found]:
    """Every crossing in one grid interval (all ``changes`` share its ``start, stop``).

    Divergence (branches real at both ends): every exact root of ``det(A0 + qbar A1) = 0``
    in the interval (:func:`.real_crossings.roots_in`, from ``exact`` =
    :func:`.real_crossings.pencil_roots` of the deflated pencil), each once, classified
    onset/recovery by the slope of its root through zero. Each is named after the
    sign-changing branch of the same direction whose secant zero is nearest (Hungarian
    assignment, so two divergences in one interval get two branches); a root with no such
    branch left (a real root out and back inside the interval) after the nearest real
    branch. A defective root (direction undefined) is kept only where it matches a sign
    change, with that change's direction. Flutter: :func:`refine` per branch.
    """
    a, b = changes[0].start, changes[0].stop
    qa, qb = float(q[a]), float(q[b])
    real = _real(roots[[a, b]], zero_tolerance[[a, b]])
    real_ended = real[0] & real[1] & ~skip
    divergent = [c for c in changes if real_ended[c.branch]]
    out = [
        Found(c.branch, qa, qb, c.onset, refine(deflation, q, roots, zero_tolerance, c))
        for c in changes
        if not real_ended[c.branch]
    ]
    scale = float(np.max(np.abs(roots[a]), initial=0.0))
    found = roots_in(*exact, qa, qb, scale) if divergent else []
    if not found:
        out += [
            Found(c.branch, qa, qb, c.onset, refine(deflation, q, roots, zero_tolerance, c))
            for c in divergent
        ]
        return out

    def estimate(j: int) -> float:
        return _secant_zero(float(roots[a, j].real), float(roots[b, j].real), qa, qb)

    width = qb - qa
    cost = np.array(
        [
            [
                abs(estimate(c.branch) - r.dynamic_pressure) / width
                + (0.0 if r.onset is None or r.onset == c.onset else 1e3)
                for c in divergent
            ]
            for r in found
        ]
    )
    rows, cols = linear_sum_assignment(cost)
    matched = dict(zip(rows.tolist(), cols.tolist(), strict=True))
    others = [int(k) for k in np.flatnonzero(real_ended)]
    for i, r in enumerate(found):
        crossing = Crossing("divergence", r.dynamic_pressure, 0j)
        if i in matched and cost[i, matched[i]] < 1e3:
            c = divergent[matched[i]]
            out.append(Found(c.branch, qa, qb, c.onset if r.onset is None else r.onset, crossing))
        elif r.onset is not None:
            j = int(others[np.argmin([abs(estimate(k) - r.dynamic_pressure) for k in others])])
            out.append(Found(j, qa, qb, r.onset, crossing))
    return out


#: Points of the local sweep that resolves an interval where roots turn between real and
#: complex (see :func:`resolved_crossings`).
SUB_POINTS = 33


@dataclass(frozen=True)
class Found:
    """A refined crossing of one branch, with the bracket it was found in (Pa)."""

    branch: int
    lower: float
    upper: float
    onset: bool
    crossing: Crossing


def _real(roots: np.ndarray, tol: np.ndarray) -> np.ndarray:
    return np.asarray(np.abs(roots.imag) <= tol[..., None])


def resolved_crossings(
    deflation: Deflation,
    q: FloatArray,
    roots: NDArray[np.complex128],
    zero_tolerance: FloatArray,
    skip: NDArray[np.bool_],
    onsets_only: bool = False,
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
    studies).
    """
    changes = sign_changes(roots, zero_tolerance, skip)
    intervals: dict[tuple[int, int], list[SignChange]] = {}
    for change in changes:
        intervals.setdefault((change.start, change.stop), []).append(change)
    real = _real(roots, zero_tolerance)
    exact = pencil_roots(deflation.A0, deflation.A1)
    reported: list[tuple[float, bool]] = []
    for (a, b), group in sorted(intervals.items()):
        mixed = bool(np.any((real[a] != real[b]) & ~skip))
        if mixed:
            found = _resolve(deflation, q, roots, skip, a, b, exact)
        else:
            kept = [c for c in group if c.onset or not onsets_only]
            if not kept:
                continue
            found = refine_interval(deflation, q, roots, zero_tolerance, skip, kept, exact)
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

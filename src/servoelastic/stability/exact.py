"""Every flutter and divergence crossing of ``A0 + qbar A1`` at once, without a sweep.

Divergence: a real root passes through zero exactly where ``det(A0 + qbar A1) = 0``, the
real finite generalised eigenvalues of ``(A0, -A1)``
(:func:`servoelastic.stability.real_crossings.pencil_roots`).

Flutter: a pair ``+-j omega`` sits on the imaginary axis exactly where two roots sum to
zero, ``lambda_i + lambda_j = 0``. The roots of the bialternate sum ``2A (.) I`` (size
``n(n-1)/2``) are every ``lambda_i + lambda_j`` with ``i < j`` (Govaerts, *Numerical Methods
for Bifurcations of Dynamical Equilibria*, SIAM 2000, sec. 2.7; Guckenheimer, Myers and
Sturmfels, "Computing Hopf bifurcations I", SIAM J. Numer. Anal. 34, 1997, 1-21), and
``2A (.) I`` is linear in the matrix, so for ``A = A0 + qbar A1``

    2A (.) I = (2A0 (.) I) + qbar (2A1 (.) I),

a pencil whose real finite generalised eigenvalues are every ``qbar`` at which some pair of
roots sums to zero: candidates. Besides a pair on the axis, a real pair ``+-sigma`` and a
double root at the origin also sum to zero; each candidate is therefore checked on the
eigenvalues of ``A(qbar)`` (a pair with ``|Re| <= ZERO_RTOL rho`` and ``|Im|`` above the same
band), polished by Newton's method on ``Re lambda(qbar)`` with the first-order slope
``d lambda/d qbar = (w^H A1 v) / (w^H v)``, and classified by the sign of that slope (onset
when the pair moves into the right half plane as ``qbar`` rises). See ``docs/theory.md``,
the two divergences and the loop.

The pencil is dense of size ``n(n-1)/2``: its QZ costs O(n^6), against O(nq n^3) for a sweep
of ``nq`` points, so it is the cheaper way only up to :data:`EXACT_MAX_STATES` states
(measured by ``python benchmarks/bench_exact.py``). Structural zero roots must be deflated
first (:func:`servoelastic.stability.structural.deflate_structural`): a root that is zero
for every ``qbar`` makes ``det(A0 + qbar A1)`` vanish identically.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from servoelastic.stability import bialternate
from servoelastic.stability.bialternate import bialternate_sum
from servoelastic.stability.eigen import eig_lr
from servoelastic.stability.real_crossings import pencil_roots
from servoelastic.stability.structural import ZERO_RTOL, Deflation
from servoelastic.vehicle import FloatArray

#: Largest deflated state count for which the exact pencils beat a 500-point sweep's bare
#: eigenvalues (``benchmarks/bench_exact.py``, one run on the shared 2-core machine: 0.41
#: of the sweep at 17 states, 0.71 at 21, 1.36 at 25; the cost grows as n^5).
EXACT_MAX_STATES = 20

#: Relative imaginary part below which a generalised eigenvalue counts as real.
REAL_RTOL = 1e-7

#: Newton steps polishing a flutter candidate (each one eigenproblem of size n), at most.
NEWTON_STEPS = 3

#: Newton's method stops after a step below this fraction of the dynamic pressure: it
#: converges quadratically, so the error left is of the order of the step squared. With
#: every step taken, the bundled run's candidates move by 3.6e-13 to 4.0e-10 of the
#: dynamic pressure at the first step and by at most 8.9e-13 after it, which is rounding
#: (``python benchmarks/bench_eig_counts.py --newton``).
STEP_RTOL = 1e-10


@dataclass(frozen=True)
class ExactCrossing:
    """A dynamic pressure at which a root (or pair) of ``A0 + qbar A1`` is on the axis.

    Attributes
    ----------
    kind : {"flutter", "divergence"}
    dynamic_pressure : float
        Pa.
    frequency : float
        rad/s, of the root on the axis (0 for divergence).
    onset : bool or None
        True when the root moves into the right half plane as ``qbar`` rises, False for the
        reverse, None where the first-order slope is undefined (a defective root).
    """

    kind: Literal["flutter", "divergence"]
    dynamic_pressure: float
    frequency: float
    onset: bool | None


def divergence_crossings(
    A0: FloatArray, A1: FloatArray, q_min: float, q_max: float
) -> list[ExactCrossing]:
    """Every real root through zero for ``q_min <= qbar <= q_max`` (Pa), ascending.

    ``A0``, ``A1`` must be deflated of their structural zeros.
    """
    mu, slope = pencil_roots(A0, A1, within=(q_min, q_max))
    out = [
        ExactCrossing("divergence", float(m), 0.0, None if np.isnan(s) else bool(s > 0.0))
        for m, s in zip(mu, slope, strict=True)
    ]
    return sorted(out, key=lambda c: c.dynamic_pressure)


def flutter_crossings(
    A0: FloatArray, A1: FloatArray, q_min: float, q_max: float, *, reduced: bool = False
) -> list[ExactCrossing]:
    """Every pair on the imaginary axis for ``q_min <= qbar <= q_max`` (Pa), ascending.

    ``A0``, ``A1`` must be deflated of their structural zeros. Pairs at the origin and real
    pairs ``+-sigma`` (also roots of the bialternate pencil) are not flutter and are left out.
    ``reduced``: the candidates from the bialternate pencil without its structurally
    infinite eigenvalues, by one standard eigenproblem about a shift
    (:func:`servoelastic.stability.bialternate.shifted_candidates`, at :data:`SHIFTS`) or
    the QZ of :func:`servoelastic.stability.bialternate.reduced_pencil`; the same
    crossings, polished from candidates that differ at rounding.
    """
    out: list[ExactCrossing] = []
    for q0 in flutter_candidates(A0, A1, q_min, q_max, reduced=reduced):
        out.extend(_axis_pairs(A0, A1, float(q0)))
    out = [c for c in out if q_min <= c.dynamic_pressure <= q_max]
    return _unique(sorted(out, key=lambda c: c.dynamic_pressure))


#: A flutter candidate's crossing lies within this fraction of the range of the candidate
#: (the candidates are rounded at ~1e-9 relative; Newton's method moves them that much).
CANDIDATE_RTOL = 1e-6

#: Where in the range (fractions from ``q_min``) the reduced candidates are computed about
#: (:func:`~servoelastic.stability.bialternate.shifted_candidates`), the second where an
#: eigenvalue lies at the first; the reduced pencil's QZ where both are declined.
SHIFTS = (0.5, 0.3)


def flutter_candidates(
    A0: FloatArray, A1: FloatArray, q_min: float, q_max: float, *, reduced: bool = False
) -> FloatArray:
    """The bialternate pencil's real candidates (Pa) within :data:`CANDIDATE_RTOL` of the
    range ``q_min .. q_max``, ascending, distinct (:func:`flutter_crossings`)."""
    if A0.shape[0] < 2:
        return np.zeros(0)
    candidates = None
    span = max(abs(q_max - q_min), 1.0)
    for at in SHIFTS if reduced else ():
        candidates = bialternate.shifted_candidates(A0, A1, q_min + at * (q_max - q_min), span)
        if candidates is not None:
            break
    if candidates is None:
        candidates = bialternate.candidates(A0, A1, reduced=reduced)
    finite = np.isfinite(candidates)
    real = finite & (
        np.abs(candidates.imag) <= REAL_RTOL * np.maximum(np.abs(candidates.real), 1.0)
    )
    margin = CANDIDATE_RTOL * span
    mu = np.unique(candidates.real[real & (candidates.real >= q_min - margin)])
    return np.asarray(mu[mu <= q_max + margin])


def _axis_pairs(A0: FloatArray, A1: FloatArray, q0: float) -> list[ExactCrossing]:
    """The pairs of ``A0 + q0 A1`` on the axis at a candidate ``q0``, each polished."""
    values = np.linalg.eigvals(A0 + q0 * A1)
    rho = float(np.max(np.abs(values)))
    # a candidate is rounded at ~eps * cond; the pair's real part then is ~ slope * error:
    # accept loosely here, Newton makes it exact below
    band = max(1e-5 * rho, np.finfo(float).tiny)
    upper = values[(values.imag > ZERO_RTOL * rho) & (np.abs(values.real) <= band)]
    out = []
    for root in upper:
        q, lam, slope = _newton(A0, A1, q0, complex(root))
        if q is None or abs(lam.real) > ZERO_RTOL * rho or lam.imag <= ZERO_RTOL * rho:
            continue
        onset = None if slope is None else bool(slope.real > 0.0)
        out.append(ExactCrossing("flutter", q, float(lam.imag), onset))
    return out


def _newton(
    A0: FloatArray, A1: FloatArray, q: float, root: complex
) -> tuple[float | None, complex, complex | None]:
    """``Re lambda(qbar) = 0`` by Newton's method from ``(q, root)``: the crossing (Pa), the
    root there (1/s) and its slope ``d lambda/d qbar`` (None where defective)."""
    # eig_lr: scipy.linalg.eig(..., left=True, right=True) to the bit, a third of its cost
    lam, slope = root, None
    for _ in range(NEWTON_STEPS + 1):
        eigen = eig_lr(A0 + q * A1)
        values = eigen.values
        k = int(np.argmin(np.abs(values - lam)))
        lam = complex(values[k])
        w, v = eigen.left(k), eigen.right(k)
        overlap = complex(np.vdot(w, v))
        if abs(overlap) <= 1e-8 * np.linalg.norm(w) * np.linalg.norm(v):
            return q, lam, None
        slope = complex(np.vdot(w, A1 @ v)) / overlap
        if slope.real == 0.0:
            return None, lam, None
        step = lam.real / slope.real
        q -= step
        if abs(step) <= STEP_RTOL * max(abs(q), 1.0):
            break
    # dgeev's eigenvalues are the same with any eigenvectors asked for (the Schur form is
    # computed whenever one side is): the right ones only
    values = eig_lr(A0 + q * A1, left=False).values
    k = int(np.argmin(np.abs(values - lam)))
    return float(q), complex(values[k]), slope


def _unique(crossings: list[ExactCrossing]) -> list[ExactCrossing]:
    """Drop repeats of one crossing (a pair found from two close candidates)."""
    out: list[ExactCrossing] = []
    for c in crossings:
        if (
            out
            and abs(c.dynamic_pressure - out[-1].dynamic_pressure)
            <= 1e-9 * max(abs(c.dynamic_pressure), 1.0)
            and abs(c.frequency - out[-1].frequency) <= 1e-6 * max(c.frequency, 1e-12)
        ):
            continue
        out.append(c)
    return out


def exact_crossings(
    deflation: Deflation, q_min: float, q_max: float, *, reduced: bool = False
) -> tuple[list[ExactCrossing], list[ExactCrossing]]:
    """Every flutter and every divergence crossing of a deflated pencil on
    ``[q_min, q_max]`` (Pa), each list ascending in dynamic pressure (``reduced``: see
    :func:`flutter_crossings`)."""
    return (
        flutter_crossings(deflation.A0, deflation.A1, q_min, q_max, reduced=reduced),
        divergence_crossings(deflation.A0, deflation.A1, q_min, q_max),
    )


#: Relative (to the range) distance of the side points that classify a crossing whose
#: first-order slope is undefined, and the tolerance that puts a crossing at ``q_min``.
SIDE_RTOL = 1e-6
EDGE_RTOL = 1e-9


def lowest_onsets(
    deflation: Deflation, q_min: float, q_max: float, *, reduced: bool = False
) -> tuple[ExactCrossing | None, ExactCrossing | None]:
    """The lowest flutter onset and the lowest divergence onset on ``[q_min, q_max]`` (Pa).

    As a sweep starting at ``q_min`` sees them: a crossing within ``EDGE_RTOL`` of the
    range of ``q_min`` (either side) counts, at ``q_min`` (a root on the axis at the first
    grid point that then moves right, e.g. the rigid double zero root at ``qbar = 0`` splitting into
    ``+-sigma``); a crossing whose first-order slope is undefined (a defective root) is an
    onset when more roots of its kind are in the right half plane just after it than just
    before (``SIDE_RTOL`` of the range either side). ``reduced``: see
    :func:`flutter_crossings` (a study's samples use it).
    """
    span = max(abs(q_max - q_min), 1.0)
    low = q_min - EDGE_RTOL * span
    divergence = divergence_crossings(deflation.A0, deflation.A1, low, q_max)
    onsets = (_classified(deflation, c, q_min, span) for c in divergence)
    return _lowest_flutter(deflation, low, q_max, q_min, reduced), next(
        (c for c in onsets if c.onset), None
    )


def _lowest_flutter(
    deflation: Deflation, low: float, q_max: float, q_min: float, reduced: bool
) -> ExactCrossing | None:
    """``lowest_onsets``'s flutter onset: the first onset of :func:`flutter_crossings` on
    ``low .. q_max`` (Pa), the candidates polished in ascending order only until the lowest
    onset found lies below the next one's reach. A candidate's crossing lies within
    :data:`CANDIDATE_RTOL` of the range of it (Newton's method moves it by its rounding),
    so no later candidate gives a lower crossing: the same onset as polishing them all
    (``tests/unit/test_stability_exact_lowest.py``). That is checked on every candidate
    polished; where one's crossing lies farther, every candidate is polished, as
    :func:`flutter_crossings` does."""
    A0, A1 = deflation.A0, deflation.A1
    span = max(abs(q_max - q_min), 1.0)
    margin = CANDIDATE_RTOL * max(abs(q_max - low), 1.0)
    mu = flutter_candidates(A0, A1, low, q_max, reduced=reduced)
    found: list[ExactCrossing] = []
    classified: dict[ExactCrossing, ExactCrossing] = {}  # each crossing classified once
    for i, q0 in enumerate(mu):
        pairs = _axis_pairs(A0, A1, float(q0))
        found += pairs
        if any(abs(c.dynamic_pressure - q0) > margin for c in pairs):
            for q1 in mu[i + 1 :]:  # a crossing away from its candidate: all of them
                found += _axis_pairs(A0, A1, float(q1))
            break
        reach = mu[i + 1] - margin if i + 1 < mu.size else np.inf
        first = _first_onset(deflation, found, (low, q_max, q_min, span), classified)
        if first is not None and first.dynamic_pressure <= reach:
            return first
    return _first_onset(deflation, found, (low, q_max, q_min, span), classified)


def _first_onset(
    deflation: Deflation,
    found: list[ExactCrossing],
    bounds: tuple[float, float, float, float],
    classified: dict[ExactCrossing, ExactCrossing],
) -> ExactCrossing | None:
    """The first onset of ``found`` on ``low .. q_max`` (Pa; ``bounds``: ``low, q_max,
    q_min, span``), as ``lowest_onsets`` reads :func:`flutter_crossings`: ascending,
    repeats dropped, each classified (once: ``classified`` keeps them; a crossing whose
    slope is undefined is classified by two eigenproblems)."""
    low, q_max, q_min, span = bounds
    inside = [c for c in found if low <= c.dynamic_pressure <= q_max]
    for c in _unique(sorted(inside, key=lambda c: c.dynamic_pressure)):
        if c not in classified:
            classified[c] = _classified(deflation, c, q_min, span)
        if classified[c].onset:
            return classified[c]
    return None


def crossings_after_start(deflation: Deflation, q_min: float, q_max: float) -> list[ExactCrossing]:
    """Every crossing on ``(q_min, q_max]`` (Pa) that a sweep from ``q_min`` reports, each
    classified onset or recovery, ascending: a crossing at ``q_min`` itself (within
    ``EDGE_RTOL`` of the range: a root on the axis at the sweep's first point) and a touch
    of the axis that is neither (the roots of its kind in the right half plane the same
    on both sides) are left out, as a sweep's sign changes leave them out."""
    span = max(abs(q_max - q_min), 1.0)
    flutter, divergence = exact_crossings(deflation, q_min, q_max)
    out = [
        _classified(deflation, c, q_min, span)
        for c in (*flutter, *divergence)
        if c.dynamic_pressure > q_min + EDGE_RTOL * span
    ]
    return sorted((c for c in out if c.onset is not None), key=lambda c: c.dynamic_pressure)


def _classified(deflation: Deflation, c: ExactCrossing, q_min: float, span: float) -> ExactCrossing:
    # rounding puts a crossing at q_min a few ulps of the pencil's scale either side
    edge = c.dynamic_pressure <= q_min + EDGE_RTOL * span
    q = q_min if edge else c.dynamic_pressure
    onset = c.onset
    if onset is None:
        delta = SIDE_RTOL * span
        before = _unstable(deflation, max(q - delta, q_min - delta), c.kind)
        after = _unstable(deflation, q + delta, c.kind)
        onset = None if before == after else after > before
    return ExactCrossing(c.kind, q, c.frequency, onset)


def _unstable(deflation: Deflation, q: float, kind: str) -> int:
    """Roots of ``kind`` (real for divergence, complex for flutter) in the right half plane."""
    values = np.linalg.eigvals(deflation.A0 + q * deflation.A1)
    band = ZERO_RTOL * max(float(np.max(np.abs(values))), np.finfo(float).tiny)
    real = np.abs(values.imag) <= band
    right = values.real > band
    return int(np.count_nonzero(right & (real if kind == "divergence" else ~real)))


__all__ = [
    "CANDIDATE_RTOL",
    "EXACT_MAX_STATES",
    "ExactCrossing",
    "bialternate_sum",
    "crossings_after_start",
    "divergence_crossings",
    "exact_crossings",
    "flutter_candidates",
    "flutter_crossings",
    "lowest_onsets",
]

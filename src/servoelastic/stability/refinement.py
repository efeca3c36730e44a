"""Refinement of the sign changes of a tracked sweep (:mod:`.crossings`): one bracket
by ``brentq`` on the continued root (flutter), one grid interval's exact divergences
from the real generalised eigenvalues, and a cache of refined brackets shared by the
prefixes of one grid (:class:`RefineCache`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq, linear_sum_assignment

from servoelastic.stability.real_crossings import roots_in
from servoelastic.stability.sign_changes import SignChange
from servoelastic.stability.structural import Deflation
from servoelastic.vehicle import FloatArray

#: Refinement tolerance on the critical dynamic pressure, relative (the issue asks 1e-6).
QBAR_RTOL = 1e-10


@dataclass(frozen=True)
class Crossing:
    """A refined crossing: kind, dynamic pressure (Pa), the critical root (1/s)."""

    kind: Literal["divergence", "flutter"]
    dynamic_pressure: float
    root: complex


@dataclass(frozen=True)
class Found:
    """A refined crossing of one branch, with the bracket it was found in (Pa)."""

    branch: int
    lower: float
    upper: float
    onset: bool
    crossing: Crossing


@dataclass
class RefineCache:
    """The refined brackets of one deflated pencil on one grid, shared by its prefixes.

    :func:`.prefix_onsets.prefix_onsets` refines a growing prefix of the grid again after
    each block it solves. A bracket's crossing depends only on the pencil, the bracket's
    grid points, the branch's roots at its ends and the neutral band between them, which a
    prefix shares with every longer prefix (the tracked roots of a prefix are the prefix
    of the roots; the band is per point): keyed by the bracket's indices and end roots, each
    is refined once, and the pencil's real generalised eigenvalues are solved once. Valid
    for one pencil and one grid only (and that grid's prefixes).

    Attributes
    ----------
    refined : dict
        ``(start, stop, branch, root at start, root at stop)`` -> the refined
        :class:`Crossing` (:func:`refine`).
    resolved : dict
        ``(start, stop, roots at start, skipped branches)`` (bytes) -> the crossings of a
        locally swept interval (:func:`.crossings.resolved_crossings`).
    exact : tuple of ndarray or None
        :func:`.real_crossings.pencil_roots` of the pencil, once solved.
    """

    refined: dict[tuple[int, int, int, complex, complex], Crossing] = field(default_factory=dict)
    resolved: dict[tuple[int, int, bytes, bytes], list[Found]] = field(default_factory=dict)
    exact: tuple[np.ndarray, np.ndarray] | None = None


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
    cache: RefineCache | None = None,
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
    change, with that change's direction. Flutter: :func:`refine` per branch (each
    bracket once per ``cache``, when given).
    """
    a, b = changes[0].start, changes[0].stop

    def refined(c: SignChange) -> Crossing:
        if cache is None:
            return refine(deflation, q, roots, zero_tolerance, c)
        key = (c.start, c.stop, c.branch, complex(roots[a, c.branch]), complex(roots[b, c.branch]))
        if key not in cache.refined:
            cache.refined[key] = refine(deflation, q, roots, zero_tolerance, c)
        return cache.refined[key]

    qa, qb = float(q[a]), float(q[b])
    real = _real(roots[[a, b]], zero_tolerance[[a, b]])
    real_ended = real[0] & real[1] & ~skip
    divergent = [c for c in changes if real_ended[c.branch]]
    out = [
        Found(c.branch, qa, qb, c.onset, refined(c)) for c in changes if not real_ended[c.branch]
    ]
    scale = float(np.max(np.abs(roots[a]), initial=0.0))
    found = roots_in(*exact, qa, qb, scale) if divergent else []
    if not found:
        out += [Found(c.branch, qa, qb, c.onset, refined(c)) for c in divergent]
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


def _real(roots: np.ndarray, tol: np.ndarray) -> np.ndarray:
    return np.asarray(np.abs(roots.imag) <= tol[..., None])


__all__ = ["QBAR_RTOL", "Crossing", "Found", "RefineCache", "refine", "refine_interval"]

"""Quadrature of ``l(s)`` against products of mode shapes (the paper's Table 1 integrals).

The generalised aerodynamic forces are ``int l(s) T_e(s) G_k(s) ds + sum_j c_j T_e(s_j)
G_k(s_j)`` with test functions ``T`` (1, arm, mode shapes) and incidence functions ``G``
(1, arm/u, slopes, shapes/u). The shapes are Hermite cubics on each finite element, so the
integrand is a polynomial only between consecutive breakpoints of ``l`` *and* finite-element
nodes: we split every segment of ``l`` at the nodes. On a sub-interval the worst product is
``l * phi_i * phi_j`` (degree 1 + 3 + 3 = 7); Gauss-Legendre with 5 points is exact to
degree 9, leaving margin for torsion shapes (linear) and for a caller's cubic weights.
"""

from __future__ import annotations

import numpy as np

from servoelastic.aero.gauss import gauss_legendre
from servoelastic.aero.result import PiecewiseLinear
from servoelastic.vehicle import FloatArray

#: Gauss points per sub-interval (exact for polynomial integrands of degree <= 9).
GAUSS_ORDER = 5


def quadrature_rule(
    distribution: PiecewiseLinear, nodes: FloatArray, order: int = GAUSS_ORDER
) -> tuple[FloatArray, FloatArray]:
    """Stations and weights ``(s_q, w_q)`` with ``int l f ds ~= sum w_q f(s_q)``.

    Parameters
    ----------
    distribution : PiecewiseLinear
        ``l(s)``, m^2/(m rad).
    nodes : ndarray
        Finite-element nodes (m) where the mode shapes' polynomial pieces change.
    order : int
        Gauss-Legendre points per sub-interval.

    Returns
    -------
    stations : ndarray
        Quadrature stations, m.
    weights : ndarray
        ``l(s_q)`` times the Gauss weight times the sub-interval half length, m^2/rad.
    """
    x, wg = gauss_legendre(order)
    nodes = np.asarray(nodes, dtype=float)
    # the sub-intervals of every segment first, then every Gauss point at once (a Python
    # step per sub-interval was most of a channel model's cost); the arithmetic is the
    # same, point by point
    lows: list[FloatArray] = []
    highs: list[FloatArray] = []
    segment: list[np.ndarray] = []
    for index, (a, b) in enumerate(zip(distribution.start, distribution.end, strict=True)):
        if not b > a:
            continue
        inner = nodes[(nodes > a) & (nodes < b)]
        cuts = np.concatenate([[a], inner, [b]])
        lows.append(cuts[:-1])
        highs.append(cuts[1:])
        segment.append(np.full(cuts.size - 1, index))
    if not lows:
        return np.zeros(0), np.zeros(0)
    lo, hi = np.concatenate(lows)[:, None], np.concatenate(highs)[:, None]
    k = np.concatenate(segment)
    a, b = distribution.start[k][:, None], distribution.end[k][:, None]
    va, vb = distribution.value_start[k][:, None], distribution.value_end[k][:, None]
    s = 0.5 * (hi - lo) * x + 0.5 * (hi + lo)
    value = va + (vb - va) * (s - a) / (b - a)
    return s.ravel(), (0.5 * (hi - lo) * wg * value).ravel()


def generalised_matrix(
    test: FloatArray,
    incidence: FloatArray,
    weights: FloatArray,
) -> FloatArray:
    """``sum_q w_q T_e(s_q) G_k(s_q)``: test (n_e, n_q), incidence (n_k, n_q) -> (n_e, n_k)."""
    return (test * weights) @ incidence.T


__all__ = ["GAUSS_ORDER", "generalised_matrix", "quadrature_rule"]

"""Gauss-Legendre rules on [-1, 1], computed once per order.

``numpy.polynomial.legendre.leggauss`` solves an eigenproblem on every call (about
0.25 ms); the panel and the distributed-lift integrals ask for the same few orders
hundreds of times per aerodynamic model, so the rules are kept (read-only).
"""

from __future__ import annotations

from functools import cache

import numpy as np

from servoelastic.vehicle import FloatArray


@cache
def gauss_legendre(order: int) -> tuple[FloatArray, FloatArray]:
    """Nodes and weights of the ``order``-point Gauss-Legendre rule on [-1, 1] (read-only
    arrays, shared by every caller)."""
    nodes, weights = np.polynomial.legendre.leggauss(order)
    nodes.flags.writeable = False
    weights.flags.writeable = False
    return nodes, weights


__all__ = ["gauss_legendre"]

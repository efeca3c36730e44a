"""``L(s)`` of a loop in 80-bit extended precision: the reference of the LU evaluator
(``tests/unit/test_margins_phase_zeros.py``; ``benchmarks/bench_study.py --phase-zeros``
prints both evaluators' errors against it)."""

from __future__ import annotations

from typing import Any

import numpy as np


def extended_precision_L(loop: Any, s: complex) -> complex:
    """``L(s) = -gain C (sI - A)^-1 B`` of ``loop`` (an ``OpenLoop``) by Gaussian
    elimination with partial pivoting in ``numpy.clongdouble`` (64-bit mantissa on x86:
    rounding 5e-20), unbalanced."""
    n = loop.n_states
    M = s * np.eye(n, dtype=np.clongdouble) - loop.A.astype(np.clongdouble)
    x = loop.B.astype(np.clongdouble)
    for k in range(n):
        p = k + int(np.argmax(np.abs(M[k:, k])))
        M[[k, p]], x[[k, p]] = M[[p, k]], x[[p, k]]
        f = M[k + 1 :, k] / M[k, k]
        M[k + 1 :, k:] -= f[:, None] * M[k, k:]
        x[k + 1 :] -= f * x[k]
    for k in range(n - 1, -1, -1):
        x[k] = (x[k] - M[k, k + 1 :] @ x[k + 1 :]) / M[k, k]
    return complex(-np.longdouble(loop.gain) * (loop.C.astype(np.clongdouble) @ x))

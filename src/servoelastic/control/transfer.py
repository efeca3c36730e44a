"""SISO transfer functions as state-space blocks, and blocks joined in series.

A block ``x' = A x + B u``, ``y = C x + D u`` is realised in controllable canonical form
from ``num(s)/den(s)`` (coefficients highest power first). Each block of the loop
(actuator, sensor, each compensator) is realised on its own and joined in series, so a
pole of one block cancelled by a zero of the next stays in the model as an uncontrollable
or unobservable root (docs/theory.md, "Structural zero roots").
:func:`cancel_common_roots` removes such
pairs from one transfer function when the cancelled form is wanted.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from servoelastic.vehicle import FloatArray, TransferFunction


@dataclass(frozen=True)
class StateSpaceBlock:
    """A SISO block ``x' = A x + B u``, ``y = C x + D u``.

    Attributes
    ----------
    A : ndarray, shape (n, n)
    B : ndarray, shape (n, 1)
    C : ndarray, shape (1, n)
    D : float
        Direct feedthrough (zero for a strictly proper block).
    """

    A: FloatArray
    B: FloatArray
    C: FloatArray
    D: float

    @property
    def order(self) -> int:
        """Number of states."""
        return int(self.A.shape[0])

    @property
    def strictly_proper(self) -> bool:
        """True when there is no direct feedthrough."""
        return self.D == 0.0

    def frequency_response(self, s: complex | FloatArray) -> complex | np.ndarray:
        """``C (sI - A)^-1 B + D`` at complex frequencies ``s`` (rad/s)."""
        s_arr = np.atleast_1d(np.asarray(s, dtype=complex))
        n = self.order
        out = np.empty(s_arr.shape, dtype=complex)
        for k, sk in enumerate(s_arr):
            if n == 0:
                out[k] = self.D
            else:
                x = np.linalg.solve(sk * np.eye(n) - self.A, self.B[:, 0])
                out[k] = (self.C[0] @ x) + self.D
        return out if np.ndim(s) else complex(out[0])


def _trimmed(coefficients: tuple[float, ...] | list[float], what: str) -> FloatArray:
    c = np.asarray(coefficients, dtype=float)
    if c.ndim != 1 or c.size == 0:
        raise ValueError(f"{what}: the coefficient list is empty")
    if not np.all(np.isfinite(c)):
        raise ValueError(f"{what} = {list(c)!r}: coefficients must be finite")
    nonzero = np.flatnonzero(c)
    if nonzero.size == 0:
        raise ValueError(f"{what} = {list(c)!r}: the polynomial is zero")
    return c[nonzero[0] :]


def validate_transfer_function(tf: TransferFunction) -> tuple[FloatArray, FloatArray]:
    """Check ``tf`` and return (numerator, denominator) with leading zeros removed.

    Raises
    ------
    ValueError
        Empty or non-finite coefficients, a zero leading denominator coefficient, a zero
        numerator, or an improper transfer function (numerator degree above denominator).
    """
    if len(tf.denominator) > 0 and tf.denominator[0] == 0.0:
        raise ValueError(
            f"denominator = {list(tf.denominator)!r}: the leading coefficient must not be zero"
        )
    num = _trimmed(tf.numerator, "numerator")
    den = _trimmed(tf.denominator, "denominator")
    if num.size > den.size:
        raise ValueError(
            f"numerator = {list(tf.numerator)!r}, denominator = {list(tf.denominator)!r}: "
            "improper transfer function (numerator degree above denominator degree)"
        )
    return num, den


def realise(tf: TransferFunction) -> StateSpaceBlock:
    """Controllable canonical realisation of a proper SISO transfer function.

    States are ``x_1 = v, x_2 = v', ..., x_n = v^(n-1)`` of the auxiliary signal
    ``v = u / den(s)``, so state 1 is the lowest derivative. Minimal whenever numerator and
    denominator have no common root (see :func:`cancel_common_roots`).

    Parameters
    ----------
    tf : TransferFunction
        ``num(s)/den(s)``, coefficients highest power first, ``deg num <= deg den``.
    """
    num, den = validate_transfer_function(tf)
    num = num / den[0]
    den = den / den[0]
    n = den.size - 1
    # pad the numerator to n + 1 coefficients: num(s) = d s^n + (lower terms)
    padded = np.concatenate([np.zeros(n + 1 - num.size), num])
    d = float(padded[0])
    # strictly proper remainder: num - d*den, coefficients of s^(n-1) .. s^0
    remainder = (padded - d * den)[1:]
    A = np.zeros((n, n))
    if n > 0:
        A[:-1, 1:] = np.eye(n - 1)
        A[-1, :] = -den[1:][::-1]
    B = np.zeros((n, 1))
    if n > 0:
        B[-1, 0] = 1.0
    C = remainder[::-1].reshape(1, n) if n > 0 else np.zeros((1, 0))
    if n > 1:
        # Frequency scaling (the diagonal similarity LAPACK's balancing applies before an
        # eigenvalue problem, here in closed form): state k is v^(k-1) / w0^(k-n), w0 the
        # geometric mean of the root sizes rounded to a power of 2 (an exact scaling, so a
        # low-order block's numbers are unchanged to the last bit in every product). The
        # companion form's last row holds w0^n-sized coefficients; scaled, each entry is
        # w0 times a binomial-sized number, and a 30th-order lag no longer overflows the
        # frequency response at high frequency.
        size = abs(float(den[-1])) if den[-1] != 0.0 else 1.0
        w0 = 2.0 ** round(np.log2(size) / n) if np.isfinite(np.log2(size)) else 1.0
        t = w0 ** (np.arange(1, n + 1) - n)
        A = A * t[None, :] / t[:, None]
        B = B / t[:, None]
        C = C * t[None, :]
    return StateSpaceBlock(A=A, B=B, C=C.astype(float), D=d)


def series(*blocks: StateSpaceBlock) -> StateSpaceBlock:
    """Blocks in series, first block first: ``y = G_k(s) ... G_1(s) u``.

    The state vector stacks the blocks' states in the given order.
    """
    if not blocks:
        raise ValueError("series needs at least one block")
    A, B, C, D = blocks[0].A, blocks[0].B, blocks[0].C, blocks[0].D
    for nxt in blocks[1:]:
        n1, n2 = A.shape[0], nxt.order
        A_new = np.zeros((n1 + n2, n1 + n2))
        A_new[:n1, :n1] = A
        A_new[n1:, :n1] = nxt.B @ C
        A_new[n1:, n1:] = nxt.A
        B = np.vstack([B, nxt.B * D])
        C = np.hstack([nxt.D * C, nxt.C])
        D = nxt.D * D
        A = A_new
    return StateSpaceBlock(A=A, B=B, C=C, D=float(D))


def multiply(*tfs: TransferFunction) -> TransferFunction:
    """The product transfer function (polynomial products, no cancellation)."""
    num = np.array([1.0])
    den = np.array([1.0])
    for tf in tfs:
        n, d = validate_transfer_function(tf)
        num = np.polymul(num, n)
        den = np.polymul(den, d)
    return TransferFunction(tuple(float(c) for c in num), tuple(float(c) for c in den))


def cancel_common_roots(tf: TransferFunction, tolerance: float = 1e-9) -> TransferFunction:
    """Remove numerator/denominator root pairs closer than ``tolerance`` (relative).

    Roots at exactly zero (trailing zero coefficients in both) are removed exactly.
    """
    num, den = validate_transfer_function(tf)
    # exact roots at the origin first: they are the common case (integrator and washout)
    while num.size > 1 and den.size > 1 and num[-1] == 0.0 and den[-1] == 0.0:
        num, den = num[:-1], den[:-1]
    zeros = list(np.roots(num)) if num.size > 1 else []
    poles = list(np.roots(den)) if den.size > 1 else []
    kept_zeros = []
    for z in zeros:
        match = [k for k, p in enumerate(poles) if abs(p - z) <= tolerance * max(1.0, abs(z))]
        if match:
            poles.pop(match[0])
        else:
            kept_zeros.append(z)
    new_num = num[0] * np.real(np.poly(kept_zeros)) if kept_zeros else np.array([num[0]])
    new_den = den[0] * np.real(np.poly(poles)) if poles else np.array([den[0]])
    return TransferFunction(tuple(float(c) for c in new_num), tuple(float(c) for c in new_den))


def dc_gain(tf: TransferFunction) -> float:
    """``num(0)/den(0)`` (``inf`` for a pole at the origin, 0 for a zero there)."""
    num, den = validate_transfer_function(tf)
    if den[-1] == 0.0:
        return float("inf") if num[-1] != 0.0 else float("nan")
    return float(num[-1] / den[-1])


__all__ = [
    "StateSpaceBlock",
    "cancel_common_roots",
    "dc_gain",
    "multiply",
    "realise",
    "series",
    "validate_transfer_function",
]

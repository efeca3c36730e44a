"""Phase crossovers of a loop found as zeros of its odd part, without a frequency grid.

A phase crossover is where ``L(j omega)`` crosses the negative real axis: ``Im L(j w)``
changes sign with ``Re L < 0`` (:mod:`~servoelastic.margins.crossovers`). For a real loop
``L(-j w) = conj L(j w)``, so ``Im L(j w) = (L(j w) - L(-j w)) / 2j``: every crossover
frequency is an imaginary-axis zero of the odd part ``H(s) = L(s) - L(-s)``. With
``L(s) = -gain C (sI - A)^-1 B`` and ``(sI - A)^-1 + (sI + A)^-1 = 2s (s^2 I - A^2)^-1``
(the two factors commute)::

    H(s) = -2 gain s C (s^2 I - A^2)^-1 B = -2 gain s G(s^2),

so the zeros of ``H`` off the origin are the pairs ``+-sqrt(p)`` of the zeros ``p`` of
``G(p) = C (pI - A^2)^-1 B``, an ``n``-state system: the finite generalised eigenvalues
of its Rosenbrock pencil (``n + 1`` rows), and a crossover at ``w`` is a zero
``p = -w^2`` on the negative real axis. One QZ instead of the adaptive grid of
:func:`~servoelastic.margins.frequency_response.frequency_response` (hundreds of
frequencies and its Schur form's substitutions), and of half the rows of the odd part's
own ``2n``-state pencil (``diag(A, -A)``, ``[B; B]``, ``[C, C]``; its QZ costs about three
times as much on the bundled pitch loop, ``python benchmarks/bench_study.py
--phase-zeros``).
The loop is balanced first (the same powers of two as
:class:`~servoelastic.margins.frequency_response.SchurLoop`; ``ggev`` permutes but does
not scale): ``A^2`` of the balanced ``A`` is the balanced ``A^2``. Squaring costs accuracy
at low frequency: a zero ``p`` is found to about ``eps |A^2|``, so ``w`` to about
``eps |A^2| / (2 w^2)`` relative (the odd part's own pencil: ``eps |A| / w``). Where the
range reaches down to where that exceeds :data:`SQUARED_RTOL`, the odd part's own pencil
is used instead (:func:`odd_part_zeros`).

The zeros near the imaginary axis in the range are only candidates: each is kept where the
exact ``sin(phase)`` changes sign in a small bracket around it, with ``Re L < 0``. In
the narrowest bracket (``1e-8`` of the zero either side; the QZ puts a crossover's zero
of the bundled loops within a few ``1e-14`` of it, ``--phase-zeros``) one linear
interpolation locates the crossing to rounding
(:func:`~servoelastic.margins.crossovers.interpolated`, between the zero and the end of
the bracket across which the sign changes: four evaluations of ``L`` a crossover). In
the wider ones, tried where the narrowest has no sign change, Brent's method does
(:func:`~servoelastic.margins.crossovers.brent`, as the grid's brackets are refined). A
zero of ``H`` that is not a crossing (a zero of ``L`` or a pole on the axis, where the
phase jumps; a near-axis pair where ``Im L`` touches zero without changing sign) fails
that test. A pencil that is singular (``H`` identically zero) is left to the grid
(``None``). ``L`` is evaluated by one LU solve per frequency (:func:`loop_at`).

Used by a study's smallest ``|GM|`` (:func:`smallest_gain_margin_db`, docs/study.md).
On 134 loops of the bundled example (pitch, yaw and roll at 41 dynamic pressures each, the
spinning channel's loop at 11) the 350 crossovers are the grid's, the frequencies within
2.5e-14 relative and the margins within 1.6e-11 dB (``python benchmarks/bench_study.py
--phase-zeros``; ``tests/unit/test_margins_phase_zeros.py`` holds them to 1e-12 and 1e-9
dB); unlike the grid, which can step over two crossovers closer together than its
spacing, the zeros find every one in the range.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.linalg import lapack

from servoelastic.margins.crossovers import brent, gain_margin_db, interpolated, sin_phase_of
from servoelastic.margins.frequency_response import (
    OpenLoop,
    _balancing,
    check_frequency_range,
    default_frequency_range,
)
from servoelastic.stability.eigen import pencil_eigvals

#: A zero ``z`` of the odd part is a candidate crossover where ``|Re z| <= AXIS_RTOL |z|``
#: (the QZ puts the crossovers' zeros of the bundled loops within 2.9e-14 relative of the
#: axis, ``benchmarks/bench_study.py --phase-zeros``; the bracket test decides).
AXIS_RTOL = 1e-4

#: A generalised eigenvalue whose ``alpha`` and ``beta`` are both within this many machine
#: epsilons of zero (``alpha`` relative to the pencil's largest entry, ``beta`` to the unit
#: identity block) is ``0/0``: the pencil is singular.
SINGULAR_EPS = 1e3

#: Relative half-widths of the brackets tried around a candidate, narrowest first: the
#: first with a sign change of ``sin(phase)`` is refined, the narrowest by one linear
#: interpolation (:func:`~servoelastic.margins.crossovers.interpolated`), the others by
#: Brent's method.
BRACKETS = (1e-8, 1e-5, 1e-3)

#: Largest relative error of a zero ``p = -w^2`` of ``(A^2, B, C)`` at the bottom of the
#: frequency range for which its pencil is used (:func:`odd_part_zeros`): a zero is found
#: to about ``eps |A^2|``, relative ``eps |A^2| / w^2``, so ``w`` to half that, inside the
#: second bracket (``1e-5``) with a margin of 20 at the range's bottom and inside the
#: first (``1e-8``) a decade and a half above it. Of the bundled example's loops every
#: pitch and yaw loop qualifies, 28 of 41 roll loops and 8 of 11 spinning ones
#: (``python benchmarks/bench_study.py --phase-zeros``).
SQUARED_RTOL = 1e-6

EPS = float(np.finfo(float).eps)


def odd_part_zeros(
    loop: OpenLoop, d: np.ndarray | None = None, omega_min: float = 0.0
) -> np.ndarray | None:
    """Finite zeros (1/s) of ``H(s) = L(s) - L(-s)`` off the origin, in pairs ``+-z``
    (module notes); ``None`` where the Rosenbrock pencil is singular (``H`` identically
    zero). ``d``: the loop's balancing (``frequency_response._balancing``), when already
    computed.

    Above ``omega_min`` (rad/s) the zeros on the axis are located to :data:`SQUARED_RTOL`
    or better: from the ``n + 1`` rows of ``(A^2, B, C)`` where squaring allows
    (``eps |A^2| <= SQUARED_RTOL omega_min^2``), else from the odd part's own ``2n + 1``
    (the default ``omega_min = 0`` always takes the latter).
    """
    n = loop.n_states
    d = _balancing(loop) if d is None else d
    A = loop.A * (d[None, :] / d[:, None])
    b, c = loop.B / d, loop.C * d
    square = A @ A
    squared = EPS * float(np.linalg.norm(square)) <= SQUARED_RTOL * omega_min**2
    if squared:
        M = np.zeros((n + 1, n + 1))
        M[:n, :n], M[:n, n], M[n, :n] = square, b, c
    else:
        M = np.zeros((2 * n + 1, 2 * n + 1))
        M[:n, :n], M[n : 2 * n, n : 2 * n] = A, -A
        M[:n, 2 * n] = M[n : 2 * n, 2 * n] = b
        M[2 * n, :n] = M[2 * n, n : 2 * n] = c
    rows = M.shape[0] - 1
    N = np.zeros_like(M)
    N[np.arange(rows), np.arange(rows)] = 1.0
    alpha, beta = pencil_eigvals(M, N)  # scipy.linalg.eigvals(M, N, homogeneous), to the bit
    tiny = SINGULAR_EPS * EPS
    if np.any(
        (np.abs(alpha) <= tiny * max(float(np.max(np.abs(M))), 1.0)) & (np.abs(beta) <= tiny)
    ):
        return None  # 0/0: a singular pencil, its eigenvalues are not the zeros
    finite = np.abs(beta) > EPS * np.abs(alpha)
    zeros = np.asarray(alpha[finite] / beta[finite], dtype=complex)
    if not squared:
        return zeros[zeros != 0.0]
    z = np.sqrt(zeros)
    return np.concatenate([z, -z])


_ZGESV = lapack.get_lapack_funcs("gesv", dtype=complex)


def loop_at(loop: OpenLoop, d: np.ndarray | None = None) -> Callable[[complex], complex]:
    """``at(s) = L(s)`` of ``loop`` (balanced by ``d``, :func:`_balancing` by default) by
    one LU solve of ``(sI - A) x = B`` per ``s`` (LAPACK ``zgesv``; ``nan`` where ``sI - A``
    is exactly singular, on a pole).

    The study's crossovers take a few evaluations a loop (four a crossover), for which
    :class:`~servoelastic.margins.frequency_response.SchurLoop`'s Schur form costs more
    than it saves. The LU solve is also the more accurate at low frequency: within 1e-13
    of extended precision where the Schur form's substitution is 1.6e-8 off (the spinning
    loop at 0.01 rad/s; ``tests/unit/test_margins_phase_zeros.py``, docs/margins.md).
    """
    d = _balancing(loop) if d is None else d
    n = loop.n_states
    minus_A = np.asfortranarray(-(loop.A * (d[None, :] / d[:, None])), dtype=complex)
    b = np.asarray(loop.B / d, dtype=complex)
    c = np.asarray(loop.C * d, dtype=float)
    diagonal = np.arange(n) * (n + 1)
    gain = float(loop.gain)

    def at(s: complex) -> complex:
        M = minus_A.copy(order="F")
        M.flat[diagonal] += s  # the diagonal's flat indices are the same in either order
        _, _, x, info = _ZGESV(M, b, overwrite_a=1)
        if info != 0:
            return complex(np.nan, np.nan)
        return complex(-gain * (c @ x))

    return at


def phase_crossovers(
    loop: OpenLoop, omega_min: float | None = None, omega_max: float | None = None
) -> list[tuple[float, complex]] | None:
    """Every phase crossover (rad/s) of ``loop`` in ``omega_min .. omega_max`` (default
    :func:`~servoelastic.margins.frequency_response.default_frequency_range`), ascending,
    with ``L`` there (real part negative); ``None`` where the odd part's pencil is singular.

    Raises
    ------
    ValueError
        For an empty, inverted or non-positive range.
    """
    lo, hi = default_frequency_range(loop)
    omega_min = lo if omega_min is None else float(omega_min)
    omega_max = hi if omega_max is None else float(omega_max)
    check_frequency_range(omega_min, omega_max)
    d = _balancing(loop)
    zeros = odd_part_zeros(loop, d, omega_min)
    if zeros is None:
        return None
    near = (
        (zeros.imag > omega_min)
        & (zeros.imag < omega_max)
        & (np.abs(zeros.real) <= AXIS_RTOL * np.abs(zeros))
    )
    candidates = np.unique(zeros.imag[near])
    if candidates.size == 0:
        return []
    sin_phase, value_at = sin_phase_of(loop_at(loop, d))
    out: list[tuple[float, complex]] = []
    for w0 in candidates:
        if not value_at(float(w0)).real < 0.0:
            continue  # a crossing of the positive real axis (or L infinite there)
        w = interpolated(sin_phase, w0 * (1.0 - BRACKETS[0]), w0 * (1.0 + BRACKETS[0]), w0)
        if w is None:
            for width in BRACKETS[1:]:
                w = brent(sin_phase, w0 * (1.0 - width), w0 * (1.0 + width))
                if w is not None:
                    break
        if w is None:
            continue
        # within the bracket of a crossing on the negative real axis (Re L < 0 at w0): the
        # same crossing when two candidates are refined to one
        if not any(abs(w - v) <= 1e-12 * w for v, _ in out):
            out.append((w, value_at(w)))
    return sorted(out, key=lambda item: item[0])


def smallest_gain_margin_db(
    loop: OpenLoop, omega_min: float | None = None, omega_max: float | None = None
) -> float | None:
    """The smallest ``|GM|`` (dB) of ``loop`` in ``omega_min .. omega_max`` (rad/s), None
    without a phase crossover: from the odd part's zeros (:func:`phase_crossovers`), and
    from the grid (:func:`servoelastic.margins.crossovers.smallest_gain_margin_db`) where
    its pencil is singular."""
    crossings = phase_crossovers(loop, omega_min, omega_max)
    if crossings is None:
        from servoelastic.margins.crossovers import smallest_gain_margin_db as on_grid

        return on_grid(loop, omega_min, omega_max)
    return min((abs(gain_margin_db(value)) for _, value in crossings), default=None)


__all__ = [
    "AXIS_RTOL",
    "BRACKETS",
    "SINGULAR_EPS",
    "SQUARED_RTOL",
    "loop_at",
    "odd_part_zeros",
    "phase_crossovers",
    "smallest_gain_margin_db",
]

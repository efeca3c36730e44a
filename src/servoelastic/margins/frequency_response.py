"""Open-loop frequency response of a loop broken at the actuator command, from the state space.

The loop of :class:`~servoelastic.model.channel.LoopBreak` closes as ``u = gain*(e + z)``,
so the closed loop is ``A + gain*B@C`` and the negative-feedback loop transfer function
whose Nyquist plot is read against ``-1`` is

    L(s) = -gain * C (sI - A)^-1 B,        1 + L(s) = det(sI - A - gain*B@C) / det(sI - A).

Why Hessenberg and not polynomials or eigenvectors
--------------------------------------------------
A polynomial transfer function of a 40-state multi-mode loop has coefficients spanning
hundreds of decades and loses every digit (the reason the issue rules it out). An
eigen-decomposition gives ``L`` as a sum of residues at O(n) cost per frequency, but it is
only as accurate as the eigenvector matrix is well conditioned, and these loops are not
always diagonalisable: the actuator integrator and a rigid-body pole at the origin can form a
defective double root. The orthogonal reduction ``A = Q H Q^T`` (``H`` upper Hessenberg,
Laub 1981, IEEE Trans. AC-26, 407-408) is backward stable for every ``A``; ``(sI - H)`` stays
Hessenberg for every ``s``, so each frequency is an O(n^2) elimination with a pivot choice
between two rows only. The elimination below is vectorised over frequencies, one Python
step per state.

Which solver per block of frequencies
-------------------------------------
The elimination's cost is ``n`` Python steps whatever the number of frequencies, so at the
single frequencies of the root finder (most calls of a margin study) it costs 100-900 us
where a LAPACK ``getrf/getrs`` of the same ``(sI - H)`` (a stacked ``np.linalg.solve``,
O(n^3) but compiled) costs 20-50 us. Over large blocks at large ``n`` the O(n^2)
elimination wins again. :func:`_solve_block` chooses by the crossover measured on the
project's machine (``python benchmarks/bench_margins_kernel.py``): LAPACK below
:data:`_LAPACK_MAX_BLOCK` frequencies or up to :data:`_LAPACK_MAX_STATES` states. Both
are backward stable (partial pivoting); their margins agree to round-off
(``tests/unit/test_frequency_response_kernel.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from servoelastic.model.channel import ChannelModel
from servoelastic.vehicle import FloatArray

ComplexArray = np.ndarray

#: frequencies per block of the vectorised elimination (bounds memory to ~ block * n^2)
_BLOCK = 256

#: below this many frequencies per block the stacked LAPACK solve is faster (any ``n``)
_LAPACK_MAX_BLOCK = 128

#: up to this many states the stacked LAPACK solve is faster for any block size
_LAPACK_MAX_STATES = 20


@dataclass(frozen=True)
class OpenLoop:
    """One channel's loop at one dynamic pressure, in Hessenberg form.

    Attributes
    ----------
    A : ndarray, shape (n, n)
        Open-loop state matrix ``A0 + qbar*A1`` (1/s).
    B : ndarray, shape (n,)
        Actuator-command input column.
    C : ndarray, shape (n,)
        Sensed (compensated) output row.
    gain : float
        Loop gain; the closed loop is ``A + gain*outer(B, C)``.
    state_labels : tuple of str
        Branch label of each state (``rigid``, ``bending-1``, ``actuator``, ...).
    dynamic_pressure : float
        Pa, for the record.
    channel : str
    """

    A: FloatArray
    B: FloatArray
    C: FloatArray
    gain: float
    state_labels: tuple[str, ...] = ()
    dynamic_pressure: float = 0.0
    channel: str = ""

    @property
    def n_states(self) -> int:
        return int(self.A.shape[0])

    def closed_loop_matrix(self, gain_factor: float = 1.0) -> FloatArray:
        """``A + gain_factor*gain*B C`` (1/s): the loop closed at a scaled gain."""
        return self.A + gain_factor * self.gain * np.outer(self.B, self.C)

    def with_gain(self, gain: float) -> OpenLoop:
        """The same loop at another gain."""
        return OpenLoop(
            self.A, self.B, self.C, gain, self.state_labels, self.dynamic_pressure, self.channel
        )


def open_loop(model: ChannelModel, dynamic_pressure: float) -> OpenLoop:
    """The loop of ``model`` broken at the actuator command at ``dynamic_pressure`` (Pa).

    Raises
    ------
    ValueError
        If the channel has no loop.
    """
    if model.loop is None:
        raise ValueError(f"channel {model.channel!r} has no control loop to break")
    loop = model.loop
    A = np.asarray(loop.A0 + dynamic_pressure * loop.A1, dtype=float)
    return OpenLoop(
        A=A,
        B=np.asarray(loop.B, dtype=float).reshape(-1),
        C=np.asarray(loop.C, dtype=float).reshape(-1),
        gain=float(loop.gain),
        state_labels=tuple(model.state_labels),
        dynamic_pressure=float(dynamic_pressure),
        channel=model.channel,
    )


@dataclass(frozen=True)
class HessenbergLoop:
    """``L(s) = -gain * c (sI - H)^-1 b`` with ``H = Q^T A Q`` upper Hessenberg."""

    H: FloatArray
    b: FloatArray
    c: FloatArray
    gain: float

    @classmethod
    def from_loop(cls, loop: OpenLoop) -> HessenbergLoop:
        H, Q = scipy.linalg.hessenberg(loop.A, calc_q=True)
        return cls(H=H, b=Q.T @ loop.B, c=loop.C @ Q, gain=loop.gain)

    def __call__(self, s: ComplexArray | complex) -> ComplexArray:
        """``L(s)`` at the complex frequencies ``s`` (rad/s), any shape."""
        s_arr = np.asarray(s, dtype=complex)
        flat = s_arr.reshape(-1)
        out = np.empty(flat.shape, dtype=complex)
        for start in range(0, flat.size, _BLOCK):
            block = flat[start : start + _BLOCK]
            x = _solve_block(self.H, self.b, block)
            out[start : start + _BLOCK] = -self.gain * (x @ self.c)
        return out.reshape(s_arr.shape)


def _solve_block(H: FloatArray, b: FloatArray, s: ComplexArray) -> ComplexArray:
    """Solve ``(s_k I - H) x_k = b`` for every ``s_k`` by the faster of the two solvers."""
    n = H.shape[0]
    if s.size < _LAPACK_MAX_BLOCK or n <= _LAPACK_MAX_STATES:
        return _lapack_solve(H, b, s)
    return _hessenberg_solve(H, b, s)


def _lapack_solve(H: FloatArray, b: FloatArray, s: ComplexArray) -> ComplexArray:
    """``(s_k I - H) x_k = b`` by one stacked LAPACK LU solve (``np.linalg.solve``)."""
    n = H.shape[0]
    M = np.broadcast_to(-H.astype(complex), (s.size, n, n)).copy()
    idx = np.arange(n)
    M[:, idx, idx] += s[:, None]
    rhs = np.broadcast_to(b.astype(complex), (s.size, n))[..., None]
    try:
        return np.asarray(np.linalg.solve(M, rhs)[..., 0])
    except np.linalg.LinAlgError:
        # an exactly singular (s I - H) (s on a pole): the elimination returns inf/nan
        # there, as the callers expect, instead of raising
        return _hessenberg_solve(H, b, s)


def _hessenberg_solve(H: FloatArray, b: FloatArray, s: ComplexArray) -> ComplexArray:
    """Solve ``(s_k I - H) x_k = b`` for every ``s_k``: Gaussian elimination, partial pivoting.

    Only row ``k+1`` has a nonzero below the diagonal in column ``k``, so the pivot is chosen
    between rows ``k`` and ``k+1`` and one row update eliminates the column.
    """
    n = H.shape[0]
    m = s.size
    M = np.broadcast_to(-H.astype(complex), (m, n, n)).copy()
    idx = np.arange(n)
    M[:, idx, idx] += s[:, None]
    r = np.broadcast_to(b.astype(complex), (m, n)).copy()
    with np.errstate(divide="ignore", invalid="ignore"):
        for k in range(n - 1):
            swap = np.abs(M[:, k + 1, k]) > np.abs(M[:, k, k])
            if np.any(swap):
                rows_k = M[swap, k, k:].copy()
                M[swap, k, k:] = M[swap, k + 1, k:]
                M[swap, k + 1, k:] = rows_k
                rk = r[swap, k].copy()
                r[swap, k] = r[swap, k + 1]
                r[swap, k + 1] = rk
            factor = M[:, k + 1, k] / M[:, k, k]
            M[:, k + 1, k:] -= factor[:, None] * M[:, k, k:]
            r[:, k + 1] -= factor * r[:, k]
        x = np.empty((m, n), dtype=complex)
        for k in range(n - 1, -1, -1):
            acc = r[:, k] - np.einsum("ij,ij->i", M[:, k, k + 1 :], x[:, k + 1 :])
            x[:, k] = acc / M[:, k, k]
    return x


@dataclass(frozen=True)
class FrequencyResponse:
    """``L(j omega)`` on a grid.

    Attributes
    ----------
    omega : ndarray
        Increasing frequencies, rad/s.
    response : ndarray of complex
        ``L(j omega)`` (negative-feedback convention, dimensionless).
    """

    omega: FloatArray
    response: ComplexArray

    @property
    def frequency_hz(self) -> FloatArray:
        return self.omega / (2.0 * np.pi)

    @property
    def magnitude_db(self) -> FloatArray:
        with np.errstate(divide="ignore"):
            return 20.0 * np.log10(np.abs(self.response))

    @property
    def phase_deg(self) -> FloatArray:
        """Unwrapped phase, deg, its first value in [-180, 180]."""
        phase = np.unwrap(np.angle(self.response))
        phase_deg = np.degrees(phase)
        if phase_deg.size and np.isfinite(phase_deg[0]):
            phase_deg -= 360.0 * np.round(phase_deg[0] / 360.0)
        return phase_deg


def pole_frequencies(A: FloatArray) -> FloatArray:
    """Frequencies (rad/s) a grid must resolve: ``|Im|`` of oscillatory poles, ``|p|`` of real."""
    poles = np.linalg.eigvals(A)
    freq = np.where(np.abs(poles.imag) > 1e-9 * np.abs(poles), np.abs(poles.imag), np.abs(poles))
    return np.asarray(freq[freq > 0.0], dtype=float)


def default_frequency_range(loop: OpenLoop) -> tuple[float, float]:
    """A range (rad/s) two decades beyond the slowest and fastest pole of the loop."""
    freq = pole_frequencies(loop.A)
    if freq.size == 0:
        return 1e-2, 1e2
    return float(max(freq.min(), 1e-6) / 100.0), float(freq.max() * 100.0)


def frequency_response(
    loop: OpenLoop,
    omega_min: float | None = None,
    omega_max: float | None = None,
    *,
    points_per_decade: int = 40,
    max_points: int = 20000,
    phase_step_deg: float = 5.0,
    magnitude_step_db: float = 1.0,
) -> FrequencyResponse:
    """``L(j omega)`` on an adaptive logarithmic grid.

    The grid starts at ``points_per_decade`` per decade, adds a cluster of points across
    every lightly damped pole's resonance (its half-power band is ``2 |Re p|`` wide, far
    narrower than a log grid's spacing), and then halves every interval across which the
    phase changes by more than ``phase_step_deg`` or the magnitude by more than
    ``magnitude_step_db``, until none does or ``max_points`` is reached. Crossings are then
    located exactly by :func:`servoelastic.margins.margins.loop_margins`.

    Parameters
    ----------
    loop : OpenLoop
    omega_min, omega_max : float, optional
        Range, rad/s (``0 < omega_min < omega_max``); default
        :func:`default_frequency_range`.

    Raises
    ------
    ValueError
        For an empty, inverted or non-positive range.
    """
    lo, hi = default_frequency_range(loop)
    omega_min = lo if omega_min is None else float(omega_min)
    omega_max = hi if omega_max is None else float(omega_max)
    check_frequency_range(omega_min, omega_max)
    evaluate = HessenbergLoop.from_loop(loop)
    decades = np.log10(omega_max / omega_min)
    grid = np.logspace(
        np.log10(omega_min), np.log10(omega_max), max(int(points_per_decade * decades), 16) + 1
    )
    features = np.concatenate([np.linalg.eigvals(loop.A), loop_zeros(loop)])
    clusters = [grid]
    for p in features:
        if p.imag > 0.0 and omega_min < p.imag < omega_max:
            width = max(abs(p.real), 1e-6 * p.imag)
            cluster = p.imag + width * np.sinh(np.linspace(-5.0, 5.0, 41))
            clusters.append(cluster[(cluster > omega_min) & (cluster < omega_max)])
    omega = np.unique(np.concatenate(clusters))
    response = evaluate(1j * omega)
    for _ in range(30):
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = response[1:] / response[:-1]
            coarse = (np.abs(np.degrees(np.angle(ratio))) > phase_step_deg) | (
                np.abs(20.0 * np.log10(np.abs(ratio))) > magnitude_step_db
            )
        coarse &= np.isfinite(ratio) & (omega[1:] > omega[:-1] * (1.0 + 1e-12))
        if not np.any(coarse) or omega.size >= max_points:
            break
        left = np.flatnonzero(coarse)[: max_points - omega.size]
        mid = np.sqrt(omega[left] * omega[left + 1])
        omega = np.concatenate([omega, mid])
        response = np.concatenate([response, evaluate(1j * mid)])
        order = np.argsort(omega)
        omega, response = omega[order], response[order]
    return FrequencyResponse(omega=omega, response=response)


def loop_zeros(loop: OpenLoop) -> np.ndarray:
    """Finite transmission zeros of ``C (sI - A)^-1 B`` (1/s): the generalised eigenvalues
    of the Rosenbrock pencil ``[[A, B], [C, 0]] - s [[I, 0], [0, 0]]``. Near the axis they
    are the anti-resonances the grid must resolve as it resolves the resonances."""
    n = loop.n_states
    M = np.zeros((n + 1, n + 1))
    M[:n, :n], M[:n, n], M[n, :n] = loop.A, loop.B, loop.C
    N = np.zeros((n + 1, n + 1))
    N[:n, :n] = np.eye(n)
    with np.errstate(divide="ignore", invalid="ignore"):
        zeros = scipy.linalg.eigvals(M, N)
    return np.asarray(zeros[np.isfinite(zeros)])


def check_frequency_range(omega_min: float, omega_max: float) -> None:
    """Raise ``ValueError`` unless ``0 < omega_min < omega_max`` (rad/s), both finite."""
    if not (np.isfinite(omega_min) and np.isfinite(omega_max)):
        raise ValueError(f"frequency range {omega_min!r} .. {omega_max!r} rad/s is not finite")
    if omega_min <= 0.0:
        raise ValueError(f"frequency range starts at {omega_min!r} rad/s: it must be above 0")
    if not omega_max > omega_min:
        raise ValueError(
            f"frequency range {omega_min!r} .. {omega_max!r} rad/s is empty or inverted"
        )


__all__ = [
    "FrequencyResponse",
    "HessenbergLoop",
    "OpenLoop",
    "check_frequency_range",
    "default_frequency_range",
    "frequency_response",
    "loop_zeros",
    "open_loop",
    "pole_frequencies",
]

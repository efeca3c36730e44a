"""Open-loop frequency response of a loop broken at the actuator command, from the state space.

The loop of :class:`~servoelastic.model.channel.LoopBreak` closes as ``u = gain*(e + z)``,
so the closed loop is ``A + gain*B@C`` and the negative-feedback loop transfer function
whose Nyquist plot is read against ``-1`` is

    L(s) = -gain * C (sI - A)^-1 B,        1 + L(s) = det(sI - A - gain*B@C) / det(sI - A).

Why a Schur form and not polynomials or eigenvectors
----------------------------------------------------
A polynomial transfer function of a 40-state multi-mode loop has coefficients spanning
hundreds of decades and loses every digit. An eigen-decomposition gives ``L`` as a sum of
residues at O(n) cost per frequency, but it is only as accurate as the eigenvector matrix
is well conditioned, and these loops are not always diagonalisable: the actuator
integrator and a rigid-body pole at the origin can form a defective double root. The
unitary reduction to the complex Schur form ``A = Z T Z^H`` (``T`` upper triangular,
``scipy.linalg.schur`` of the balanced matrix, ``scipy.linalg.matrix_balance``; backward
stable for every ``A``) keeps ``(sI - T)`` triangular for
every ``s``, so each frequency is one O(n^2) back substitution with no pivoting at all
(Laub 1981, IEEE Trans. AC-26, 407-408, makes the same argument for the Hessenberg form,
which needs an elimination per frequency instead).

Which back substitution per block of frequencies
------------------------------------------------
At the single frequencies of the root finders (most calls of a margin study) LAPACK's
``ztrtrs`` is called once per frequency (a few microseconds). Over a block of frequencies
the substitution is vectorised instead: ``n`` Python steps, each over every frequency of
the block at once (:func:`_back_substitution`). :data:`_LOOP_MAX` frequencies is below
the crossover of the two that ``python benchmarks/bench_exact.py`` prints (its last table,
"kernel paths per block"). Both are backward stable; they agree to rounding
(``tests/unit/test_frequency_response_kernel.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from scipy.linalg import lapack

from servoelastic.model.channel import ChannelModel
from servoelastic.stability.structural import zero_tolerance
from servoelastic.vehicle import FloatArray

ComplexArray = np.ndarray

#: frequencies per block of the vectorised back substitution (bounds its memory to
#: ``block * n`` complex numbers)
_BLOCK = 4096

#: the offsets of a resonance's cluster of frequencies, in half-power widths (computed once)
_CLUSTER = np.sinh(np.linspace(-5.0, 5.0, 41))

#: up to this many frequencies LAPACK's ``ztrtrs`` is called once per frequency; above it,
#: the vectorised substitution is faster (``benchmarks/bench_exact.py``)
_LOOP_MAX = 8


@dataclass(frozen=True)
class OpenLoop:
    """One channel's loop at one dynamic pressure, broken at the actuator command.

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
class SchurLoop:
    """``L(s) = -gain * c (sI - T)^-1 b`` with ``D^-1 A D = Z T Z^H``, ``T`` upper triangular.

    ``D`` is the balancing of the state space (:func:`_balancing`), ``Z`` unitary.

    Attributes
    ----------
    T : ndarray of complex, shape (n, n)
        Complex Schur form of the balanced open-loop state matrix (1/s).
    b : ndarray of complex, shape (n,)
        ``Z^H D^-1 B``.
    c : ndarray of complex, shape (n,)
        ``C D Z``.
    gain : float
    """

    T: ComplexArray
    b: ComplexArray
    c: ComplexArray
    gain: float

    @classmethod
    def from_loop(cls, loop: OpenLoop, d: FloatArray | None = None) -> SchurLoop:
        # balanced first (_balancing, or ``d`` when already computed); then A_b = Z T Z^H
        d = _balancing(loop) if d is None else d
        T, Z = scipy.linalg.schur(loop.A * (d[None, :] / d[:, None]), output="complex")
        return cls(T=T, b=Z.conj().T @ (loop.B / d), c=(loop.C * d) @ Z, gain=loop.gain)

    def at(self, s: complex) -> complex:
        """``L(s)`` at one ``s``: ``self(s)``'s arithmetic without its array handling."""
        x = _one_frequency(self.T, self.b, s)
        if not np.all(np.isfinite(x)):  # on a pole: the array path's inf/nan, unwarned
            return complex(self(np.array([s]))[0])
        return complex((-self.gain * (x[None, :] @ self.c))[0])

    def __call__(self, s: ComplexArray | complex) -> ComplexArray:
        """``L(s)`` at the complex frequencies ``s`` (rad/s), any shape; ``inf`` or ``nan``
        where ``s`` is exactly an open-loop pole."""
        s_arr = np.asarray(s, dtype=complex)
        flat = s_arr.reshape(-1)
        with np.errstate(invalid="ignore"):  # inf at a pole becomes nan in the product
            if flat.size <= _LOOP_MAX:
                x = np.array([_one_frequency(self.T, self.b, sk) for sk in flat])
                out = -self.gain * (x.reshape(flat.size, -1) @ self.c)
            else:
                out = np.empty(flat.shape, dtype=complex)
                for start in range(0, flat.size, _BLOCK):
                    x = _back_substitution(self.T, self.b, flat[start : start + _BLOCK])
                    out[start : start + _BLOCK] = -self.gain * (x @ self.c)
        return out.reshape(s_arr.shape)


def _balancing(loop: OpenLoop) -> FloatArray:
    """State scaling ``d`` (powers of two, exact in floating point) of the balanced system:
    ``A_b = D^-1 A D``, ``B_b = D^-1 B``, ``C_b = C D``, the same ``L(s)``.

    The bundled loops' entries span eleven decades, and the unitary reduction of the
    balanced matrix loses two to three fewer digits (within 3e-13 of exact arithmetic at
    five frequencies of the bundled example, 2e-13 at a gain crossover where the unbalanced
    reduction is 1.2e-10 off). The scaling is
    that of the whole system matrix ``[[A, B], [C, 0]]`` (LAPACK ``gebal`` without
    permutations, ``scipy.linalg.matrix_balance``), as SLICOT's TB01ID balances a state
    space: balancing ``A`` alone can scale a state by 2^-386 when an entry is 1e-233, and
    the response is then the difference of terms 1e107 times larger than itself.
    """
    n = loop.n_states
    system = np.zeros((n + 1, n + 1))
    system[:n, :n], system[:n, n], system[n, :n] = loop.A, loop.B, loop.C
    with np.errstate(invalid="ignore", over="ignore"):  # an overflowing scale: see below
        _, (scale, _) = scipy.linalg.matrix_balance(system, permute=False, separate=True)
        d = np.asarray(scale[:n] / scale[n], dtype=float)
    # a scale that overflows or underflows (a state coupled to the rest only through a
    # denormal entry) leaves the loop unbalanced rather than scaled by inf or 0
    return d if np.all(np.isfinite(d) & (d > 0.0)) else np.ones(n)


def _one_frequency(T: ComplexArray, b: ComplexArray, s: complex) -> ComplexArray:
    """``(sI - T) x = b`` at one ``s`` by LAPACK's triangular solve (``ztrtrs``)."""
    M = -T
    M.flat[:: T.shape[0] + 1] += s
    x, info = _ztrtrs(M, b)
    if info != 0:  # s exactly on a pole: the substitution gives inf/nan, as callers expect
        return _back_substitution(T, b, np.array([s]))[0]
    return np.asarray(x)


def _back_substitution(T: ComplexArray, b: ComplexArray, s: ComplexArray) -> ComplexArray:
    """``(s_k I - T) x_k = b`` for every ``s_k`` (shape (m,)): rows ``n-1`` to ``0``, each
    step over all ``m`` frequencies at once. Returns ``x``, shape (m, n)."""
    n = T.shape[0]
    x = np.empty((s.size, n), dtype=complex)
    pivots = s[:, None] - np.diag(T)[None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        for k in range(n - 1, -1, -1):
            x[:, k] = (b[k] + x[:, k + 1 :] @ T[k, k + 1 :]) / pivots[:, k]
    return x


_ztrtrs = lapack.get_lapack_funcs("trtrs", dtype=complex)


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


def pole_frequencies(A: FloatArray, poles: ComplexArray | None = None) -> FloatArray:
    """Frequencies (rad/s) a grid must resolve: ``|Im|`` of oscillatory poles, ``|p|`` of real
    (``poles``: ``A``'s eigenvalues if already computed); none of a pole in the zero band
    (:func:`~servoelastic.stability.structural.zero_tolerance`: a structural zero at
    round-off, docs/margins.md)."""
    poles = np.linalg.eigvals(A) if poles is None else poles
    freq = np.where(np.abs(poles.imag) > 1e-9 * np.abs(poles), np.abs(poles.imag), np.abs(poles))
    zero = zero_tolerance(np.asarray(poles)[None, :])[0] if poles.size else 0.0
    return np.asarray(freq[(freq > 0.0) & (np.abs(poles) > zero)], dtype=float)


def default_frequency_range(
    loop: OpenLoop, poles: ComplexArray | None = None
) -> tuple[float, float]:
    """A range (rad/s) two decades beyond the slowest and fastest pole of the loop."""
    freq = pole_frequencies(loop.A, poles)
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
    steps = (points_per_decade, max_points, phase_step_deg, magnitude_step_db)
    return response_and_evaluator(loop, omega_min, omega_max, *steps)[0]


def response_and_evaluator(
    loop: OpenLoop, omega_min: float | None = None, omega_max: float | None = None,
    points_per_decade: int = 40, max_points: int = 20000, phase_step_deg: float = 5.0,
    magnitude_step_db: float = 1.0,
) -> tuple[FrequencyResponse, SchurLoop]:  # fmt: skip
    """:func:`frequency_response` and the :class:`SchurLoop` it evaluated (no second Schur
    form for the refinement of the crossings; ``A``'s eigenvalues computed once)."""
    poles = np.linalg.eigvals(loop.A)
    lo, hi = default_frequency_range(loop, poles)
    omega_min = lo if omega_min is None else float(omega_min)
    omega_max = hi if omega_max is None else float(omega_max)
    check_frequency_range(omega_min, omega_max)
    evaluate = SchurLoop.from_loop(loop)
    decades = np.log10(omega_max / omega_min)
    grid = np.logspace(
        np.log10(omega_min), np.log10(omega_max), max(int(points_per_decade * decades), 16) + 1
    )
    features = np.concatenate([poles, loop_zeros(loop)])
    clusters = [grid]
    for p in features:
        if p.imag > 0.0 and omega_min < p.imag < omega_max:
            width = max(abs(p.real), 1e-6 * p.imag)
            cluster = p.imag + width * _CLUSTER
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
    return FrequencyResponse(omega=omega, response=response), evaluate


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
    "OpenLoop",
    "SchurLoop",
    "check_frequency_range",
    "default_frequency_range",
    "frequency_response",
    "loop_zeros",
    "open_loop",
    "pole_frequencies",
    "response_and_evaluator",
]

"""The half-size complex form of an axisymmetric spinning ``pitch_yaw`` model.

With the states paired as (pitch, yaw) twins (``alpha``/``beta``, ``q``/``r``,
``zeta_i``/``eta_i``, ``zeta_dot_i``/``eta_dot_i``, ``pitch_X``/``yaw_X``) the coupled model
of an axisymmetric vehicle whose two loops are the same reads::

    x_p' = A x_p - B x_y,        x_y' = B x_p + A x_y

(``A`` the plane's own terms, ``B`` the spin's cross terms, docs/spin.md, "Half-size
complex form"). In ``z = x_p + i x_y`` it is ``z' = (A + i B) z``: each root ``s`` of the
complex ``M = A + i B`` (half the states) is a root of the real model with eigenvector
``[u; -i u]`` (``u`` that of ``M``), and ``conj(s)`` is one with ``[conj(u); i conj(u)]``
(the roots of ``A - i B``). A sweep solved so costs 0.72-0.74 of the real one
(``benchmarks/bench_spin.py``, docs/spin.md "Half-size complex form").

The form is used only where it holds *exactly* (every entry equal, to the bit): a case
whose pitch and yaw loops differ (gains, sensor stations, compensators), a loop closed at
another gain than its twin's (the gain study, the margin rows of a varied gain) or a model
with a state without its twin falls back to the real solve (:func:`complex_half` returns
``None``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from servoelastic.vehicle import FloatArray

if TYPE_CHECKING:
    from servoelastic.model.channel import ChannelModel
    from servoelastic.stability.structural import Deflation

IntArray = NDArray[np.intp]
Solved = tuple[NDArray[np.complex128], NDArray[np.complex128] | None]
BlockSolver = Callable[[int, int], Solved]


@dataclass(frozen=True)
class HalfPairs:
    """The (pitch, yaw) pairing of a model's states.

    Attributes
    ----------
    pitch, yaw : ndarray of int, shape (h,)
        ``yaw[k]`` is the state index of the twin of state ``pitch[k]``; together every
        state exactly once.
    """

    pitch: IntArray
    yaw: IntArray

    def half(self, A: FloatArray) -> NDArray[np.complex128] | None:
        """``A + i B`` (shape (..., h, h)) of a real ``A`` (shape (..., n, n)) when it has
        the form exactly, else ``None``."""
        p, y = self.pitch, self.yaw
        a_pp = A[..., p[:, None], p[None, :]]
        a_yy = A[..., y[:, None], y[None, :]]
        a_yp = A[..., y[:, None], p[None, :]]
        a_py = A[..., p[:, None], y[None, :]]
        if not (np.array_equal(a_pp, a_yy) and np.array_equal(a_yp, -a_py)):
            return None
        return np.asarray(a_pp + 1j * a_yp)

    def full_vectors(self, u: NDArray[np.complex128]) -> NDArray[np.complex128]:
        """Unit eigenvectors (..., n, 2h) of the real model from unit eigenvectors
        (..., h, h) of ``M``: the columns of ``u`` (roots ``s``) then of their conjugates
        (roots ``conj(s)``), in the order :func:`full_roots` gives the roots."""
        n = self.pitch.size + self.yaw.size
        h = u.shape[-1]
        out = np.empty((*u.shape[:-2], n, 2 * h), dtype=complex)
        scaled = u / np.sqrt(2.0)
        conj = scaled.conj()
        out[..., self.pitch, :h] = scaled
        out[..., self.yaw, :h] = -1j * scaled
        out[..., self.pitch, h:] = conj
        out[..., self.yaw, h:] = 1j * conj
        return out


def full_roots(half_roots: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """The real model's roots from those of ``M`` (shape (..., h)): ``s`` then ``conj(s)``."""
    return np.concatenate([half_roots, half_roots.conj()], axis=-1)


def state_pairs(state_names: tuple[str, ...]) -> HalfPairs | None:
    """The (pitch, yaw) twins of a ``pitch_yaw`` model's states, or ``None`` when some state
    has no twin (or the names pair up in any other way than one to one)."""
    from servoelastic.model.channel import yaw_state_name

    index = {name: i for i, name in enumerate(state_names)}
    pitch: list[int] = []
    yaw: list[int] = []
    for i, name in enumerate(state_names):
        twin = "yaw_" + name[len("pitch_") :] if name.startswith("pitch_") else yaw_state_name(name)
        if twin != name and twin in index:
            pitch.append(i)
            yaw.append(index[twin])
    if 2 * len(pitch) != len(state_names) or len(set(pitch) | set(yaw)) != len(state_names):
        return None
    return HalfPairs(pitch=np.array(pitch, dtype=np.intp), yaw=np.array(yaw, dtype=np.intp))


def complex_half(
    state_names: tuple[str, ...], *matrices: FloatArray
) -> tuple[HalfPairs, list[NDArray[np.complex128]]] | None:
    """The pairing and the half-size complex form of each of ``matrices`` (state matrices
    of the model named by ``state_names``, 1/s or 1/(s Pa)), or ``None`` unless every one
    has the form exactly."""
    pairs = state_pairs(state_names)
    if pairs is None:
        return None
    halves = []
    for A in matrices:
        half = pairs.half(np.asarray(A, dtype=float))
        if half is None:
            return None
        halves.append(half)
    return pairs, halves


#: A deflation's removed directions must span a subspace invariant under the plane swap
#: ``J (x_p, x_y) = (-x_y, x_p)``, i.e. their complex form ``x_p + i x_y`` have half their
#: number as rank, singular values below this fraction of the largest counting as zero,
#: else no half-size form of the deflated pencil is used. In exact arithmetic they do (the
#: pencil commutes with ``J``); computed, the extra singular values are round-off (~1e-16).
INVARIANCE_TOL = 1e-9


@dataclass(frozen=True)
class DeflatedHalf:
    """The half-size complex form of a deflated ``pitch_yaw`` pencil
    (:class:`~servoelastic.stability.structural.Deflation`, ``m`` states).

    Attributes
    ----------
    H0, H1 : ndarray of complex, shape (m/2, m/2)
        ``Qc^H M0 Qc`` and ``Qc^H M1 Qc``: the complex form ``M = A + i B`` of the model's
        ``A0`` (1/s) and ``A1`` (1/(s Pa)) on ``Qc``, an orthonormal complex basis of the
        complement of the structural zeros' directions.
    lift : ndarray of complex, shape (m, m/2)
        Maps an eigenvector ``xi`` of ``H0 + qbar H1`` to the deflated real pencil's
        eigenvector ``lift @ xi`` (``Q^T [u; -i u] / sqrt(2)`` with ``u = Qc xi``); that
        of the conjugate root is its conjugate.
    """

    H0: NDArray[np.complex128]
    H1: NDArray[np.complex128]
    lift: NDArray[np.complex128]

    def solve(self, q: FloatArray, with_vectors: bool) -> Solved:
        """Roots (k, m) and, with ``with_vectors``, unit eigenvectors (k, m, m) of the
        deflated real pencil at the dynamic pressures ``q`` (k,), Pa: the roots ``s`` of
        the complex form, then their conjugates."""
        if not with_vectors:
            eigvals = np.linalg.eigvals(self._stack(q))
            return full_roots(np.asarray(eigvals, dtype=complex)), None
        values, xi = self._eig(q)
        y = np.matmul(self.lift[None], xi)  # unit: the lift is an isometry
        return full_roots(values), np.concatenate([y, y.conj()], axis=-1)

    def tracked(
        self, q: FloatArray, real: BlockSolver, step: int
    ) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
        """Tracked roots (nq, m) of the deflated real pencil on the grid ``q`` (Pa, at least
        two points), each branch followed on the half-size form, and the unit eigenvectors
        (m, m) at ``q[0]``: branch ``j`` is root ``j`` of ``real(0, 1)`` (the real pencil's
        roots and vectors at ``q[0]``, LAPACK's order), as :func:`.tracking.track_in_blocks`
        of the real pencil in blocks of ``step`` points numbers them.

        The first step (``q[0]`` to ``q[1]``) is the tracker's on the real roots and those
        of the form with their conjugates, as without it: it puts each real root at
        ``q[0]`` on a root ``s`` of ``M`` or on a conjugate. From ``q[1]`` on, the roots of
        ``M`` alone are tracked (their eigenvectors ``xi``: ``|y_i^H y_j| = |xi_i^H xi_j|``
        under the isometric lift), after the real roots the first step put on them, in
        blocks starting where the real tracking's start; a branch on a conjugate is the
        conjugate of its twin's. The roots of ``M`` and their conjugates are two families
        that no branch leaves (``M``'s roots are continuous in ``qbar``): the tracker is
        not asked to tell one family's root from a coincident one of the other (the
        double real roots of the two planes), and its cost arrays are a quarter of the
        size (``tests/unit/test_spin_half_tracking.py``).
        """
        from servoelastic.stability.tracking import track, track_in_blocks

        first_values, first_vectors = real(0, 1)
        if first_vectors is None:
            raise ValueError("the real solve of the first point gives no eigenvectors")
        values0, vectors0 = first_values[0], first_vectors[0]
        h = self.H0.shape[0]
        s1, xi1 = self._eig(q[1:2])
        y1 = np.matmul(self.lift, xi1[0])
        pair = track(
            np.stack([values0, full_roots(s1[0])]),
            np.stack([vectors0, np.concatenate([y1, y1.conj()], axis=-1)]),
        )[1]
        # the root at q[0] of each root of M at q[1] (its branch's start)
        on_m = np.flatnonzero(pair < h)
        start = np.empty(h, dtype=np.intp)
        start[pair[on_m]] = on_m

        def solve(a: int, b: int) -> Solved:
            values = [values0[start][None], s1][max(a, 0) : min(b, 2)]
            vectors = [xi1, xi1][max(a, 0) : min(b, 2)]
            if b > 2:
                more, more_vectors = self._eig(q[max(a, 2) : b])
                values.append(more)
                vectors.append(more_vectors)
            return np.concatenate(values), np.concatenate(vectors)

        half, _ = track_in_blocks(solve, q.size, step, ordered_start=True)
        out = np.empty((q.size, 2 * h), dtype=complex)
        out[0] = values0
        conj = pair >= h
        out[1:, ~conj] = half[1:, pair[~conj]]
        out[1:, conj] = half[1:, pair[conj] - h].conj()
        return out, vectors0

    def _eig(self, q: FloatArray) -> tuple[NDArray[np.complex128], NDArray[np.complex128]]:
        """Roots (k, h) and unit eigenvectors (k, h, h) of ``M`` at ``q`` (k,)."""
        values, xi = np.linalg.eig(self._stack(q))
        return np.asarray(values, dtype=complex), np.asarray(xi, dtype=complex)

    def _stack(self, q: FloatArray) -> NDArray[np.complex128]:
        """``H0 + qbar H1`` at each of ``q`` (k,), Pa: shape (k, h, h)."""
        stack = q[:, None, None] * self.H1[None]
        stack += self.H0[None]
        return np.asarray(stack)

    def after_first(self, real: BlockSolver, q: FloatArray, with_vectors: bool) -> BlockSolver:
        """A block solver for :func:`.tracking.track_in_blocks` on the grid ``q`` (Pa):
        the first point by ``real`` (the real solve), every other by :meth:`solve`."""

        def solve(start: int, stop: int) -> Solved:
            values, vectors = self.solve(q[max(start, 1) : stop], with_vectors)
            if start > 0:
                return values, vectors
            first, first_vectors = real(0, 1)
            values = np.concatenate([first.astype(complex), values])
            if vectors is None or first_vectors is None:
                return values, None
            return values, np.concatenate([first_vectors.astype(complex), vectors])

        return solve


def deflated_half(
    state_names: tuple[str, ...],
    A0: FloatArray,
    A1: FloatArray,
    basis: FloatArray,
    null_vectors: FloatArray,
) -> DeflatedHalf | None:
    """The half-size form of the deflated pencil ``basis^T (A0 + qbar A1) basis`` of a
    model (``state_names``, ``A0``, ``A1``) with the exact form (:func:`complex_half`),
    whose structural zeros' directions ``null_vectors`` (orthonormal columns, the
    complement of ``basis``) come in (pitch, yaw) pairs; ``None`` otherwise.

    The moving roots of the real model are those of ``M = A + i B`` on the complex
    complement ``S`` of the null directions (``M`` maps into ``S`` for left null vectors,
    and kills them for right ones, as the real pencil does), and their conjugates.
    """
    found = complex_half(state_names, A0, A1)
    if found is None:
        return None
    pairs, (M0, M1) = found
    p, y = pairs.pitch, pairs.yaw
    n = len(state_names)
    m = basis.shape[1]
    if m % 2 or null_vectors.shape[1] != n - m:
        return None
    if null_vectors.shape[1]:
        # k real directions are k/2 complex ones exactly when their span is invariant
        # under the plane swap J (x_p, x_y) = (-x_y, x_p)
        complex_null = null_vectors[p] + 1j * null_vectors[y]
        u, sigma, _ = np.linalg.svd(complex_null, full_matrices=True)
        Qc = u[:, int(np.sum(sigma > INVARIANCE_TOL * sigma[0])) :]
    else:
        Qc = np.eye(n // 2, dtype=complex)
    if 2 * Qc.shape[1] != m:  # the null directions' complex rank is not half their number
        return None
    lift = (basis[p].T - 1j * basis[y].T) @ Qc / np.sqrt(2.0)
    H0 = Qc.conj().T @ M0 @ Qc
    H1 = Qc.conj().T @ M1 @ Qc
    return DeflatedHalf(H0=H0, H1=H1, lift=lift)


def model_half(model: ChannelModel, deflation: Deflation) -> DeflatedHalf | None:
    """:func:`deflated_half` of a spinning channel model and its deflation (``None`` for
    a model without spin: its two planes are not coupled, or not paired)."""
    if model.roll_rate == 0.0:
        return None
    return deflated_half(
        model.state_names, model.A0, model.A1, deflation.basis, deflation.null_vectors
    )


__all__ = [
    "INVARIANCE_TOL",
    "DeflatedHalf",
    "HalfPairs",
    "complex_half",
    "deflated_half",
    "full_roots",
    "model_half",
    "state_pairs",
]

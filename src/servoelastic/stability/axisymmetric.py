"""The half-size complex form of an axisymmetric spinning ``pitch_yaw`` model.

With the states paired as (pitch, yaw) twins (``alpha``/``beta``, ``q``/``r``,
``zeta_i``/``eta_i``, ``zeta_dot_i``/``eta_dot_i``, ``pitch_X``/``yaw_X``) the coupled model
of an axisymmetric vehicle whose two loops are the same reads::

    x_p' = A x_p - B x_y,        x_y' = B x_p + A x_y

(``A`` the plane's own terms, ``B`` the spin's cross terms, docs/spin.md, "Half-size
complex form"). In ``z = x_p + i x_y`` it is ``z' = (A + i B) z``: each root ``s`` of the
complex ``M = A + i B`` (half the states) is a root of the real model with eigenvector
``[u; -i u]`` (``u`` that of ``M``), and ``conj(s)`` is one with ``[conj(u); i conj(u)]``
(the roots of ``A - i B``). A complex eigen solve of half the size costs about 0.6 times the
real one (``benchmarks/bench_spin.py``).

The form is used only where it holds *exactly* (every entry equal, to the bit): a case
whose pitch and yaw loops differ (gains, sensor stations, compensators), a loop closed at
another gain than its twin's (the gain study, the margin rows of a varied gain) or a model
with a state without its twin falls back to the real solve (:func:`complex_half` returns
``None``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from servoelastic.vehicle import FloatArray

IntArray = NDArray[np.intp]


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


__all__ = ["HalfPairs", "complex_half", "full_roots", "state_pairs"]

"""The whirl-onset search of a spinning vehicle (:func:`whirl_onset`, docs/spin.md).

The growth rate of a bending mode's forward whirl is found on a grid of spin rates by one
batched eigen solve of the whole grid, then the first sign change is refined by Brent's
method. Where the model has the exact half-size complex form of an axisymmetric vehicle
(:mod:`servoelastic.stability.axisymmetric`: at every spin rate, since spin only adds
cross terms ``B``) the solves are of the complex ``A + i B``, half the states; otherwise
of the real model, as :func:`forward_whirl_root` does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from servoelastic.model.channel import ChannelModel
from servoelastic.stability.axisymmetric import HalfPairs, complex_half, full_roots
from servoelastic.vehicle import FloatArray

#: The whirl search covers spin rates up to this multiple of the mode's frequency.
WHIRL_SEARCH_FACTOR = 4.0

#: Grid points of the whirl search before the onset is refined by bisection.
WHIRL_SEARCH_POINTS = 161


@dataclass(frozen=True)
class WhirlOnset:
    """The spin rate at which one bending mode's forward whirl loses stability.

    Attributes
    ----------
    mode : str
        ``"bending-1"``, ...
    frequency : float
        The mode's free-free frequency, rad/s.
    dynamic_pressure : float
        Pa, at which the search ran.
    roll_rate : float or None
        rad/s (the case's sense); ``None`` when stable up to ``searched_to``.
    searched_to : float
        rad/s, the end of the search.
    """

    mode: str
    frequency: float
    dynamic_pressure: float
    roll_rate: float | None
    searched_to: float

    def to_dict(self) -> dict[str, object]:
        return {
            "branch": f"{self.mode} forward",
            "mode_frequency_hz": self.frequency / (2.0 * math.pi),
            "dynamic_pressure": self.dynamic_pressure,
            "roll_rate": self.roll_rate,
            "ratio_to_mode_frequency": None
            if self.roll_rate is None
            else abs(self.roll_rate) / self.frequency,
            "searched_to": self.searched_to,
        }


def forward_choice(
    values: NDArray[np.complex128],
    pitch_part: NDArray[np.complex128],
    yaw_part: NDArray[np.complex128],
    roll_rate: float,
) -> tuple[NDArray[np.complex128], NDArray[np.bool_]]:
    """Per matrix of a stack, the root (Im > 0) most concentrated in the forward whirl.

    Parameters
    ----------
    values : ndarray, shape (..., n)
        Roots, 1/s.
    pitch_part, yaw_part : ndarray, shape (..., n)
        The coordinate's pitch and yaw components of each root's unit eigenvector.
    roll_rate : float
        rad/s; only its sign is used (``>= 0``: the spin's sense is positive).

    Returns
    -------
    root : ndarray, shape (...)
        The chosen root (0 where there is none).
    found : ndarray of bool, shape (...)
        Whether any root has a positive imaginary part.
    """
    sign = -1j if roll_rate >= 0.0 else 1j
    forward = np.abs(pitch_part + sign * yaw_part)  # |a - i b| for p > 0
    weight = np.where(values.imag > 0.0, forward * np.abs(values), -1.0)
    best = np.argmax(weight, axis=-1)
    root = np.take_along_axis(values, best[..., None], axis=-1)[..., 0]
    found = np.any(values.imag > 0.0, axis=-1)
    return np.where(found, root, 0.0), found


def forward_whirl_root(
    A: FloatArray, pitch_index: int, yaw_index: int, roll_rate: float
) -> complex | None:
    """The root of ``A`` (Im > 0) most concentrated in the forward whirl of one coordinate.

    ``pitch_index``/``yaw_index`` are the coordinate's states in the two planes (for a
    bending mode ``zeta_i`` and ``eta_i``); the weight of a root is the forward component
    ``|a - i b|`` of its unit eigenvector (``|a + i b|`` for ``p < 0``) times ``|s|``.
    """
    values, vectors = np.linalg.eig(A)
    vectors = vectors / np.linalg.norm(vectors, axis=0)
    root, found = forward_choice(values, vectors[pitch_index], vectors[yaw_index], roll_rate)
    return complex(root) if bool(found) else None


class _Growth:
    """The forward whirl's growth rate (1/s) of one mode at spin speeds ``|p|`` (rad/s)."""

    def __init__(
        self, model: ChannelModel, spin_part: FloatArray, roll_rate: float, mode: int, q: float
    ) -> None:
        names = model.state_names
        self.i_p, self.i_y = names.index(f"zeta_{mode}"), names.index(f"eta_{mode}")
        n_air = spin_part.shape[0]
        unit = np.zeros_like(model.A0)
        unit[:n_air, :n_air] = spin_part / roll_rate
        self.base = model.state_matrix(q) - roll_rate * unit
        self.unit = unit
        self.sign = 1.0 if roll_rate > 0.0 else -1.0
        self.half: tuple[HalfPairs, list[NDArray[np.complex128]]] | None = complex_half(
            names, self.base, unit
        )
        self.k = -1
        if self.half is not None:
            pairs = self.half[0]
            k = np.flatnonzero(pairs.pitch == self.i_p)
            if k.size != 1 or pairs.yaw[k[0]] != self.i_y:
                self.half = None
            else:
                self.k = int(k[0])

    def __call__(self, speeds: FloatArray) -> FloatArray:
        p = self.sign * np.asarray(speeds, dtype=float)
        if self.half is not None:
            base, unit = self.half[1]
            values, u = np.linalg.eig(base[None] + p[:, None, None] * unit[None])
            u = u / np.linalg.norm(u, axis=-2, keepdims=True)
            # the roots s of A + iB have (pitch, yaw) = (u, -iu); conj(s): (conj u, i conj u);
            # the full vectors' common 1/sqrt(2) is left out: it does not change the choice
            a = u[:, self.k, :]
            pitch = np.concatenate([a, a.conj()], axis=-1)
            yaw = np.concatenate([-1j * a, 1j * a.conj()], axis=-1)
            values = full_roots(values)
        else:
            values, vectors = np.linalg.eig(self.base[None] + p[:, None, None] * self.unit[None])
            vectors = vectors / np.linalg.norm(vectors, axis=-2, keepdims=True)
            pitch, yaw = vectors[:, self.i_p, :], vectors[:, self.i_y, :]
        root, found = forward_choice(values.astype(complex), pitch, yaw, self.sign)
        return np.where(found, root.real, -math.inf)


def whirl_onset(
    model: ChannelModel,
    spin_part: FloatArray,
    roll_rate: float,
    mode: int,
    frequency: float,
    dynamic_pressure: float,
) -> WhirlOnset:
    """The smallest spin rate (sense of ``roll_rate``) destabilising a mode's forward whirl.

    Parameters
    ----------
    model : ChannelModel
        The ``pitch_yaw`` channel built at ``roll_rate``.
    spin_part : ndarray
        Its airframe's spin terms at ``roll_rate``
        (:func:`servoelastic.model.pitch_yaw.spin_coupling`): linear in the spin, so
        ``A0(p) = A0 + (p / roll_rate - 1) * spin_part`` (embedded in the first rows).
    roll_rate : float
        rad/s, non-zero.
    mode : int
        Bending mode number (1-based); states ``zeta_mode`` and ``eta_mode``.
    frequency : float
        The mode's frequency, rad/s (the search runs to ``WHIRL_SEARCH_FACTOR`` times it).
    dynamic_pressure : float
        Pa.

    Notes
    -----
    The growth rate is evaluated on :data:`WHIRL_SEARCH_POINTS` speeds from 0 to the end
    of the search in one batched solve; the first sign change is refined by
    ``scipy.optimize.brentq`` to ``1e-9`` of the search range.
    """
    from scipy.optimize import brentq

    growth = _Growth(model, spin_part, roll_rate, mode, dynamic_pressure)
    top = WHIRL_SEARCH_FACTOR * frequency
    grid = np.linspace(0.0, top, WHIRL_SEARCH_POINTS)
    values = growth(grid)
    onset = None
    if values[0] >= 0.0:
        onset = 0.0
    else:
        rising = np.flatnonzero((values[:-1] < 0.0) & (values[1:] >= 0.0))
        if rising.size:
            k = int(rising[0]) + 1

            def scalar(speed: float) -> float:
                return float(growth(np.array([speed]))[0])

            onset = growth.sign * float(brentq(scalar, grid[k - 1], grid[k], xtol=1e-9 * top))
    return WhirlOnset(f"bending-{mode}", float(frequency), float(dynamic_pressure), onset, top)


__all__ = [
    "WHIRL_SEARCH_FACTOR",
    "WHIRL_SEARCH_POINTS",
    "WhirlOnset",
    "forward_choice",
    "forward_whirl_root",
    "whirl_onset",
]

"""Sign changes of tracked branches: where a real part crosses the neutral band.

A *sign change* of a branch is a grid interval ``[q_a, q_b]`` over which its real part goes
from one side of the neutral band (:data:`.structural.ZERO_RTOL`) to the other, skipping
points inside the band; :mod:`.crossings` refines each.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from servoelastic.vehicle import FloatArray


@dataclass(frozen=True)
class SignChange:
    """A branch's real part changing side of the neutral band between two grid points."""

    branch: int
    start: int  # grid index of the last point on the old side (or in the band)
    stop: int  # grid index of the first point on the new side
    onset: bool


def sign_changes(
    roots: NDArray[np.complex128],
    zero_tolerance: FloatArray,
    skip: NDArray[np.bool_],
    from_start: bool = True,
) -> list[SignChange]:
    """Every sign change of every non-skipped branch, by branch then grid index.

    ``roots`` (nq, n), ``zero_tolerance`` (nq,), ``skip`` (n,) (structural branches);
    ``from_start``: count a branch leaving the neutral band it starts in into the right
    half plane (true at the start of the range, not inside a sub-grid).
    """
    side = _sides(roots, zero_tolerance)
    side[:, skip] = 0
    # walk the points off the neutral band, branch by branch, all at once
    branch, index = np.nonzero(side.T)
    if branch.size == 0:
        return []
    sign = side.T[branch, index]
    same_branch = branch[1:] == branch[:-1]
    flips = np.flatnonzero(same_branch & (sign[1:] != sign[:-1]))
    first = np.flatnonzero(np.concatenate([[True], ~same_branch]))
    leaves = first[(index[first] > 0) & (sign[first] > 0)] if from_start else first[:0]
    found = [
        SignChange(int(branch[i]), int(index[i]), int(index[i + 1]), bool(sign[i + 1] > 0))
        for i in flips
    ]
    # a branch that leaves the neutral band it started in, into the right half plane
    found += [SignChange(int(branch[i]), int(index[i]) - 1, int(index[i]), True) for i in leaves]
    return sorted(found, key=lambda c: (c.branch, c.start))


def _sides(roots: np.ndarray, zero_tolerance: np.ndarray) -> NDArray[np.int8]:
    tol = zero_tolerance[..., None]
    return np.asarray(np.where(roots.real > tol, 1, np.where(roots.real < -tol, -1, 0)), np.int8)


__all__ = ["SignChange", "sign_changes"]

"""Batched, tracked, labelled eigenvalue sweep of ``A0 + qbar*A1`` over a dynamic-pressure grid."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.typing import NDArray
from scipy.optimize import linear_sum_assignment

from servoelastic.model.channel import ChannelModel
from servoelastic.stability import blas
from servoelastic.stability.axisymmetric import DeflatedHalf, model_half
from servoelastic.stability.names import CONJ_SUFFIX, mode_name
from servoelastic.stability.structural import Deflation, deflate_structural, zero_tolerance
from servoelastic.stability.tracking import track_in_blocks
from servoelastic.stability.whirl import RIGID_WHIRL_NAMES, WHIRL_CONTRAST, mode_family, whirl_names
from servoelastic.vehicle import FloatArray

ComplexArray = NDArray[np.complex128]
BoolArray = NDArray[np.bool_]

#: Bytes of one block of a sweep: its eigenvectors (``points x m x m`` complex), or its
#: stacked matrices without eigenvectors. A grid that fits is solved and tracked at once
#: (809 points at 18 states); a longer one streams through in blocks
#: (:func:`.tracking.track_in_blocks`), so the eigenvectors of the whole grid are never
#: held (6,401 points at 66 states would be 446 MB). The tracking's temporaries are a few
#: times one block (``benchmarks/bench_memory.py --stages``, docs/performance.md).
TRACK_BYTES = 4 * 2**20


@dataclass(frozen=True)
class RootSweep:
    """The roots of one channel over a dynamic-pressure grid, tracked branch by branch.

    Attributes
    ----------
    channel : str
        Channel name (``pitch``, ``yaw``, ``roll``).
    gain : float or None
        Loop gain the sweep was made at (``None`` for a channel without a loop).
    dynamic_pressure : ndarray, shape (nq,)
        The grid, Pa, ascending.
    roots : ndarray, shape (nq, n), complex
        Eigenvalues, 1/s; column ``j`` is branch ``j`` followed continuously along the grid.
    branch_labels : tuple of str, length n
        Unique branch names, from the mode each branch starts from at the first grid point
        (its eigenvector's largest participation among the model's ``state_labels``). A
        complex pair is ``"bending-1"`` (the member with positive imaginary part at the
        first grid point) and ``"bending-1 (conj)"``; a second root or pair with the same
        label is ``"actuator #2"`` (see :func:`branch_names` for the order). In a spinning
        ``pitch_yaw`` channel the two whirls of a mode are named by their sense instead
        (``"bending-1 forward"``, ``"bending-1 backward"``; the rigid pair ``"nutation"``,
        ``"precession"``) where the eigenvectors tell it (:func:`whirl_names`).
    structural : ndarray of bool, shape (n,)
        Structural zero roots (docs/theory.md, "Structural zero roots"): found exactly by deflation
        (their roots
        are stored as exact zeros) or, as a backstop, branches with ``|lambda|`` inside
        :attr:`zero_tolerance` at every grid point. Never reported as instabilities.
    zero_tolerance : ndarray, shape (nq,)
        The band ``|Re lambda| <= zero_tolerance`` (1/s) in which a root counts as neutral
        (see :data:`servoelastic.stability.structural.ZERO_RTOL`).
    """

    channel: str
    gain: float | None
    dynamic_pressure: FloatArray
    roots: ComplexArray
    branch_labels: tuple[str, ...]
    structural: BoolArray
    zero_tolerance: FloatArray

    @property
    def frequency_hz(self) -> FloatArray:
        """``|Im lambda| / 2 pi``, Hz, shape (nq, n)."""
        return np.abs(self.roots.imag) / (2.0 * np.pi)

    @property
    def damping_ratio(self) -> FloatArray:
        """``-Re lambda / |lambda|`` (0 at an exact zero root), shape (nq, n)."""
        magnitude = np.abs(self.roots)
        safe = np.where(magnitude > 0.0, magnitude, 1.0)
        return np.where(magnitude > 0.0, -self.roots.real / safe, 0.0)

    @property
    def n_branches(self) -> int:
        """Number of branches (the model's state count)."""
        return int(self.roots.shape[1])

    def branch(self, label: str) -> ComplexArray:
        """The roots of one branch along the grid, 1/s, shape (nq,)."""
        return self.roots[:, self.branch_labels.index(label)]

    @property
    def growing_at_start(self) -> BoolArray:
        """Branches already unstable at the first grid point, shape (n,): real part above
        the neutral band, ``Re lambda > zero_tolerance[0]`` (1/s), structural zeros excluded.

        Such a root is in the right half plane before the range begins, so no crossing
        inside the range shows it (docs/stability.md, "Unstable from the start").
        """
        return np.asarray((self.roots[0].real > self.zero_tolerance[0]) & ~self.structural)

    @property
    def unstable_at_start(self) -> tuple[str, ...]:
        """The names of the branches in :attr:`growing_at_start`, each pair once (its label
        without ``" (conj)"``, as :class:`~.crossings.Instability` names it), in branch
        order; empty when every root starts stable or neutral."""
        names = [label.removesuffix(CONJ_SUFFIX) for label in self.branch_labels]
        grows = self.growing_at_start.tolist()
        return tuple(dict.fromkeys(n for n, g in zip(names, grows, strict=True) if g))


def sweep_roots(
    model: ChannelModel, dynamic_pressure: FloatArray, half_size: bool = False
) -> RootSweep:
    """Eigenvalues of ``A0 + qbar*A1`` on a grid, tracked and labelled.

    Parameters
    ----------
    model : ChannelModel
        The channel (closed at its nominal gain when it has a loop).
    dynamic_pressure : array_like, shape (nq,)
        Ascending grid, Pa (``nq >= 2``).
    half_size : bool
        Solve every point but the first in the half-size complex form of an axisymmetric
        spinning model where it holds exactly (:func:`.axisymmetric.deflated_half`; 0.72-0.74
        of the real sweep's CPU, ``benchmarks/bench_spin.py``): roots equal to round-off,
        not to the bit, so sweeps compared bit for bit must agree on it. Without the form,
        ignored.

    Returns
    -------
    RootSweep

    Notes
    -----
    Structural zero roots are removed exactly first (:mod:`.structural`); the remaining
    pencil is stacked over the grid and solved by batched ``np.linalg.eig`` calls, in blocks
    of at most :data:`TRACK_BYTES` of eigenvectors (BLAS limited to one thread: small
    matrices gain nothing from threads and the cores are shared); roots are tracked by
    :func:`.tracking.track_in_blocks` (eigenvalue distance, prediction and eigenvector
    correlation; only one block's eigenvectors held at a time) and labelled from the modal
    participation factors at the first grid point.
    """
    q = _grid(dynamic_pressure)
    with blas.one_thread():
        deflation = deflate_structural(model.A0, model.A1)
        half = model_half(model, deflation) if half_size else None
        roots, first_vectors = tracked_roots(deflation, q, with_vectors=True, half=half)
    full, structural, tol = with_structural(roots, deflation.n_structural)
    labels = _labels(deflation, q, full, first_vectors, structural, model)
    return RootSweep(
        channel=model.channel,
        gain=None if model.loop is None else float(model.loop.gain),
        dynamic_pressure=q,
        roots=full,
        branch_labels=labels,
        structural=structural,
        zero_tolerance=tol,
    )


def start_labels(
    deflation: Deflation,
    q: FloatArray,
    roots: ComplexArray,
    structural: BoolArray,
    model: ChannelModel,
) -> tuple[str, ...]:
    """Branch names (as :func:`sweep_roots` gives them) for tracked roots ``roots``
    (nq, n, structural zeros last) of ``model`` (its state labels and names, its roll
    rate) computed without eigenvectors: the eigenvectors at the first point are computed
    here and matched to the branches."""
    m = deflation.A0.shape[0]
    first = np.zeros((0, 0), dtype=complex)
    if m:
        values, vectors = np.linalg.eig(deflation.A0 + q[0] * deflation.A1)
        rows, cols = linear_sum_assignment(np.abs(roots[0, :m][:, None] - values[None, :]))
        first = np.asarray(vectors, dtype=complex)[:, cols[np.argsort(rows)]]
    return _labels(deflation, q, roots, first, structural, model)


def _labels(
    deflation: Deflation,
    q: FloatArray,
    roots: ComplexArray,
    first_vectors: ComplexArray,
    structural: BoolArray,
    model: ChannelModel,
) -> tuple[str, ...]:
    m = deflation.A0.shape[0]
    state_labels = model.state_labels
    moving_labels: list[str] = []
    full_vectors = np.zeros((len(state_labels), 0), dtype=complex)
    if m:
        # participation at the first point, in full state coordinates (x = Q y: the
        # deflated directions carry no part of a moving root's eigenvector to first order)
        first_matrix = deflation.A0 + q[0] * deflation.A1
        left = deflation.basis @ _left_vectors(first_matrix, roots[0, :m])
        full_vectors = deflation.basis @ first_vectors
        moving_labels = _participation_labels(full_vectors, state_labels, left)
    null_labels = _participation_labels(deflation.null_vectors, state_labels)
    names = branch_names(roots[0], [*moving_labels, *null_labels], roots[1], structural)
    if model.roll_rate == 0.0:
        return names
    return whirl_names(names, roots[0], full_vectors, structural, model)


def tracked_roots(
    deflation: Deflation, q: FloatArray, with_vectors: bool, half: DeflatedHalf | None = None
) -> tuple[ComplexArray, ComplexArray]:
    """Tracked roots of the deflated pencil on the grid ``q`` (nq, m), and the eigenvectors
    (m, m) at the first point in branch order (empty without ``with_vectors``).

    The pencil is stacked over the grid and solved by batched LAPACK calls, in blocks of at
    most :data:`TRACK_BYTES`; without eigenvectors the tracking uses eigenvalue distance
    only (the cheap path of gain studies). With ``half`` (the pencil's half-size complex
    form, :func:`.axisymmetric.deflated_half`) every point but the first is solved in that
    form, and with eigenvectors each branch is tracked on it after the first step; the first
    is solved as without it, so the branch order and the first point's roots and
    eigenvectors are the real solve's, to the bit.
    """
    m = deflation.A0.shape[0]
    if m == 0:  # every root structural
        return np.zeros((q.size, 0), dtype=complex), np.zeros((0, 0), dtype=complex)

    def solve(start: int, stop: int) -> tuple[ComplexArray, ComplexArray | None]:
        stack = q[start:stop, None, None] * deflation.A1[None]
        stack += deflation.A0[None]
        if with_vectors:
            raw_values, raw_vectors = np.linalg.eig(stack)
            # numpy returns real arrays when every root of the stack is real
            return raw_values.astype(complex), raw_vectors.astype(complex)
        return np.linalg.eigvals(stack).astype(complex), None

    if half is not None and with_vectors:  # each branch on the form (DeflatedHalf.tracked)
        return half.tracked(q, solve, block_points(m, True))
    # blocks of bounded bytes: the eigenvectors of one block only, never of the whole grid
    solver = solve if half is None else half.after_first(solve, q, with_vectors)
    roots, first = track_in_blocks(solver, q.size, block_points(m, with_vectors))
    if first is None:
        first = np.zeros((0, 0), dtype=complex)
    return roots, first


def block_points(m: int, with_vectors: bool) -> int:
    """Grid points per block of a sweep of ``m`` deflated states: :data:`TRACK_BYTES` of
    eigenvectors (``with_vectors``) or of stacked matrices, at least 3."""
    per_point = max(m, 1) ** 2 * (16 if with_vectors else 8)
    return max(TRACK_BYTES // per_point, 3)


def with_structural(
    roots: ComplexArray, n_structural: int
) -> tuple[ComplexArray, BoolArray, FloatArray]:
    """Append the deflated structural zeros as exact-zero branches; flag them, and any
    branch that stays inside the zero band everywhere; return the band too."""
    full = np.hstack([roots, np.zeros((roots.shape[0], n_structural), dtype=complex)])
    tol = zero_tolerance(full)
    structural = np.all(np.abs(full) <= tol[:, None], axis=0)
    structural[full.shape[1] - n_structural :] = True
    return full, structural, tol


def thinned_grid(grid: FloatArray, max_points: int) -> FloatArray:
    """``grid`` itself when it has at most ``max_points`` points, else every k-th point
    (the first and the last kept, ``k`` the smallest step that fits): a bounded grid for
    studies whose cost grows with the grid but whose crossings are refined anyway."""
    q = np.asarray(grid, dtype=float)
    if q.size <= max_points:
        return q
    k = -(-(q.size - 1) // max(max_points - 1, 1))  # ceil
    thin = q[::k]
    return thin if thin[-1] == q[-1] else np.append(thin, q[-1])


def _grid(dynamic_pressure: FloatArray) -> FloatArray:
    q = np.asarray(dynamic_pressure, dtype=float).ravel()
    if q.size < 2 or not np.all(np.isfinite(q)) or np.any(np.diff(q) <= 0.0):
        raise ValueError("dynamic_pressure must be a finite ascending grid of >= 2 points (Pa)")
    return q


def _participation_labels(
    vectors: np.ndarray, state_labels: tuple[str, ...], left: np.ndarray | None = None
) -> list[str]:
    """The state label with the largest participation in each column of ``vectors``.

    With ``left`` (matching left eigenvectors, columns) the participation of state ``i`` in
    mode ``k`` is the modal participation factor ``|l_ik r_ik|`` (normalised per mode),
    independent of the states' units: a sensor state driven by a bending mode does not
    outweigh the modal coordinate, since the sensor does not act back on the mode. Without
    it, or where it vanishes, the share of ``|r_ik|^2``.
    """
    if vectors.shape[1] == 0:
        return []
    groups = sorted(set(state_labels))
    member = np.array([[lab == g for lab in state_labels] for g in groups], dtype=float)
    weight = np.abs(vectors) ** 2
    if left is not None:
        factors = np.abs(vectors * left.conj())
        usable = np.all(np.isfinite(factors), axis=0) & (np.sum(factors, axis=0) > 0)
        weight[:, usable] = factors[:, usable]
    share = member @ (weight / np.sum(weight, axis=0))
    return [groups[int(i)] for i in np.argmax(share, axis=0)]


def _left_vectors(matrix: np.ndarray, roots: np.ndarray) -> np.ndarray:
    """Unit left eigenvectors of ``matrix`` for ``roots`` (columns, in that order).

    Each is matched to its root by the Hungarian algorithm on eigenvalue distance; unlike
    ``inv(right)`` this stays defined for a defective root (the rigid-body pair at
    ``qbar = 0``), where it is only orthogonal to its right vector.
    """
    values, left = scipy.linalg.eig(matrix, left=True, right=False)
    rows, cols = linear_sum_assignment(np.abs(roots[:, None] - values[None, :]))
    out = np.empty_like(left, dtype=complex)
    out[:, rows] = left[:, cols]
    return out


def branch_names(
    first_roots: np.ndarray,
    labels: list[str],
    next_roots: np.ndarray | None = None,
    structural: np.ndarray | None = None,
) -> tuple[str, ...]:
    """Unique branch names from each root's mode label at the first grid point.

    Roots of one label are grouped into units (a complex pair, or a real root) ordered by
    ascending ``|Im|`` then descending real part, structural zeros last; the first unit
    keeps the bare label, the k-th gets ``"label #k"``; the negative-imaginary member of a
    pair gets ``" (conj)"``.

    Roots of one label that coincide at the first point (the rigid-body double zero at
    ``qbar = 0``) cannot be told apart there; they are classified and ordered by where they
    are at the next point (``next_roots``) instead, so that the pair they become is named
    ``"rigid"``/``"rigid (conj)"``, or of two real roots the one moving right is
    ``"rigid"``, whatever the round-off at the first point.
    """
    names = [""] * len(labels)
    tol = zero_tolerance(first_roots[None, :])[0]
    ref = np.array(first_roots, dtype=complex)
    if next_roots is not None:
        tol_next = zero_tolerance(next_roots[None, :])[0]
        for i in range(ref.size):
            tied = [
                j
                for j in range(ref.size)
                if j != i
                and labels[j] == labels[i]
                and abs(first_roots[j] - first_roots[i]) <= 10 * tol
            ]
            if tied:
                ref[i] = next_roots[i]
        tol = max(tol, tol_next)
    for label in dict.fromkeys(labels):
        idx = [i for i, lab in enumerate(labels) if lab == label]
        upper = [i for i in idx if ref[i].imag > tol]
        lower = [i for i in idx if ref[i].imag < -tol]
        real = [i for i in idx if abs(ref[i].imag) <= tol]
        units: list[tuple[int, int | None]] = [(i, None) for i in real]
        free = list(lower)
        for i in upper:
            if free:
                j = min(free, key=lambda m: abs(ref[m] - np.conj(ref[i])))
                free.remove(j)
                units.append((i, j))
            else:
                units.append((i, None))
        units.extend((j, None) for j in free)
        last = np.zeros(ref.size, dtype=bool) if structural is None else structural
        units.sort(key=lambda u: (bool(last[u[0]]), abs(ref[u[0]].imag), -ref[u[0]].real))
        for k, (i, partner) in enumerate(units):
            base = label if k == 0 else f"{label} #{k + 1}"
            names[i] = base if ref[i].imag >= -tol else base + CONJ_SUFFIX
            if partner is not None:
                names[partner] = base + CONJ_SUFFIX
    return tuple(names)


__all__ = [
    "CONJ_SUFFIX",
    "RIGID_WHIRL_NAMES",
    "TRACK_BYTES",
    "WHIRL_CONTRAST",
    "RootSweep",
    "block_points",
    "branch_names",
    "mode_family",
    "mode_name",
    "start_labels",
    "sweep_roots",
    "thinned_grid",
    "tracked_roots",
    "whirl_names",
    "with_structural",
]

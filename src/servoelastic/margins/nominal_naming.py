"""The nominal sweep that names a margin study's phase rows, computed once per channel.

A phase row at ``qbar`` is named by the nominal closed loop's sweep along the naming path
``grid[grid < qbar]`` then ``qbar`` (:func:`~servoelastic.margins.crossing_roots.naming_path`).
The paths of a study's rows share the grid's points: their eigenproblems are the same, only
the last point differs. :class:`NominalRoots` solves the grid's deflated eigenproblems once
(one batched ``np.linalg.eig``); :meth:`NominalRoots.sweep_to` then adds the row's own point
and tracks and labels the path as :func:`~servoelastic.stability.sweep.sweep_roots` does.

Why not one sweep of the whole grid read at the row: the tracker's corrector passes look at
the branch's last two points, so the branch order at ``qbar`` depends on the path ending
there; and ``sweep_roots`` orders coincident roots at the first point by the path's second
point, and flags as structural a branch inside the zero band along the whole path. So the
grid is tracked once (:meth:`NominalRoots.on_grid`); a row's path takes the grid's tracked
roots up to its last grid point (tracking is causal: a prefix of the grid is tracked as the
grid is) and adds its own point by one more tracking step from the last two, exactly as
:func:`~servoelastic.stability.tracking.track_in_blocks` continues across the seam of two
blocks; the structural flags and the names are then computed on the path itself. Every name
is the one ``sweep_roots(model, path)`` gives (``tests/unit/test_margins_nominal_naming.py``),
and a row costs one eigenproblem and one step instead of a tracked sweep of its path.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from servoelastic.model.channel import ChannelModel
from servoelastic.stability.structural import Deflation, deflate_structural
from servoelastic.stability.sweep import (
    RootSweep,
    _labels,
    block_points,
    sweep_roots,
    with_structural,
)
from servoelastic.stability.tracking import track, track_in_blocks
from servoelastic.vehicle import FloatArray


@dataclass(frozen=True)
class NominalRoots:
    """Eigenpairs of the nominal closed loop's deflated pencil on the naming grid.

    Attributes
    ----------
    model : ChannelModel
        The channel at its nominal gain.
    grid : ndarray, shape (nq,)
        Naming grid, Pa, ascending.
    deflation : Deflation
        The structural deflation of ``model``'s pencil.
    values : ndarray, shape (nq, m), complex
        Eigenvalues (1/s) of ``deflation.A0 + qbar*deflation.A1`` at each grid point, in
        LAPACK's order.
    vectors : ndarray, shape (nq, m, m), complex
        The matching unit eigenvectors (columns).
    order : ndarray, shape (nq, m), int
        The branch order on the grid as ``sweep_roots`` tracks it: branch ``j`` at point
        ``k`` is ``values[k, order[k, j]]``.
    """

    model: ChannelModel
    grid: FloatArray
    deflation: Deflation
    values: np.ndarray
    vectors: np.ndarray
    order: np.ndarray
    #: the names of :meth:`sweep_to`'s paths, by what they are read from (see
    #: :meth:`_labels`): the paths of a study's rows share their first two points
    _names: dict[tuple[bytes, ...], tuple[str, ...]] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    @classmethod
    def on_grid(cls, model: ChannelModel, grid: FloatArray) -> NominalRoots:
        """Solve the deflated eigenproblems of ``model`` on ``grid`` (Pa) once, and track
        them along it in the blocks ``sweep_roots`` uses."""
        q = np.unique(np.asarray(grid, dtype=float))
        deflation = deflate_structural(model.A0, model.A1)
        values, vectors = _eig(deflation, q)
        m = deflation.A0.shape[0]
        order = np.zeros((q.size, m), dtype=np.intp)
        if m and q.size >= 2:
            pieces: list[np.ndarray] = []
            track_in_blocks(
                lambda a, b: (values[a:b], vectors[a:b]), q.size, block_points(m, True), pieces
            )
            order = np.concatenate(pieces)
        return cls(model, q, deflation, values, vectors, order)

    def holds(self, model: ChannelModel, grid: FloatArray) -> bool:
        """Whether these are the eigenpairs ``on_grid(model, grid)`` solves: the same model
        object (its names and labels too, not only its matrices) and the same grid."""
        q = np.unique(np.asarray(grid, dtype=float))
        return model is self.model and np.array_equal(q, self.grid)

    def sweep(self) -> RootSweep:
        """``sweep_roots(self.model, self.grid)``, from the eigenpairs solved here: the same
        eigenproblems, tracked in the same blocks, so the same numbers and names
        (``tests/unit/test_margins_nominal_sweep.py``). A run whose sweep grid is its naming
        grid solves its channel once for both
        (:func:`servoelastic.analysis.channel.run_channel`)."""
        m = self.deflation.A0.shape[0]
        if m == 0 or self.grid.size < 2:
            return sweep_roots(self.model, self.grid)
        moving = np.take_along_axis(self.values, self.order, -1)
        first = self.vectors[0][:, self.order[0]]
        roots, structural, tol = with_structural(moving, self.deflation.n_structural)
        labels = _labels(self.deflation, self.grid, roots, first, structural, self.model)
        return self._sweep(self.grid, roots, labels, structural, tol)

    def _sweep(
        self,
        path: FloatArray,
        roots: np.ndarray,
        labels: tuple[str, ...],
        structural: np.ndarray,
        tol: np.ndarray,
    ) -> RootSweep:
        loop = self.model.loop
        return RootSweep(
            channel=self.model.channel,
            gain=None if loop is None else float(loop.gain),
            dynamic_pressure=path,
            roots=roots,
            branch_labels=labels,
            structural=structural,
            zero_tolerance=tol,
        )

    def sweep_to(self, path: FloatArray) -> RootSweep:
        """``sweep_roots(self.model, path)`` for a naming path: grid points then one more.

        Paths that are not the grid's first points (two or more) followed by one point are
        swept directly.
        """
        path = np.asarray(path, dtype=float)
        below = path[:-1]
        k = below.size
        m = self.deflation.A0.shape[0]
        if k < 2 or m == 0 or k > self.grid.size or not np.array_equal(below, self.grid[:k]):
            return sweep_roots(self.model, path)
        last_values, last_vectors = _eig(self.deflation, path[-1:])
        # the grid's last two points of the path in branch order, then the row's point
        order = self.order[k - 2 : k]
        values = np.concatenate(
            [np.take_along_axis(self.values[k - 2 : k], order, -1), last_values]
        )
        vectors = np.concatenate(
            [np.take_along_axis(self.vectors[k - 2 : k], order[:, None, :], -1), last_vectors]
        )
        step = track(values, vectors, ordered_start=True)[-1]
        moving = np.concatenate(
            [np.take_along_axis(self.values[:k], self.order[:k], -1), values[-1:, step]]
        )
        roots, structural, tol = with_structural(moving, self.deflation.n_structural)
        return self._sweep(path, roots, self._labels(path, roots, structural), structural, tol)

    def _labels(
        self, path: FloatArray, roots: np.ndarray, structural: np.ndarray
    ) -> tuple[str, ...]:
        """``sweep._labels`` of a path of this model: its names are read from the path's
        first point (Pa), the roots (1/s) at its first two points, the structural flags and
        the first point's eigenvectors (the grid's, the same for every path here); a path
        whose four are the same bits as an earlier one's has its names."""
        key = (
            np.float64(path[0]).tobytes(),
            roots[0].tobytes(),
            roots[1].tobytes(),
            np.asarray(structural, dtype=bool).tobytes(),
        )
        if key not in self._names:
            first = self.vectors[0][:, self.order[0]]
            self._names[key] = _labels(self.deflation, path, roots, first, structural, self.model)
        return self._names[key]


def _eig(deflation: Deflation, q: FloatArray) -> tuple[np.ndarray, np.ndarray]:
    # as servoelastic.stability.sweep.tracked_roots computes them, so the names agree
    m = deflation.A0.shape[0]
    if m == 0:
        return np.zeros((q.size, 0), dtype=complex), np.zeros((q.size, 0, 0), dtype=complex)
    stack = deflation.A0[None] + q[:, None, None] * deflation.A1[None]
    raw_values, raw_vectors = np.linalg.eig(stack)
    return raw_values.astype(complex), raw_vectors.astype(complex)


__all__ = ["NominalRoots"]

"""Critical dynamic pressures versus loop gain (the paper's Fig. 4), batched over gains and grid."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from servoelastic.model.channel import ChannelModel
from servoelastic.stability import blas
from servoelastic.stability.crossings import Crossing
from servoelastic.stability.exact import EXACT_MAX_STATES
from servoelastic.stability.exact import lowest_onsets as exact_lowest_onsets
from servoelastic.stability.prefix_onsets import Onsets, lowest_onsets, prefix_onsets
from servoelastic.stability.structural import Deflation, deflate_structural
from servoelastic.stability.sweep import TRACK_BYTES, _grid, start_labels, with_structural
from servoelastic.stability.tracking import track_in_blocks
from servoelastic.vehicle import FloatArray

if TYPE_CHECKING:
    from servoelastic.stability.axisymmetric import DeflatedHalf

ProgressCallback = Callable[[int, int], None]


@dataclass(frozen=True)
class GainPoint:
    """Critical values at one gain; ``None`` where there is none in the range.

    Attributes
    ----------
    gain : float
    flutter_dynamic_pressure : float or None
        Lowest flutter onset, Pa.
    flutter_frequency_hz : float or None
        Its frequency, Hz.
    divergence_dynamic_pressure : float or None
        Lowest (free-flight) divergence onset, Pa.
    """

    gain: float
    flutter_dynamic_pressure: float | None
    flutter_frequency_hz: float | None
    divergence_dynamic_pressure: float | None

    def to_dict(self) -> dict[str, float | None]:
        """JSON-ready dict with the attribute names as keys."""
        return {
            "gain": self.gain,
            "flutter_dynamic_pressure": self.flutter_dynamic_pressure,
            "flutter_frequency_hz": self.flutter_frequency_hz,
            "divergence_dynamic_pressure": self.divergence_dynamic_pressure,
        }


@dataclass(frozen=True)
class GainStudy:
    """A gain study of one channel.

    Attributes
    ----------
    channel : str
    dynamic_pressure : ndarray, shape (nq,)
        The grid, Pa.
    points : tuple of GainPoint
        One per gain, in the order given.
    roots : ndarray, shape (ngain, nq, n), complex, or None
        Tracked roots per gain (only with ``keep_roots=True``); for each gain column ``j``
        is one continuous branch, named by ``branch_labels[gain][j]``.
    branch_labels : tuple of tuple of str, or None
        Per gain, the branch names of its columns (as :func:`.sweep.sweep_roots` names
        them at that gain). With ``branch_order`` given to :func:`gain_study`, every gain
        whose names are the same set has its columns in that order.
    """

    channel: str
    dynamic_pressure: FloatArray
    points: tuple[GainPoint, ...]
    roots: NDArray[np.complex128] | None = None
    branch_labels: tuple[tuple[str, ...], ...] | None = None

    @property
    def gains(self) -> FloatArray:
        """The gains, shape (ngain,)."""
        return np.array([p.gain for p in self.points], dtype=float)

    def to_dict(self) -> list[dict[str, float | None]]:
        """JSON-ready list of :meth:`GainPoint.to_dict`."""
        return [p.to_dict() for p in self.points]


def gain_study(
    model: ChannelModel,
    gains: Sequence[float] | FloatArray,
    dynamic_pressure: FloatArray,
    keep_roots: bool = False,
    progress: ProgressCallback | None = None,
    branch_order: Sequence[str] | None = None,
) -> GainStudy:
    """Lowest flutter onset, its frequency, and lowest divergence onset for each gain.

    Parameters
    ----------
    model : ChannelModel
        A channel with a loop (``model.loop`` not None).
    gains : sequence of float
        Loop gains (the loop's ``u = gain * (e + z)``).
    dynamic_pressure : array_like, shape (nq,)
        Ascending grid, Pa.
    keep_roots : bool
        Keep the tracked root cube (ngain, nq, n) in the result.
    progress : callable(done, total), optional
        Called after each gain, for a progress bar.
    branch_order : sequence of str, optional
        With ``keep_roots``: put each gain's columns in this order of branch names (e.g. the
        nominal sweep's ``branch_labels``) where the gain has the same names.

    Notes
    -----
    Per gain the structural zeros are deflated exactly. Without ``keep_roots``, a deflated
    pencil of at most :data:`.exact.EXACT_MAX_STATES` states gets its critical values from
    the exact pencils (:func:`.exact.lowest_onsets`: every crossing on ``[q[0], q[-1]]``,
    also one a grid would step over). Otherwise, for blocks of
    :data:`BLOCK` gains the whole (gain, qbar) grid is stacked into one batched
    ``np.linalg.eigvals`` call and tracked at once by eigenvalue distance (no
    eigenvectors: the cheap path); sign changes are found on all branches at once, and only
    the onset brackets that can still be the lowest are refined
    (:func:`.crossings.resolved_crossings`). Without ``keep_roots`` the grid is solved only
    as far up as the lowest onsets can lie (:func:`.prefix_onsets.prefix_onsets`: the
    same onsets, to the bit).
    """
    if model.loop is None:
        raise ValueError(f"channel {model.channel!r} has no control loop to vary the gain of")
    q = _grid(dynamic_pressure)
    values = np.asarray(gains, dtype=float).ravel()
    loop = model.loop
    loop_product = loop.B @ loop.C
    points: list[GainPoint] = []
    cube: list[NDArray[np.complex128]] = []
    names: list[tuple[str, ...]] = []
    with blas.one_thread():
        start = 0
        while start < values.size:
            if not keep_roots:
                gain = float(values[start])
                deflation = deflate_structural(loop.A0 + gain * loop_product, loop.A1)
                if deflation.A0.shape[0] <= EXACT_MAX_STATES:
                    points.append(_exact_point(gain, deflation, q))
                    start += 1
                    if progress is not None:
                        progress(start, values.size)
                    continue
            block = _next_block(loop.A0, loop_product, loop.A1, values, start, q.size)
            gains_of_block = values[start : start + len(block)]
            if not keep_roots:
                # only as far up the grid as the lowest onsets can lie (.prefix_onsets)
                for gain, (flutter, divergence) in zip(
                    gains_of_block, _block_onsets(block, q), strict=True
                ):
                    points.append(_point(float(gain), flutter, divergence))
            else:
                moving_block = _tracked_block(block, q)
                for deflation, moving, gain in zip(
                    block, moving_block, gains_of_block, strict=True
                ):
                    roots, structural, tol = with_structural(moving, deflation.n_structural)
                    flutter, divergence = lowest_onsets(deflation, q, roots, tol, structural)
                    points.append(_point(float(gain), flutter, divergence))
                    labels = start_labels(deflation, q, roots, structural, model)
                    if branch_order is not None and sorted(labels) == sorted(branch_order):
                        roots = roots[:, [labels.index(b) for b in branch_order]]
                        labels = tuple(branch_order)
                    cube.append(roots)
                    names.append(labels)
            start += len(block)
            if progress is not None:
                for done in range(start - len(block) + 1, start + 1):
                    progress(done, values.size)
    return GainStudy(
        channel=model.channel,
        dynamic_pressure=q,
        points=tuple(points),
        roots=np.stack(cube) if keep_roots and cube else None,
        branch_labels=tuple(names) if keep_roots else None,
    )


#: Most gains solved in one batched eigenvalue call.
BLOCK = 10

#: Bytes of one batched eigenvalue stack (gains x grid points x m x m, float64): blocks
#: hold fewer gains, and a single gain's grid is solved in slices, to stay below it, so a
#: large model on a fine grid streams through instead of stacking gigabytes.
STACK_BYTES = 32 * 2**20


def _next_block(
    A0: FloatArray,
    loop_product: FloatArray,
    A1: FloatArray,
    gains: FloatArray,
    start: int,
    points: int,
) -> list[Deflation]:
    """Deflated pencils of the next gains of one reduced size (the structural zeros can
    differ between gains, e.g. with the loop open): at most :data:`BLOCK`, and no more
    than fit ``points`` grid points in :data:`STACK_BYTES`."""
    block: list[Deflation] = []
    limit = BLOCK
    for gain in gains[start : start + BLOCK]:
        deflation = deflate_structural(A0 + gain * loop_product, A1)
        if block and deflation.A0.shape != block[0].A0.shape:
            break
        block.append(deflation)
        size = deflation.A0.shape[0]
        limit = min(BLOCK, max(1, STACK_BYTES // max(points * size * size * 8, 1)))
        if len(block) >= limit:
            break
    return block


def _tracked_block(block: list[Deflation], q: FloatArray) -> NDArray[np.complex128]:
    """Tracked roots (b, nq, m) of a block of deflated pencils of one size: batched
    ``eigvals`` calls and batched tracking, in slices of the grid of at most
    :data:`STACK_BYTES` and :data:`.sweep.TRACK_BYTES` (:func:`.tracking.track_in_blocks`)."""
    if block[0].A0.shape[0] == 0:  # every root structural
        return np.zeros((len(block), q.size, 0), dtype=complex)
    return track_in_blocks(*_block_solver(block, q))[0]


def _block_onsets(block: list[Deflation], q: FloatArray) -> list[Onsets]:
    """The lowest onsets of each pencil of ``block``: those of :func:`_tracked_block`'s
    roots, with the grid solved only as far as they can lie (:func:`.prefix_onsets`)."""
    if block[0].A0.shape[0] == 0:  # every root structural: no onset
        return [(None, None) for _ in block]
    solve, _, step = _block_solver(block, q)
    return prefix_onsets(block, q, solve, step)


def _block_solver(
    block: list[Deflation], q: FloatArray
) -> tuple[Callable[[int, int], tuple[NDArray[np.complex128], None]], int, int]:
    """The grid solver of a block (eigenvalues (b, points, m)), the grid size and the
    points per slice for :func:`.tracking.track_in_blocks`."""
    A0 = np.stack([d.A0 for d in block])[:, None]
    A1 = np.stack([d.A1 for d in block])[:, None]
    m = A0.shape[-1]
    # slices of both budgets: the stack, and the tracking's cost matrices of the same size
    step = max(3, min(STACK_BYTES, TRACK_BYTES) // (len(block) * m * m * 8))

    def solve(start: int, stop: int) -> tuple[NDArray[np.complex128], None]:
        stack = q[None, start:stop, None, None] * A1
        stack += A0
        return np.linalg.eigvals(stack).astype(complex), None

    return solve, q.size, step


def _exact_point(gain: float, deflation: Deflation, q: FloatArray) -> GainPoint:
    """The critical values at one gain from the exact pencils (:mod:`.exact`), over the
    grid's range ``[q[0], q[-1]]``: no sweep, and no crossing missed between grid points."""
    flutter, divergence = exact_lowest_onsets(deflation, float(q[0]), float(q[-1]))
    return GainPoint(
        gain=gain,
        flutter_dynamic_pressure=None if flutter is None else flutter.dynamic_pressure,
        flutter_frequency_hz=None if flutter is None else flutter.frequency / (2 * np.pi),
        divergence_dynamic_pressure=None if divergence is None else divergence.dynamic_pressure,
    )


def _point(gain: float, flutter: Crossing | None, divergence: Crossing | None) -> GainPoint:
    return GainPoint(
        gain=gain,
        flutter_dynamic_pressure=None if flutter is None else flutter.dynamic_pressure,
        flutter_frequency_hz=None if flutter is None else abs(flutter.root.imag) / (2 * np.pi),
        divergence_dynamic_pressure=None if divergence is None else divergence.dynamic_pressure,
    )


def swept_onsets(
    deflation: Deflation, q: FloatArray, half: DeflatedHalf | None = None
) -> tuple[Crossing | None, Crossing | None]:
    """The lowest flutter onset and lowest divergence onset of a deflated pencil on the
    grid ``q`` (Pa) by the gain study's sweep path: eigenvalues only (no eigenvectors),
    tracked by distance and prediction in blocks of bounded bytes, onsets refined.

    ``half``: the pencil's half-size complex form (a spinning axisymmetric channel at its
    own gains, :func:`.axisymmetric.model_half`), whose roots and their conjugates are the
    pencil's: the grid after its first point is solved on it, each eigenproblem of half
    the states (the first point on the real pencil, as :func:`.sweep.tracked_roots` does).
    """
    with blas.one_thread():
        if half is None or deflation.A0.shape[0] == 0:
            return _block_onsets([deflation], q)[0]
        real, _, step = _block_solver([deflation], q)

        def first(start: int, stop: int) -> tuple[NDArray[np.complex128], None]:
            return real(start, stop)[0][0], None

        halved = half.after_first(first, q, False)

        def solve(start: int, stop: int) -> tuple[NDArray[np.complex128], None]:
            return halved(start, stop)[0][None], None

        return prefix_onsets([deflation], q, solve, step)[0]


__all__ = ["GainPoint", "GainStudy", "ProgressCallback", "gain_study", "swept_onsets"]

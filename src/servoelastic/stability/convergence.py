"""Critical dynamic pressures versus the number of elastic modes kept (the paper's Table 2).

The elastic modes of pitch and yaw are bending modes, those of roll torsion modes: a roll
row carries its count in ``torsion_modes`` (``bending_modes`` is ``None``), a pitch or yaw
row in ``bending_modes`` (``torsion_modes`` is ``None``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from servoelastic.model.channel import ChannelModel
from servoelastic.stability.axisymmetric import model_half
from servoelastic.stability.exact import EXACT_MAX_STATES, lowest_onsets
from servoelastic.stability.gain_study import swept_onsets
from servoelastic.stability.restrained import restrained_divergence
from servoelastic.stability.structural import deflate_structural
from servoelastic.stability.sweep import _grid
from servoelastic.vehicle import FloatArray


@dataclass(frozen=True)
class ModeConvergenceRow:
    """Critical values with a given number of elastic modes; ``None`` where none in the range.

    Attributes
    ----------
    bending_modes : int or None
        Number of bending modes kept (pitch and yaw); ``None`` for roll.
    divergence_dynamic_pressure : float or None
        Lowest free-flight divergence onset, Pa.
    flutter_dynamic_pressure : float or None
        Lowest flutter onset, Pa.
    flutter_frequency_hz : float or None
        Its frequency, Hz.
    restrained_divergence_dynamic_pressure : float or None
        Restrained elastic divergence, Pa.
    torsion_modes : int or None
        Number of torsion modes kept (roll); ``None`` for pitch and yaw.
    """

    bending_modes: int | None
    divergence_dynamic_pressure: float | None
    flutter_dynamic_pressure: float | None
    flutter_frequency_hz: float | None
    restrained_divergence_dynamic_pressure: float | None = None
    torsion_modes: int | None = None

    @property
    def modes(self) -> int:
        """The number of elastic modes kept, whichever kind."""
        count = self.torsion_modes if self.bending_modes is None else self.bending_modes
        return 0 if count is None else count

    def to_dict(self) -> dict[str, float | int | None]:
        """JSON-ready dict with the attribute names as keys."""
        return {
            "bending_modes": self.bending_modes,
            "torsion_modes": self.torsion_modes,
            "divergence_dynamic_pressure": self.divergence_dynamic_pressure,
            "flutter_dynamic_pressure": self.flutter_dynamic_pressure,
            "flutter_frequency_hz": self.flutter_frequency_hz,
            "restrained_divergence_dynamic_pressure": self.restrained_divergence_dynamic_pressure,
        }


@dataclass(frozen=True)
class ModeConvergence:
    """One row per elastic-mode count, in the order asked."""

    channel: str
    rows: tuple[ModeConvergenceRow, ...]

    @property
    def mode_kind(self) -> str:
        """``"torsion"`` for roll, ``"bending"`` otherwise: the kind of mode counted."""
        return mode_kind(self.channel)

    def to_dict(self) -> list[dict[str, float | int | None]]:
        """JSON-ready list of rows."""
        return [r.to_dict() for r in self.rows]


def mode_convergence(
    build: Callable[[int], ChannelModel],
    counts: Sequence[int],
    dynamic_pressure: FloatArray,
    progress: Callable[[int, int], None] | None = None,
) -> ModeConvergence:
    """Sweep the channel built with each elastic-mode count and report its critical values.

    Parameters
    ----------
    build : callable(int) -> ChannelModel
        Makes the channel model with that many elastic modes (bending for pitch and yaw,
        torsion for roll; same gain, same everything else).
    counts : sequence of int
        Mode counts, e.g. ``range(1, N + 1)``.
    dynamic_pressure : array_like, shape (nq,)
        Ascending grid, Pa.
    progress : callable(done, total), optional
        Called after each count.
    """
    rows = []
    channel = ""
    for done, count in enumerate(counts, start=1):
        model = build(int(count))
        channel = model.channel
        divergence, flutter, frequency_hz = _critical(model, dynamic_pressure)
        torsion = mode_kind(channel) == "torsion"
        rows.append(
            ModeConvergenceRow(
                bending_modes=None if torsion else int(count),
                torsion_modes=int(count) if torsion else None,
                divergence_dynamic_pressure=divergence,
                flutter_dynamic_pressure=flutter,
                flutter_frequency_hz=frequency_hz,
                restrained_divergence_dynamic_pressure=restrained_divergence(model),
            )
        )
        if progress is not None:
            progress(done, len(counts))
    return ModeConvergence(channel=channel, rows=tuple(rows))


def mode_kind(channel: str) -> str:
    """The kind of elastic mode a channel's model carries: roll couples the torsion
    modes, pitch and yaw the bending modes."""
    return "torsion" if channel == "roll" else "bending"


def _critical(
    model: ChannelModel, dynamic_pressure: FloatArray
) -> tuple[float | None, float | None, float | None]:
    """Lowest divergence onset (Pa), lowest flutter onset (Pa) and its frequency (Hz) on
    the grid's range: from the exact pencils (:mod:`.exact`) up to
    :data:`.exact.EXACT_MAX_STATES` deflated states, from the gain study's sweep path
    (:func:`.gain_study.swept_onsets`, on the half-size complex form of a spinning
    axisymmetric channel: :func:`.axisymmetric.model_half`) beyond."""
    q = _grid(dynamic_pressure)
    deflation = deflate_structural(model.A0, model.A1)
    if deflation.A0.shape[0] <= EXACT_MAX_STATES:
        exact_flutter, exact_divergence = lowest_onsets(deflation, float(q[0]), float(q[-1]))
        return (
            None if exact_divergence is None else exact_divergence.dynamic_pressure,
            None if exact_flutter is None else exact_flutter.dynamic_pressure,
            None if exact_flutter is None else exact_flutter.frequency / (2 * np.pi),
        )
    # beyond it the gain study's sweep path: eigenvalues only, streamed in blocks (a
    # labelled sweep's eigenvectors cost time and memory the critical values do not need),
    # on the half-size complex form where a spinning channel has it
    flutter, divergence = swept_onsets(deflation, q, model_half(model, deflation))
    return (
        None if divergence is None else divergence.dynamic_pressure,
        None if flutter is None else flutter.dynamic_pressure,
        None if flutter is None else abs(flutter.root.imag) / (2 * np.pi),
    )


__all__ = ["ModeConvergence", "ModeConvergenceRow", "mode_convergence", "mode_kind"]

"""The lowest flutter and divergence onsets of one channel, without a tracked sweep.

A study needs only the lowest flutter onset (Pa, and its frequency) and the lowest
free-flight divergence onset (Pa) per channel on the grid's range, not the tracked roots,
branch names or every crossing that ``servoelastic run`` reports. Up to
:data:`servoelastic.stability.exact.EXACT_MAX_STATES` deflated states these come from the
exact pencils (:func:`servoelastic.stability.exact.lowest_onsets`: divergence from
``det(A0 + qbar A1) = 0``, flutter from the bialternate sum, each polished by Newton's
method), which find every crossing on ``[q_min, q_max]``, also one a grid would step over;
beyond that size the sweep is the cheaper way and is used, as ``run`` does. See
``docs/theory.md`` and ``docs/study.md`` (performance).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from servoelastic.model.channel import ChannelModel
from servoelastic.vehicle import FloatArray


@dataclass(frozen=True)
class Onsets:
    """The lowest onsets of one channel on a dynamic-pressure range.

    Attributes
    ----------
    flutter_dynamic_pressure : float or None
        Pa; None when no flutter onset lies in the range.
    flutter_frequency_hz : float or None
        Hz, of the pair on the imaginary axis at the flutter onset.
    divergence_dynamic_pressure : float or None
        Pa, the lowest free-flight divergence onset; None when none in the range.
    exact : bool
        True when found by the exact pencils, False by the sweep (a large model).
    """

    flutter_dynamic_pressure: float | None
    flutter_frequency_hz: float | None
    divergence_dynamic_pressure: float | None
    exact: bool


def lowest_onsets(model: ChannelModel, dynamic_pressure: FloatArray) -> Onsets:
    """The lowest flutter and divergence onsets of ``model`` on the range of the ascending
    grid ``dynamic_pressure`` (Pa).

    Raises
    ------
    ValueError
        For a grid that is not finite and ascending with at least two points.
    """
    from servoelastic.stability import exact
    from servoelastic.stability.structural import deflate_structural

    q = np.asarray(dynamic_pressure, dtype=float).ravel()
    if q.size < 2 or not np.all(np.isfinite(q)) or np.any(np.diff(q) <= 0.0):
        raise ValueError("dynamic_pressure must be a finite ascending grid of >= 2 points (Pa)")
    deflation = deflate_structural(model.A0, model.A1)
    if deflation.A0.shape[0] <= exact.EXACT_MAX_STATES:
        # the bialternate pencil reduced of its structurally infinite eigenvalues (its QZ
        # the largest single cost of a sample; the same onsets, docs/study.md)
        flutter, divergence = exact.lowest_onsets(
            deflation, float(q[0]), float(q[-1]), reduced=True
        )
        return Onsets(
            flutter_dynamic_pressure=None if flutter is None else flutter.dynamic_pressure,
            flutter_frequency_hz=None if flutter is None else flutter.frequency / (2 * np.pi),
            divergence_dynamic_pressure=None if divergence is None else divergence.dynamic_pressure,
            exact=True,
        )
    from servoelastic.stability.analysis import analyse_channel

    stability = analyse_channel(model, q)
    swept_flutter, swept_divergence = stability.flutter_onset, stability.divergence_onset
    return Onsets(
        flutter_dynamic_pressure=None if swept_flutter is None else swept_flutter.dynamic_pressure,
        flutter_frequency_hz=None if swept_flutter is None else swept_flutter.frequency_hz,
        divergence_dynamic_pressure=None
        if swept_divergence is None
        else swept_divergence.dynamic_pressure,
        exact=False,
    )


__all__ = ["Onsets", "lowest_onsets"]

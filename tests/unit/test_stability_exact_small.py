"""The exact crossings of pencils small enough to solve by hand
(:mod:`servoelastic.stability.exact`).

Independent references (closed forms):

- ``A0 = [[-1, -w], [w, -1]]``, ``A1 = I``: roots ``qbar - 1 +- j w``, a flutter onset at
  ``qbar = 1`` at ``w`` rad/s. Two states are the smallest pencil with a pair: its
  bialternate pencil is 1 x 1.
- ``A0 = [[-1, 1], [0, -1]]``, ``A1 = I``: the double root ``qbar - 1`` of a Jordan block,
  through zero at ``qbar = 1`` with no first-order slope (defective): an onset only by
  counting the unstable roots either side (two after, none before).
"""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.stability import exact
from servoelastic.stability.structural import deflate_structural

W = 3.0


def test_two_states_have_a_flutter_crossing() -> None:
    A0 = np.array([[-1.0, -W], [W, -1.0]])
    crossings = exact.flutter_crossings(A0, np.eye(2), 0.0, 2.0)
    assert len(crossings) == 1
    c = crossings[0]
    assert c.dynamic_pressure == pytest.approx(1.0, rel=1e-12)
    assert c.frequency == pytest.approx(W, rel=1e-12)
    assert c.onset is True
    flutter, divergence = exact.lowest_onsets(deflate_structural(A0, np.eye(2)), 0.0, 2.0)
    assert flutter is not None and flutter.dynamic_pressure == pytest.approx(1.0, rel=1e-12)
    assert divergence is None


def test_a_defective_divergence_is_classified_by_counting() -> None:
    A0 = np.array([[-1.0, 1.0], [0.0, -1.0]])
    d = deflate_structural(A0, np.eye(2))
    divergences = exact.divergence_crossings(d.A0, d.A1, 0.0, 2.0)
    assert divergences and all(c.onset is None for c in divergences)  # no slope
    flutter, divergence = exact.lowest_onsets(d, 0.0, 2.0)
    assert flutter is None
    assert divergence is not None and divergence.onset is True
    assert divergence.dynamic_pressure == pytest.approx(1.0, rel=1e-9)
    # the same block leaving the right half plane as qbar rises: a recovery, no onset
    flutter, divergence = exact.lowest_onsets(deflate_structural(-A0, -np.eye(2)), 0.0, 2.0)
    assert flutter is None and divergence is None


@pytest.mark.parametrize("offset", [-1e-12, 1e-12])
def test_a_crossing_at_the_range_start_is_put_there(offset: float) -> None:
    """A root through zero within ``EDGE_RTOL`` of the range of ``q_min`` (either side)
    counts at ``q_min`` exactly (rounding puts it a few ulps either side); one farther in
    stays where it is."""
    d = deflate_structural(np.diag([-offset, -1.0]), np.eye(2))
    _, divergence = exact.lowest_onsets(d, 0.0, 1.0)
    assert divergence is not None and divergence.onset is True
    assert divergence.dynamic_pressure == 0.0
    inside = deflate_structural(np.diag([-1e-6, -1.0]), np.eye(2))
    _, divergence = exact.lowest_onsets(inside, 0.0, 1.0)
    assert divergence is not None and divergence.dynamic_pressure == pytest.approx(1e-6)

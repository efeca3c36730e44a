"""Newton's method on a flutter crossing (:func:`servoelastic.stability.exact._newton`):
where it stops.

Reference: the crossing of a synthetic vehicle's pencil polished with every step allowed
(:data:`~servoelastic.stability.exact.NEWTON_STEPS`) from its bialternate candidate, the
steps after the first being rounding there. Newton's method converges quadratically, so a
start ``1e-4`` off is within about ``1e-8`` after one step and within rounding after two:
stopping after one step would miss by far more than the ``1e-12`` asked below, and going
on after a step below :data:`~servoelastic.stability.exact.STEP_RTOL` costs eigenproblems
that only move the crossing by rounding.
"""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.stability import exact
from servoelastic.stability.structural import deflate_structural
from servoelastic.stability.synthetic import vehicle_like_model


def _crossing() -> tuple[np.ndarray, np.ndarray, exact.ExactCrossing]:
    model = vehicle_like_model(4)
    d = deflate_structural(model.A0, model.A1)
    crossings = exact.flutter_crossings(d.A0, d.A1, 0.0, 4e5)
    assert crossings
    return d.A0, d.A1, crossings[0]


def _counted(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    calls: list[int] = []
    real = exact.eig_lr

    def eig_lr(A, left=True):
        calls.append(1)
        return real(A, left=left)

    monkeypatch.setattr(exact, "eig_lr", eig_lr)
    return calls


@pytest.mark.parametrize("offset", [1e-4, 1e-6])
def test_from_a_start_off_the_crossing(monkeypatch: pytest.MonkeyPatch, offset: float) -> None:
    A0, A1, crossing = _crossing()
    q0 = crossing.dynamic_pressure
    calls = _counted(monkeypatch)
    root = complex(0.0, crossing.frequency)
    q, lam, slope = exact._newton(A0, A1, q0 * (1.0 + offset), root)
    assert q == pytest.approx(q0, rel=1e-12)
    assert lam.imag == pytest.approx(crossing.frequency, rel=1e-9)
    assert slope is not None and (slope.real > 0.0) == crossing.onset
    # two or three steps (the last below STEP_RTOL) and the final eigenvalues
    assert 3 <= len(calls) <= 4 < exact.NEWTON_STEPS + 2


def test_at_the_crossing_one_step(monkeypatch: pytest.MonkeyPatch) -> None:
    """From the crossing itself the first step is rounding: one step and the final
    eigenvalues, where the whole budget of steps would move it by rounding only."""
    A0, A1, crossing = _crossing()
    calls = _counted(monkeypatch)
    q, _, _ = exact._newton(A0, A1, crossing.dynamic_pressure, complex(0.0, crossing.frequency))
    assert q == pytest.approx(crossing.dynamic_pressure, rel=1e-12)
    assert len(calls) == 2

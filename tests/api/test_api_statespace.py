"""The sign and gain convention of docs/model.md: python-control's ``margin`` on
``-gain * open loop`` gives servoelastic's margins (independent implementation)."""

from __future__ import annotations

import control
import numpy as np
import pytest

import servoelastic
from servoelastic.margins.study import analyse_loop

QBAR = 20e3  # Pa: the bundled roll loop has one gain crossover here (93.7 deg at 2.43 rad/s)


@pytest.fixture(scope="module")
def roll() -> tuple[object, float, object]:
    case = servoelastic.load_case()
    model = servoelastic.models(case)["roll"]
    assert model.loop is not None
    sys = servoelastic.statespace(case, QBAR, "roll", closed_loop=False)
    return sys, float(model.loop.gain), analyse_loop(model, QBAR).margins


def test_python_control_margin_agrees_with_ours(roll) -> None:
    """python-control (its own frequency-response crossing search) on ``-gain * sys``
    gives our smallest gain margin and our one phase margin; 1e-6 because both refine the
    crossings to near machine precision (they agree to ~1e-9 here)."""
    sys, gain, margins = roll
    (phase,) = margins.phase_margins
    smallest = min(margins.gain_margins, key=lambda g: abs(g.db))
    gm, pm, wcg, wcp = control.margin(-gain * sys)
    assert 20 * np.log10(gm) == pytest.approx(smallest.db, abs=1e-6)
    assert wcg == pytest.approx(smallest.frequency, rel=1e-6)
    assert pm == pytest.approx(phase.deg, abs=1e-6)
    assert wcp == pytest.approx(phase.frequency, rel=1e-6)


def test_without_the_minus_sign_the_margins_differ(roll) -> None:
    """``margin(gain * sys)`` is the positive-feedback loop: not our margins (the sign in
    docs/model.md matters)."""
    sys, gain, margins = roll
    (phase,) = margins.phase_margins
    _, pm, _, _ = control.margin(gain * sys)
    assert abs(pm - phase.deg) > 1.0

"""Branch labels of crossings: participation, nearest in frequency, dominant modal term."""

import numpy as np
import pytest

from servoelastic.margins.frequency_response import open_loop
from servoelastic.margins.margins import loop_branches, loop_margins, nearest_branch
from servoelastic.margins.synthetic import SyntheticPitch, synthetic_pitch_channel
from servoelastic.model.poles import participation_factors


def test_open_loop_poles_are_labelled_by_participation():
    """The synthetic channel's open-loop poles carry the labels of the states they live in:
    the bending pole at its structural frequency (aerodynamic coupling moves it < 1 %),
    the actuator lag at 1/tau = 500 rad/s, the gyro at w_n sqrt(1 - zeta^2) = 42.8 rad/s."""
    p = SyntheticPitch()
    branches = loop_branches(open_loop(synthetic_pitch_channel(p), 5e4))
    by_label = {}
    for b in branches:
        by_label.setdefault(b.label, []).append(b.frequency)
    assert min(abs(f - p.bending_frequency) for f in by_label["bending-1"]) < 0.01 * 75.4
    assert any(f == pytest.approx(500.0, rel=1e-6) for f in by_label["actuator"])
    assert any(f == pytest.approx(60 * np.sqrt(1 - 0.49), rel=1e-6) for f in by_label["sensor"])
    assert "rigid" in by_label


def test_nearest_branch_uses_log_frequency_and_airframe_poles():
    """A crossing takes the airframe branch nearest on a log scale; actuator and sensor
    poles are never chosen when airframe poles exist."""
    branches = loop_branches(open_loop(synthetic_pitch_channel(), 5e4))
    assert nearest_branch(45.0, branches) in ("rigid", "bending-1")
    assert nearest_branch(70.0, branches) == "bending-1"
    assert nearest_branch(1.0, branches) == "rigid"


def test_rigid_loop_crossover_is_named_by_the_root_it_destabilises():
    """The rigid loop's phase crossover near 57 rad/s (actuator and gyro lag) lies nearer
    the 75 rad/s bending pole than the 14 rad/s short period, and the rigid modal term
    dominates L there; but the closed-loop root that reaches the axis when the gain is raised
    by the margin is the gyro's (sensor) root: the row is named after it, and
    dominant_branch still says rigid."""
    loop = open_loop(synthetic_pitch_channel(), 1e5)
    margins = loop_margins(loop)
    (gm,) = margins.gain_margins
    assert nearest_branch(gm.frequency, margins.branches) == "bending-1"
    assert gm.branch == "sensor" and gm.dominant_branch == "rigid"
    values, share = participation_factors(loop.closed_loop_matrix(10 ** (gm.db / 20)))
    k = int(np.argmin(np.abs(values - 1j * gm.frequency)))
    assert abs(values[k] - 1j * gm.frequency) < 1e-8 * gm.frequency
    labels = np.array(loop.state_labels)
    totals = {lab: share[labels == lab, k].sum() for lab in set(loop.state_labels)}
    assert max(totals, key=totals.__getitem__) == "sensor"
    assert totals["sensor"] > totals["bending-1"] and totals["sensor"] > totals["rigid"]

"""The work estimate of ``servoelastic.case.budget``: each factor of the operation count.

The estimate is an operation count (eigen-solve units), so its tests are exact identities
of the formula in the module's docstring: which test fails if a factor is dropped.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from servoelastic.case import CaseError, load_case
from servoelastic.case.budget import (
    MAX_GAINS,
    MAX_SWEEP_POINTS,
    MAX_TRAJECTORY_POINTS,
    MAX_WORK,
    check_budget,
    check_limits,
    estimate,
    loop_order,
    trajectory_points,
)
from servoelastic.case.load import bundled_case_path


def _parts(overrides: list[str]) -> dict[str, float]:
    found = estimate(load_case(None, overrides))
    return {what.split(":")[0]: units for what, units in found.parts}


@pytest.mark.parametrize("name", ["example.toml", "boost.toml"])
def test_every_bundled_case_is_within_the_limits(name: str) -> None:
    vehicle = load_case(bundled_case_path(name))
    check_budget(vehicle)  # raises above a limit
    assert estimate(vehicle).total < MAX_WORK / 10


def test_the_sweep_scales_with_points_and_the_cube_of_the_states() -> None:
    base = _parts([])
    twice = _parts(["analysis.dynamic_pressure.points=802"])
    assert twice["pitch sweep"] == pytest.approx(2 * base["pitch sweep"] * 802 / 802)
    # 401 points of the example's 16-state pitch channel (2 rigid + 2 x 5 modes + 4 loop)
    # are charged the 30-state floor: 401 x 30^3
    assert base["pitch sweep"] == 401 * 30.0**3
    big = _parts(["analysis.bending_modes=20"])  # 2 + 40 + 4 = 46 states
    assert big["pitch sweep"] == 401 * 46.0**3


def test_the_gain_study_is_gains_times_the_sweep() -> None:
    parts = _parts(["analysis.gain_sweep.points=7"])
    assert parts["pitch gain study"] == 7 * parts["pitch sweep"]
    assert "roll gain study" not in parts


def test_the_envelope_is_its_mach_numbers_times_the_sweeps() -> None:
    parts = _parts([])
    sweeps = parts["pitch sweep"] + parts["roll sweep"]
    assert parts["envelope"] == 6 * 4 * sweeps  # 6 Mach numbers, 4 iterations each


def test_the_loop_order_counts_every_denominator() -> None:
    vehicle = load_case(None)
    # actuator s (0.002 s + 1): order 2; sensor: order 2
    assert loop_order(vehicle.control["pitch"]) == 4
    lags = load_case(
        None,
        ["control.pitch.compensator=[{numerator=[1.0], denominator=[0.001, 1.0]}]"],
    )
    assert loop_order(lags.control["pitch"]) == 5


def test_trajectory_points_count_every_kth_and_the_last() -> None:
    vehicle = load_case(bundled_case_path("boost.toml"))
    assert vehicle.trajectory is not None
    assert trajectory_points(vehicle) == vehicle.trajectory.time.size  # every = 1
    long = replace(
        vehicle,
        trajectory=replace(
            vehicle.trajectory,
            time=np.arange(3 * MAX_TRAJECTORY_POINTS, dtype=float),
            altitude=np.zeros(3 * MAX_TRAJECTORY_POINTS),
        ),
    )
    with pytest.raises(CaseError, match=r"^trajectory\.time = \d+: more than 5000 analysed"):
        check_limits(long)
    every_4th = replace(long, trajectory=replace(long.trajectory, every=4))
    assert trajectory_points(every_4th) == 3750 + 1  # 0, 4, ..., 14996 and the last, 14999
    check_limits(every_4th)


def test_a_count_at_its_limit_passes_and_one_more_is_refused() -> None:
    check_limits(load_case(None, [f"analysis.dynamic_pressure.points={MAX_SWEEP_POINTS}"]))
    check_limits(load_case(None, [f"analysis.gain_sweep.points={MAX_GAINS}"]))
    with pytest.raises(CaseError) as raised:
        check_limits(load_case(None, [f"analysis.gain_sweep.points={MAX_GAINS + 1}"]))
    assert str(raised.value).startswith("analysis.gain_sweep = 1001: more than 1000 gains")


def test_the_combined_limit_names_its_biggest_contributors() -> None:
    vehicle = load_case(None, ["analysis.bending_modes=100", "structure.elements=60"])
    check_limits(vehicle)  # each count is within its own limit
    with pytest.raises(CaseError) as raised:
        check_budget(vehicle)
    message = str(raised.value)
    assert message.startswith("analysis: the run would take about ")
    assert "pitch mode convergence: 100 mode counts" in message
    assert "envelope: 6 Mach numbers" in message

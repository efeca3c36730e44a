"""The warning that a coupled plate spins fast against its first mode
(``job/fin_range.py``, docs/theory.md "Flexible fins on a spinning vehicle"): it is given
when ``(p / w_1)^2`` exceeds :data:`SPIN_RATIO_WARNING`, with ``p`` the largest roll rate of
``[flight]`` and of the trajectory, and its number is that ratio in percent."""

from __future__ import annotations

from dataclasses import replace
from types import SimpleNamespace

import numpy as np

from servoelastic.case import load_case
from servoelastic.job.fin_range import SPIN_RATIO_WARNING, coupled_fin_spin_warnings
from servoelastic.vehicle.fins import FinPlate


def _fin(first: float, coupled: bool = True) -> SimpleNamespace:
    plate = FinPlate.isotropic(0.0032, 18.6e9, 0.12, 1850.0, modes=4, coupled=coupled)
    fin_set = SimpleNamespace(name="tail", plate=plate)
    return SimpleNamespace(fin_set=fin_set, modes=SimpleNamespace(frequencies=np.array([first])))


def _spinning(rate: float):
    vehicle = load_case(None)
    return replace(vehicle, flight=replace(vehicle.flight, roll_rate=rate))


def test_the_ratio_and_its_bound() -> None:
    first = 2.0 * np.pi * 13.34
    at_bound = first * np.sqrt(SPIN_RATIO_WARNING)
    assert coupled_fin_spin_warnings(_spinning(0.999 * at_bound), (_fin(first),), None) == ()
    (line,) = coupled_fin_spin_warnings(_spinning(1.001 * at_bound), (_fin(first),), None)
    assert "(p/omega_1)^2 = 1 %" in line and "13.34 Hz" in line and "'tail'" in line
    (line,) = coupled_fin_spin_warnings(_spinning(-20.0), (_fin(first),), None)
    assert f"{100 * (20.0 / first) ** 2:.3g} %" in line and "up to 20 rad/s" in line


def test_no_warning_without_spin_or_coupling() -> None:
    first = 2.0 * np.pi * 13.34
    assert coupled_fin_spin_warnings(_spinning(0.0), (_fin(first),), None) == ()
    assert coupled_fin_spin_warnings(_spinning(20.0), (_fin(first, coupled=False),), None) == ()


def test_the_trajectory_roll_rate_counts() -> None:
    first = 2.0 * np.pi * 13.34
    history = SimpleNamespace(roll_rate=np.array([0.0, 30.0, 5.0]))
    trajectory = SimpleNamespace(
        points=(1, 2, 3), history=history, column=lambda name: np.array([0.0, 30.0, 5.0])
    )
    (line,) = coupled_fin_spin_warnings(_spinning(0.0), (_fin(first),), trajectory)
    assert "up to 30 rad/s" in line

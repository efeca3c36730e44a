"""The warning on envelope Mach numbers and trajectory points below Mach 1.2 where a coupled
plate's modes join the channels without fin aerodynamics (docs/fins.md, "Why on by default,
and below Mach 1.2"; ``servoelastic.job.fin_range``).

The envelope and the trajectory are stand-ins carrying only what the rule reads (the Mach
numbers, the analysed points' times): the rule is about which points are named, not about
how they were computed.
"""

from __future__ import annotations

from dataclasses import replace
from types import SimpleNamespace
from typing import Any

import numpy as np

from servoelastic.case import load_case
from servoelastic.job.fin_range import coupled_fin_range_warnings
from servoelastic.vehicle import Vehicle
from servoelastic.vehicle.fins import FinPlate


def plated(coupled: bool) -> Vehicle:
    vehicle = load_case(None)
    aero = vehicle.aerodynamics
    assert aero is not None
    plate = FinPlate.isotropic(0.0032, 18.6e9, 0.12, 1850.0, modes=4, coupled=coupled)
    sets = tuple(replace(fs, plate=plate) for fs in aero.fin_sets)
    return replace(vehicle, aerodynamics=replace(aero, fin_sets=sets))


def envelope(*mach: float) -> Any:
    return SimpleNamespace(points=tuple(SimpleNamespace(mach=m) for m in mach))


class Trajectory:
    def __init__(self, time: list[float], mach: list[float]) -> None:
        self.points = tuple(range(len(time)))
        self._columns = {"time": np.array(time), "mach": np.array(mach)}

    def column(self, name: str) -> np.ndarray:
        return self._columns[name]


def test_names_the_envelope_mach_numbers_below_1_2() -> None:
    (text,) = coupled_fin_range_warnings(plated(True), envelope(0.9, 1.1, 1.2, 2.0), None)
    assert "'tail'" in text
    assert "envelope Mach 0.9 to 1.1 (2 of 4 Mach numbers)" in text
    assert "inertia and structure only" in text


def test_names_the_trajectory_times_below_1_2() -> None:
    flight = Trajectory([0.0, 1.0, 2.0, 3.0, 4.0], [0.3, 0.9, 1.19, 1.5, 2.5])
    (text,) = coupled_fin_range_warnings(plated(True), None, flight)
    assert "trajectory t = 0 s to 2 s (3 of 5 analysed points)" in text


def test_both_in_one_warning() -> None:
    flight = Trajectory([0.0, 1.0], [0.5, 3.0])
    (text,) = coupled_fin_range_warnings(plated(True), envelope(1.0, 3.0), flight)
    assert "envelope Mach 1 (1 of 2 Mach numbers) and at the trajectory t = 0 s (1 of 2" in text


def test_silent_when_every_point_is_supersonic_or_nothing_is_coupled() -> None:
    high = envelope(1.2, 3.0)  # Mach 1.2 itself has the supersonic pressures
    assert coupled_fin_range_warnings(plated(True), high, Trajectory([0.0], [1.2])) == ()
    assert coupled_fin_range_warnings(plated(False), envelope(0.5), None) == ()
    assert coupled_fin_range_warnings(load_case(None), envelope(0.5), None) == ()

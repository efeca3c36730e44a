"""Checks of ``[flight] roll_rate`` against the other sections (docs/spin.md)."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from servoelastic.case.schema import CaseFile


def check_axisymmetric_fins(case: CaseFile) -> None:
    """A spinning vehicle's fins must be axisymmetric in lift: three or more panels.

    A two-panel set lifts in its own plane only; as it spins, the lift in non-rolling axes
    varies at twice the roll rate, which the time-invariant ``pitch_yaw`` model cannot hold.
    """
    from servoelastic.case.errors import field_error

    if case.flight is None or case.flight.roll_rate == 0.0 or case.aerodynamics is None:
        return
    for i, fin in enumerate(case.aerodynamics.fin_set):
        if fin.panels < 3:
            raise field_error(
                f"aerodynamics.fin_set[{i}].panels",
                fin.panels,
                f"flight.roll_rate = {case.flight.roll_rate!r} rad/s needs fins axisymmetric in "
                "lift (3 or more panels): a spinning two-panel set lifts in a rotating plane, "
                "outside the spinning model (docs/spin.md)",
            )


CROSS_CHECKS: list[Callable[[CaseFile], None]] = [check_axisymmetric_fins]

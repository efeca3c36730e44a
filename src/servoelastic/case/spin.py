"""Checks of ``[flight] roll_rate`` against the other sections (docs/spin.md)."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from servoelastic.case.schema import CaseFile
    from servoelastic.vehicle import Trajectory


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


def check_spinning_trajectory(case: CaseFile, trajectory: Trajectory) -> None:
    """A trajectory's non-zero ``roll_rate`` needs what ``[flight] roll_rate`` needs: fins
    axisymmetric in lift, and no ``[propulsion]`` (thrust on a spinning vehicle is not
    modelled)."""
    from servoelastic.case.errors import CaseError

    if trajectory.roll_rate is None or not (trajectory.roll_rate != 0.0).any():
        return
    k = int((trajectory.roll_rate != 0.0).argmax())
    where = (
        f"{trajectory.source}: roll rate {float(trajectory.roll_rate[k])!r} rad/s at "
        f"t = {float(trajectory.time[k])!r} s"
    )
    if case.propulsion is not None:
        raise CaseError(
            f"{where}: thrust on a spinning vehicle is not modelled: give either [propulsion] "
            "or a roll rate (docs/spin.md)"
        )
    for i, fin in enumerate(() if case.aerodynamics is None else case.aerodynamics.fin_set):
        if fin.panels < 3:
            raise CaseError(
                f"{where}: aerodynamics.fin_set[{i}].panels = {fin.panels!r}: a spinning "
                "vehicle needs fins axisymmetric in lift (3 or more panels; docs/spin.md)"
            )


CROSS_CHECKS: list[Callable[[CaseFile], None]] = [check_axisymmetric_fins]

"""Checks across sections, run after the schema validates (each raises CaseError).

Each check is a function of the validated :class:`~servoelastic.case.schema.CaseFile`;
the order of ``CROSS_CHECKS`` is the order users see the errors in.
"""

from __future__ import annotations

from collections.abc import Callable

from servoelastic.case.errors import CaseError, field_error
from servoelastic.case.schema import CaseFile


def check_torsion_data(case: CaseFile) -> None:
    """Torsion modes need GJ and roll inertia per length."""
    if case.analysis.torsion_modes > 0 and case.structure.torsional_stiffness is None:
        raise field_error(
            "analysis.torsion_modes",
            case.analysis.torsion_modes,
            "torsion modes need structure.torsional_stiffness (N m^2) and "
            "structure.roll_inertia_per_length (kg m)",
        )


def body_span(case: CaseFile) -> tuple[float, float]:
    """First and last structural station, m."""
    return case.structure.station[0], case.structure.station[-1]


def check_on_body(path: str, station: float, case: CaseFile) -> None:
    """Raise if ``station`` (m) lies outside the structural stations."""
    first, last = body_span(case)
    if not first <= station <= last:
        raise field_error(
            path,
            station,
            f"station lies off the body (structure.station spans {first!r} .. {last!r} m)",
        )


def _section_checks() -> list[Callable[[CaseFile], None]]:
    # Each section module owns the checks of its own fields that need other sections
    # (a fin root on the body, a sensor station on the body); they are listed here.
    from servoelastic.case import (
        aerodynamics,
        analysis,
        atmosphere,
        control,
        envelope,
        propellant,
        propulsion,
        requirements,
        spin,
        structure,
    )

    checks: list[Callable[[CaseFile], None]] = [check_torsion_data]
    for module in (
        structure,
        analysis,
        envelope,
        atmosphere,
        aerodynamics,
        control,
        requirements,
        propellant,
        propulsion,
        spin,
    ):
        checks.extend(module.CROSS_CHECKS)
    return checks


CROSS_CHECKS: list[Callable[[CaseFile], None]] = _section_checks()

__all__ = ["CROSS_CHECKS", "CaseError", "body_span", "check_on_body"]

"""An aerodynamic part that cannot be computed is named in the case's terms (issue 17):
the fin set's field path, its value in plain numbers and units, and why."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from servoelastic.aero.model import aerodynamics
from servoelastic.case import load_case
from servoelastic.vehicle import Flight


def _case_aero():  # the bundled example's aerodynamics (schema-checked), edited below
    vehicle = load_case(None)
    assert vehicle.aerodynamics is not None
    return vehicle.aerodynamics


def _with_fin(**changes: float):
    aero = _case_aero()
    return replace(aero, fin_sets=(replace(aero.fin_sets[0], **changes),))


def test_a_span_lost_against_the_body_radius_names_the_span() -> None:
    # the panel theory divides by a span of 1e-300 m, and r/(r + span) rounds to 1 on a
    # 0.074 m body radius (the schema refuses spans below 1e-4 m; the core says why)
    with pytest.raises(ValueError) as raised:
        aerodynamics(_with_fin(span=1e-300), Flight(mach=4.7, speed=1400.0), 3.0)
    message = str(raised.value)
    assert message.startswith("aerodynamics.fin_set[0].span = 1e-300 m: negligible against")
    assert "root chord 0.42 m" in message and "body radius 0.0743077 m" in message
    assert "fin set 'tail'" in message and "np.float64" not in message


def test_a_forward_swept_subsonic_leading_edge_names_the_offset() -> None:
    # tan sweep -0.3 / 0.36 = -0.83 against beta = sqrt(1.2^2 - 1) = 0.66: no panel method
    with pytest.raises(ValueError) as raised:
        aerodynamics(_with_fin(tip_leading_edge_offset=-0.3), Flight(mach=1.2, speed=400.0), 3.0)
    message = str(raised.value)
    assert message.startswith("aerodynamics.fin_set[0].tip_leading_edge_offset = -0.3 m: ")
    assert "Mach 1.2" in message and "lift_slope" in message


def test_a_non_finite_fin_contribution_names_the_fin_set() -> None:
    with pytest.raises(ValueError) as raised:
        aerodynamics(_with_fin(lift_slope=math.inf), Flight(mach=4.7, speed=1400.0), 3.0)
    message = str(raised.value)
    assert message.startswith("aerodynamics.fin_set[0]: fin set 'tail'")
    assert "came out inf at Mach 4.7" in message

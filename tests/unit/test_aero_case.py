"""Case-file checks of [flight] and [aerodynamics]: each bad input names its field."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from servoelastic.case import CaseError
from servoelastic.case.load import load_case_document

CASE = Path(__file__).parents[1] / "data" / "aero_basic.toml"


def _load(*overrides: str) -> object:
    return load_case_document(tomllib.loads(CASE.read_text()), "aero_basic", overrides)


def test_valid_case_loads() -> None:
    """The test case converts to core objects."""
    vehicle = _load()
    assert vehicle.aerodynamics.fin_sets[0].control == ("pitch", "yaw", "roll")  # type: ignore[attr-defined]


@pytest.mark.parametrize(
    ("override", "field"),
    [
        ("flight.mach=0.0", "flight.mach"),
        ("flight.mach=-2.0", "flight.mach"),
        ("aerodynamics.body.radius=[0.0, -0.1, 0.08, 0.07]", "aerodynamics.body.radius[1]"),
        ("aerodynamics.body.station=[0.1, 0.5, 2.8, 3.0]", "aerodynamics.body.station[0]"),
        ("aerodynamics.body.station=[0.0, 0.5, 2.8, 3.2]", "aerodynamics.body.station[3]"),
        (
            "aerodynamics.fin_set.0.root_leading_edge=-0.5",
            "aerodynamics.fin_set[0].root_leading_edge",
        ),
        ("aerodynamics.fin_set.0.root_leading_edge=2.9", "aerodynamics.fin_set[0].root_chord"),
        ("aerodynamics.fin_set.0.root_chord=0.0", "aerodynamics.fin_set[0].root_chord"),
        ("aerodynamics.fin_set.0.tip_chord=-0.1", "aerodynamics.fin_set[0].tip_chord"),
        ("aerodynamics.fin_set.0.span=-0.2", "aerodynamics.fin_set[0].span"),
        ("aerodynamics.fin_set.0.lift_slope=-1.0", "aerodynamics.fin_set[0].lift_slope"),
        ("aerodynamics.fin_set.0.control=['pich']", "aerodynamics.fin_set[0].control[0]"),
        ("aerodynamics.fin_set.0.control=['roll', 'roll']", "control[1]"),
        ("aerodynamics.fin_set.0.panels=5", "aerodynamics.fin_set[0].panels"),
        (
            "aerodynamics.control_surface.0.channels=['heave']",
            "aerodynamics.control_surface[0].channels[0]",
        ),
        ("aerodynamics.control_surface.0.station=9.0", "aerodynamics.control_surface[0].station"),
        ("aerodynamics.point.0.station=-1.0", "aerodynamics.point[0].station"),
        ("aerodynamics.fin_set.0.tip_leading_edge_offset=-0.5", "tip_leading_edge_offset"),
    ],
)
def test_bad_input_names_field(override: str, field: str) -> None:
    """Each bad value raises CaseError naming the field path."""
    with pytest.raises(CaseError) as info:
        _load(override)
    assert field in str(info.value)


def test_point_roll_data_together() -> None:
    """roll_arm and panels of a point come together."""
    doc = tomllib.loads(CASE.read_text())
    del doc["aerodynamics"]["point"][0]["panels"]
    with pytest.raises(CaseError, match="roll_arm"):
        load_case_document(doc, "aero_basic")


def test_fins_need_flight() -> None:
    """Fin sets need [flight] for the Mach number."""
    doc = tomllib.loads(CASE.read_text())
    del doc["flight"]
    with pytest.raises(CaseError, match="flight"):
        load_case_document(doc, "aero_basic")


def test_forward_sweep_with_override_allowed() -> None:
    """With a user lift_slope no panel theory is needed, so a forward-swept subsonic
    leading edge is accepted."""
    _load(
        "aerodynamics.fin_set.0.tip_leading_edge_offset=-0.5",
        "aerodynamics.fin_set.0.lift_slope=3.0",
    )


def test_forward_sweep_checked_at_every_envelope_mach() -> None:
    """A forward-swept leading edge (offset -0.3 m on a 0.2 m span: tan 56 deg = 1.5) is
    supersonic where sqrt(M^2 - 1) > 1.5 (M > 1.80): at the flight's Mach 5 a panel method
    applies, at envelope Mach numbers of 1.2 and 1.5 none does, and the error names the
    first of them; Mach numbers that all have a method, or the user's lift_slope, load."""
    swept = ["aerodynamics.fin_set.0.tip_leading_edge_offset=-0.3", "flight.mach=5.0"]
    _load(*swept, "flight.speed=1500")
    _load(*swept, "flight.speed=1500", "analysis.envelope.mach=[2.0, 5.0]")
    with pytest.raises(CaseError) as info:
        _load(*swept, "flight.speed=1500", "analysis.envelope.mach=[1.2, 1.5, 5.0]")
    message = str(info.value)
    assert "aerodynamics.fin_set[0].tip_leading_edge_offset = -0.3" in message
    assert "Mach 1.2 (analysis.envelope.mach[0])" in message
    _load(
        *swept,
        "flight.speed=1500",
        "analysis.envelope.mach=[1.5, 5.0]",
        "aerodynamics.fin_set.0.lift_slope=3.0",
    )

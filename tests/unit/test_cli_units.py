"""Pressures with units on the command line (servoelastic.cli.units)."""

import pytest

from servoelastic.cli.units import parse_pressure, parse_pressure_range


@pytest.mark.parametrize(
    ("text", "pascals"),
    [
        ("60000", 60000.0),
        ("60kPa", 60000.0),
        ("60 kPa", 60000.0),
        ("0.06MPa", 60000.0),
        ("1.5e5Pa", 150000.0),
        ("1bar", 1.0e5),
        ("600hPa", 60000.0),
        ("1psi", 6894.757293168361),  # 1 lbf/in^2 = 4.4482216152605 N / 0.0254^2 m^2
        ("1psf", 47.88025898033584),  # 1 lbf/ft^2 = 4.4482216152605 N / 0.3048^2 m^2
    ],
)
def test_pressure_units(text: str, pascals: float) -> None:
    assert parse_pressure(text) == pytest.approx(pascals, rel=1e-12)


@pytest.mark.parametrize("text", ["60mPa", "60 kpa", "sixty", "", "1e999", "60kPa2"])
def test_bad_pressure_names_option_and_value(text: str) -> None:
    with pytest.raises(ValueError, match=r"--dynamic-pressure = "):
        parse_pressure(text)


def test_range() -> None:
    assert parse_pressure_range("0:500kPa:201") == (0.0, 500000.0, 201)


@pytest.mark.parametrize("text", ["0:500kPa", "0:500kPa:1", "5:1:10", "0:1:x", "-1:1:3"])
def test_bad_range(text: str) -> None:
    with pytest.raises(ValueError, match=r"--dynamic-pressure = "):
        parse_pressure_range(text)

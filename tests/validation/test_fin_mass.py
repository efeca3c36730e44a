"""The plates' rigid inertia and the refusal of a coupled mass matrix whose structure
tables lack it (docs/fins.md, "Coupled with the body": the tables are the whole vehicle,
fins included).

The plates' inertia is checked against the closed forms of a uniform trapezoidal plate
(area ``(c_r + c_t) b / 2``, centroid ``y_c = b (c_r + 2 c_t) / (3 (c_r + c_t))``, ``int
y^2 dA = b^3 (c_r + 3 c_t) / 12``), not the Gauss rule the code uses; the point mass the
refusal suggests is then checked to make the same case pass.
"""

from __future__ import annotations

from dataclasses import replace

import pytest

from servoelastic.analysis.models import build_channel_models
from servoelastic.case import CaseError, load_case
from servoelastic.model.fin_mass import plate_inertia, tables_roll_inertia
from servoelastic.vehicle import PointMass, Vehicle
from servoelastic.vehicle.fins import FinPlate


def six_mm(coupled: bool = True) -> FinPlate:
    return FinPlate.isotropic(0.006, 18.6e9, 0.12, 1850.0, modes=8, coupled=coupled)


def with_plate(vehicle: Vehicle, plate: FinPlate) -> Vehicle:
    aero = vehicle.aerodynamics
    assert aero is not None
    sets = tuple(replace(fs, plate=plate) for fs in aero.fin_sets)
    return replace(vehicle, aerodynamics=replace(aero, fin_sets=sets), control={})


def test_the_plates_rigid_inertia_is_the_trapezoids_closed_form() -> None:
    """The bundled example's tail (4 panels, c_r 0.42, c_t 0.19, b 0.36, sweep 0.23 m) with
    a 6 mm plate of 1850 kg/m^3 on a body of radius 0.075 m: mass, centroid station, roll and
    pitch inertia to 1e-12 (the Gauss rule is exact on these polynomials)."""
    vehicle = with_plate(load_case(None), six_mm())
    assert vehicle.aerodynamics is not None
    fs = vehicle.aerodynamics.fin_sets[0]
    c_r, c_t, b, sweep, r, rho_t = 0.42, 0.19, 0.36, 0.23, 0.075, 1850.0 * 0.006
    area = (c_r + c_t) * b / 2
    y_c = b * (c_r + 2 * c_t) / (3 * (c_r + c_t))
    x_c = (sweep * (c_r + 2 * c_t) + c_r**2 + c_r * c_t + c_t**2) / (3 * (c_r + c_t))
    second = b**3 * (c_r + 3 * c_t) / 12
    own = plate_inertia(fs, r)
    assert own.mass == pytest.approx(4 * rho_t * area, rel=1e-12)
    assert own.station == pytest.approx(4.95 + x_c, rel=1e-12)
    roll = 4 * rho_t * (r**2 * area + 2 * r * area * y_c + second)
    assert own.roll_inertia == pytest.approx(roll, rel=1e-12)
    # pitch: the chordwise spread (import-ork's closed form, a y-integral of the chord's
    # cubes: another route than this code's planform Gauss rule) and N/2 of the radial part
    from servoelastic.io.openrocket.shapes import chord_spread

    pitch = 4 * rho_t * chord_spread(c_r, c_t, b, sweep, x_c) + 0.5 * roll
    assert own.pitch_inertia == pytest.approx(pitch, rel=1e-12)


def test_tables_roll_inertia_integrates_the_table_and_the_lumps() -> None:
    """The bundled example between 4.95 and 5.37 m: its roll-inertia table integrated by
    hand (linear between stations) plus the 0.04 kg m^2 lump at 5.14 m."""
    import numpy as np

    structure = load_case(None).structure
    assert structure.roll_inertia_per_length is not None
    s = np.linspace(4.95, 5.37, 20001)
    table = np.interp(s, structure.station, structure.roll_inertia_per_length)
    by_hand = float(np.sum(0.5 * (table[1:] + table[:-1]) * np.diff(s))) + 0.04
    assert tables_roll_inertia(structure, 4.95, 5.37) == pytest.approx(by_hand, rel=1e-6)


def test_the_refusal_gives_the_point_mass_to_add_and_it_is_enough() -> None:
    """The 6 mm plates on the bundled body, whose tables lack them: refused in one line
    naming the field path, the plates' mass and inertia with units and the way out; the
    point mass it names, added to the tables, makes every coupled channel build."""
    vehicle = with_plate(load_case(None), six_mm())
    with pytest.raises(CaseError) as caught:
        build_channel_models(vehicle, "test")
    message = str(caught.value)
    assert "\n" not in message
    assert message.startswith("aerodynamics.fin_set[0].plate.coupled = true: in the roll")
    # the boattail, 0.075 m at 5.14 m to 0.066 m at 5.40 m, at the mid-root chord 5.16 m
    radius = 0.075 - 0.009 * 0.02 / 0.26
    own = plate_inertia(vehicle.aerodynamics.fin_sets[0], radius)  # type: ignore[union-attr]
    assert f"weigh {own.mass:.4g} kg with a roll inertia of {own.roll_inertia:.4g} kg m^2" in (
        message
    )
    assert f"[[structure.point_mass]] station = {own.station:.4g} (m)" in message
    assert message.endswith("or set aerodynamics.fin_set[0].plate.coupled = false")
    lump = PointMass(own.station, own.mass, own.pitch_inertia, own.roll_inertia)
    structure = vehicle.structure
    carried = replace(
        vehicle, structure=replace(structure, point_masses=(*structure.point_masses, lump))
    )
    models = build_channel_models(carried, "test")
    assert any(name.startswith("fin-tail-") for name in models["roll"].state_names)


def test_a_spinning_vehicle_couples_its_plates_after_the_same_mass_check() -> None:
    """A spinning vehicle (``flight.roll_rate != 0``) with a coupled plate: its channels
    (``pitch_yaw`` and roll) go through the same mass check, so the 6 mm plates the tables
    lack are refused in one line with the way out; with the point mass the refusal names,
    ``pitch_yaw`` carries the fin patterns of both planes (docs/theory.md, "Flexible fins
    on a spinning vehicle"); with ``coupled = false`` its fins stay rigid."""
    vehicle = with_plate(load_case(None), six_mm())
    assert vehicle.flight is not None
    spinning = replace(vehicle, flight=replace(vehicle.flight, roll_rate=20.0))
    with pytest.raises(CaseError) as caught:
        build_channel_models(spinning, "test")
    message = str(caught.value)
    assert "\n" not in message and "plate.coupled = true: in the " in message
    assert message.endswith("or set aerodynamics.fin_set[0].plate.coupled = false")
    radius = 0.075 - 0.009 * 0.02 / 0.26
    own = plate_inertia(vehicle.aerodynamics.fin_sets[0], radius)  # type: ignore[union-attr]
    lump = PointMass(own.station, own.mass, own.pitch_inertia, own.roll_inertia)
    structure = spinning.structure
    carried = replace(
        spinning, structure=replace(structure, point_masses=(*structure.point_masses, lump))
    )
    names = build_channel_models(carried, "test")["pitch_yaw"].state_names
    assert "pitch_fin-tail-bending-1" in names and "yaw_fin-tail-bending-1" in names
    loose = with_plate(spinning, six_mm(coupled=False))
    models = build_channel_models(loose, "test")
    assert "pitch_yaw" in models
    assert not any("fin-" in n for m in models.values() for n in m.state_names)


def test_a_coupled_plate_below_mach_1_2_warns_that_it_joins_by_inertia_only() -> None:
    """The coupled channels have no fin aerodynamics below Mach 1.2 (docs/fins.md): the case
    loads with one warning naming ``aerodynamics.fin_set[0].plate.coupled`` and the Mach
    number; none at the example's Mach 4.7, none with ``coupled = false``."""
    import copy
    import tomllib
    import warnings
    from importlib import resources

    from servoelastic.case.load import load_case_document
    from servoelastic.errors import CaseWarning

    text = (resources.files("servoelastic") / "cases" / "example.toml").read_text()
    example = tomllib.loads(text)

    def caught(mach: float, speed: float, coupled: bool) -> list[str]:
        doc = copy.deepcopy(example)
        doc["flight"].update(mach=mach, speed=speed)
        plate = {"thickness": 0.003, "material": "G10", "coupled": coupled}
        doc["aerodynamics"]["fin_set"][0]["plate"] = plate
        with warnings.catch_warnings(record=True) as found:
            warnings.simplefilter("always", CaseWarning)
            load_case_document(doc, "x")
        return [str(w.message) for w in found if "plate.coupled" in str(w.message)]

    (message,) = caught(0.5, 170.0, True)
    assert message.startswith("aerodynamics.fin_set[0].plate.coupled = true (the default): ")
    assert "flight.mach = 0.5 < 1.2" in message and "inertia and structure only" in message
    assert caught(4.7, 1400.0, True) == []
    assert caught(1.2, 360.0, True) == []  # the supersonic range starts at 1.2 itself
    assert len(caught(1.19, 357.0, True)) == 1
    assert caught(0.5, 170.0, False) == []


def test_a_tapered_plate_s_mass_and_roll_inertia_are_the_span_integrals() -> None:
    """A plate tapering linearly from 8 mm at the root to 2 mm at the tip on the example's
    tail: ``m = N rho int_0^b c(y) h(y) dy`` and ``I_roll = N rho int_0^b c(y) h(y) (r + y)^2
    dy`` with ``c`` and ``h`` linear in ``y``, integrated exactly as polynomials
    (numpy.polynomial, another route than the code's planform Gauss rule; 1e-12)."""
    from numpy.polynomial import Polynomial as P

    plate = FinPlate.isotropic(0.008, 18.6e9, 0.12, 1850.0, tip_thickness=0.002, modes=8)
    vehicle = with_plate(load_case(None), plate)
    assert vehicle.aerodynamics is not None
    fs = vehicle.aerodynamics.fin_sets[0]
    c_r, c_t, b, r, rho = 0.42, 0.19, 0.36, 0.075, 1850.0
    y = P([0.0, 1.0])
    chord = c_r + (c_t - c_r) * y / b
    h = 0.008 + (0.002 - 0.008) * y / b
    mass = 4 * rho * (chord * h).integ()(b)
    roll = 4 * rho * (chord * h * (r + y) ** 2).integ()(b)
    own = plate_inertia(fs, r)
    assert own.mass == pytest.approx(mass, rel=1e-12)
    assert own.roll_inertia == pytest.approx(roll, rel=1e-12)
    # the taper matters: a uniform 5 mm plate (the mean thickness) is lighter outboard
    assert abs(roll - 4 * rho * 0.005 * (chord * (r + y) ** 2).integ()(b)) > 1e-3 * roll


def test_tables_roll_inertia_counts_a_lump_at_either_end_of_the_chord() -> None:
    """A lump exactly at the root leading edge and one exactly at the trailing edge are
    both "between" them (the docstring's closed interval); one just outside is not."""
    structure = replace(
        load_case(None).structure,
        roll_inertia_per_length=None,
        point_masses=(
            PointMass(station=4.95, mass=1.0, roll_inertia=0.5),
            PointMass(station=5.37, mass=1.0, roll_inertia=0.25),
            PointMass(station=5.38, mass=1.0, roll_inertia=8.0),
        ),
    )
    assert tables_roll_inertia(structure, 4.95, 5.37) == pytest.approx(0.75, rel=1e-15)


def test_the_coupled_fin_aerodynamics_start_at_mach_1_2_inclusive() -> None:
    """The coupled channels' fin pressure factors (piston theory's, ``pressure_factors``) at
    Mach 1.2 itself and above, none just below it (docs/fins.md: supersonic from 1.2, the
    panels' own bound ``M >= 1.2``; the transonic band 0.8 < M < 1.2 has no linear theory)."""
    from servoelastic.fins.aero import SUPERSONIC_MIN_MACH, pressure_factors
    from servoelastic.model.fin_channels import _factors

    assert SUPERSONIC_MIN_MACH == 1.2
    assert _factors(1.2) == pressure_factors(1.2) != (0.0, 0.0)
    assert _factors(2.5) == pressure_factors(2.5)
    assert _factors(1.19) == (0.0, 0.0)
    assert _factors(0.5) == (0.0, 0.0)

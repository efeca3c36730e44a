"""``plate = {...}`` inside ``[[aerodynamics.fin_set]]`` (case/fin_plate.py): the material
table, explicit and orthotropic numbers, the taper, the hinged root, and clear errors."""

from __future__ import annotations

import copy
import tomllib
from importlib import resources
from typing import Any

import pytest

from servoelastic.case.load import load_case_document
from servoelastic.errors import CaseError
from servoelastic.io.materials import load_table
from servoelastic.vehicle.fins import FinPlate

EXAMPLE = tomllib.loads((resources.files("servoelastic") / "cases" / "example.toml").read_text())


def _plate(**plate: Any) -> FinPlate:
    doc = copy.deepcopy(EXAMPLE)
    doc["aerodynamics"]["fin_set"][0]["plate"] = plate
    vehicle = load_case_document(doc, "plate")
    assert vehicle.aerodynamics is not None
    result = vehicle.aerodynamics.fin_sets[0].plate
    assert result is not None
    return result


def test_material_g10_from_the_table() -> None:
    """material = "G10" is the fiberglass family's entry: E and G from the table, its density
    (OpenRocket's 1850 kg/m^3) and Poisson's ratio (0.12)."""
    plate = _plate(thickness=0.0032, material="G10")
    glass = load_table().materials["fiberglass"]
    assert (plate.e1, plate.e2, plate.g12) == (glass.young, glass.young, glass.shear)
    assert (plate.density, plate.nu12) == (1850.0, 0.12)
    assert plate.root_thickness == plate.tip_thickness == 0.0032
    assert (plate.root, plate.modes, plate.damping_ratio) == ("clamped", 8, 0.02)


def test_explicit_numbers_replace_the_table_and_taper() -> None:
    """A number beside the material replaces the table's; isotropic G = E / (2 (1 + nu))."""
    plate = _plate(
        thickness={"root": 0.004, "tip": 0.002},
        youngs_modulus=18.6e9,
        poisson_ratio=0.2,
        density=1900.0,
        modes=5,
    )
    assert (plate.root_thickness, plate.tip_thickness) == (0.004, 0.002)
    assert plate.g12 == pytest.approx(18.6e9 / 2.4)
    assert (plate.nu12, plate.density, plate.modes) == (0.2, 1900.0, 5)
    dense = _plate(thickness=0.003, material="G10", density=2000.0)
    assert dense.density == 2000.0 and dense.nu12 == 0.12


def test_orthotropic_and_hinged() -> None:
    plate = _plate(
        thickness=0.003,
        e1=30e9,
        e2=10e9,
        g12=4e9,
        nu12=0.25,
        density=1600.0,
        root="hinged",
        hinge_station=0.4,
        actuator_stiffness=2e4,
        hinge_inertia=1e-4,
    )
    assert (plate.e1, plate.e2, plate.g12, plate.nu12) == (30e9, 10e9, 4e9, 0.25)
    assert plate.hinged and plate.hinge_station == 0.4
    assert (plate.actuator_stiffness, plate.hinge_inertia) == (2e4, 1e-4)


BAD_PLATES = [
    ({"thickness": 0.003, "material": "Unobtainium"}, "plate.material = 'Unobtainium'"),
    ({"thickness": 0.003, "material": "Balsa"}, "plate.poisson_ratio = None: not in the"),
    ({"thickness": -0.003, "material": "G10"}, "plate.thickness = -0.003"),
    ({"thickness": {"root": 0.003}, "material": "G10"}, "plate.thickness.tip: required"),
    ({"thickness": 0.003, "youngs_modulus": 3e9}, "plate.poisson_ratio = None: missing"),
    ({"thickness": 0.003, "material": "G10", "root": "hinged"}, "plate.hinge_station"),
    (
        {"thickness": 0.003, "material": "G10", "actuator_stiffness": 3.0},
        "plate.actuator_stiffness = 3.0: only for a hinged",
    ),
    ({"thickness": 0.003, "material": "G10", "modes": 0}, "plate.modes = 0"),
    (
        {"thickness": 0.003, "material": "G10", "modes": 4, "coupled_modes": 5},
        "plate.coupled_modes = 5: more than the plate's modes = 4",
    ),
    ({"thickness": 0.003, "material": "G10", "colour": 1}, "plate.colour: unknown key"),
    (
        {"thickness": 0.003, "e1": 3e9, "e2": 30e9, "nu12": 0.4, "density": 1e3},
        "plate.nu12 = 0.4: with e1 = 3e+09 Pa and e2 = 3e+10 Pa, nu12^2 e2/e1 must be < 1",
    ),
]


@pytest.mark.parametrize(("plate", "message"), BAD_PLATES)
def test_bad_plates_name_the_field(plate: dict[str, Any], message: str) -> None:
    with pytest.raises(CaseError) as info:
        _plate(**plate)
    assert message in str(info.value)
    assert "\n" not in str(info.value)


def test_coupled_modes_reduces_the_coupled_basis_only() -> None:
    """``coupled_modes`` (docs/fins.md, "Reduced coupled basis") keeps ``modes`` for the
    isolated analysis; without it every mode is coupled."""
    reduced = _plate(thickness=0.003, material="G10", coupled=True, coupled_modes=3)
    assert (reduced.modes, reduced.coupled_modes, reduced.coupled_count) == (8, 3, 3)
    full = _plate(thickness=0.003, material="G10", coupled=True, modes=6)
    assert (full.coupled_modes, full.coupled_count) == (None, 6)


@pytest.mark.parametrize(("plate", "message"), BAD_PLATES)
def test_a_bad_plate_names_its_fin_sets_index(plate: dict[str, Any], message: str) -> None:
    """Two fin sets, the first with a good plate, the second with the bad one: the line
    names ``aerodynamics.fin_set[1].plate.<field>`` whether the schema (a bound, a missing
    or unknown key) or the plate's own validator (the material, the hinge, the orthotropic
    bound: it knows its section, not its index) finds the fault."""
    doc = copy.deepcopy(EXAMPLE)
    sets = doc["aerodynamics"]["fin_set"]
    canard = {**copy.deepcopy(sets[0]), "name": "canard", "root_leading_edge": 1.0}
    canard["control"] = []
    sets[0]["plate"] = {"thickness": 0.003, "material": "G10"}
    sets.append({**canard, "plate": plate})
    with pytest.raises(CaseError) as info:
        load_case_document(doc, "plate")
    text = str(info.value)
    field = message.split(" ", 1)[0].split(":", 1)[0]  # plate.material, plate.thickness.tip
    assert text.startswith(f"aerodynamics.fin_set[1].{field}"), text
    assert "\n" not in text

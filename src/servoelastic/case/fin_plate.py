"""``plate = {...}`` inside ``[[aerodynamics.fin_set]]``: the plate of a flexible fin.

The material's numbers come from ``material = "NAME"`` (the materials table,
``io/materials.toml``: E, G, density and Poisson's ratio) or are given: ``youngs_modulus``,
``poisson_ratio``, ``density`` (isotropic) or ``e1``, ``e2``, ``g12``, ``nu12`` (orthotropic,
1 along the span, 2 along the chord); a number given beside ``material`` replaces the table's.
"""

from __future__ import annotations

from functools import cache
from typing import TYPE_CHECKING, Annotated, Any, Literal

from pydantic import Discriminator, Field, Tag, model_validator

from servoelastic.case.base import CaseModel, DampingRatio
from servoelastic.errors import format_value
from servoelastic.vehicle.fins import FinPlate

if TYPE_CHECKING:
    from servoelastic.io.materials import MaterialTable

#: How the messages name the section (a section's validator names its fields itself).
PATH = "aerodynamics.fin_set.plate"

#: Range of a plate thickness, m (a hundredth of a millimetre to a metre).
THICKNESS = (1.0e-5, 1.0)
#: Range of a plate modulus, Pa (a foam's to a diamond's, with margin).
MODULUS = (1.0e5, 2.0e12)
#: Range of a plate density, kg/m^3.
DENSITY = (1.0, 1.0e5)
#: Most fin modes a plate may keep (the Ritz basis holds 144).
MAX_FIN_MODES = 40

Thickness = Annotated[float, Field(ge=THICKNESS[0], le=THICKNESS[1], allow_inf_nan=False)]
Modulus = Annotated[float, Field(ge=MODULUS[0], le=MODULUS[1], allow_inf_nan=False)]
Density = Annotated[float, Field(ge=DENSITY[0], le=DENSITY[1], allow_inf_nan=False)]
Poisson = Annotated[float, Field(ge=0.0, lt=0.5, allow_inf_nan=False)]


class TaperedThickness(CaseModel):
    """``thickness = { root = ..., tip = ... }``, m: linear along the span."""

    root: Thickness
    tip: Thickness


def _thickness_kind(value: Any) -> str:
    return "dict" if isinstance(value, dict | TaperedThickness) else "float"


#: One number (uniform) or a root and a tip (linear taper): one error, from the form given.
PlateThickness = Annotated[
    Annotated[Thickness, Tag("float")] | Annotated[TaperedThickness, Tag("dict")],
    Discriminator(_thickness_kind),
]


@cache
def _table() -> MaterialTable:
    from servoelastic.io.materials import load_table

    return load_table()


def _error(field: str, value: Any, reason: str) -> ValueError:
    return ValueError(f"{PATH}.{field} = {format_value(value)}: {reason}")


class FinPlateSection(CaseModel):
    """``plate = {...}`` of one fin set (SI: m, Pa, kg/m^3, N m/rad, kg m^2)."""

    thickness: PlateThickness
    material: str | None = None
    youngs_modulus: Modulus | None = None
    poisson_ratio: Poisson | None = None
    density: Density | None = None
    e1: Modulus | None = None
    e2: Modulus | None = None
    g12: Modulus | None = None
    nu12: Poisson | None = None
    damping_ratio: DampingRatio = 0.02
    modes: Annotated[int, Field(ge=1, le=MAX_FIN_MODES, strict=True)] = 8
    root: Literal["clamped", "hinged"] = "clamped"
    hinge_station: Annotated[float, Field(ge=0.0, le=1.0, allow_inf_nan=False)] | None = None
    actuator_stiffness: Annotated[float, Field(gt=0.0, le=1e12, allow_inf_nan=False)] | None = None
    hinge_inertia: Annotated[float, Field(ge=0.0, le=1e6, allow_inf_nan=False)] = 0.0
    coupled: bool = True
    coupled_modes: Annotated[int, Field(ge=1, le=MAX_FIN_MODES, strict=True)] | None = None

    @model_validator(mode="after")
    def _complete(self) -> FinPlateSection:
        self.to_plate()  # every missing or conflicting number is an error here
        return self

    def to_plate(self) -> FinPlate:
        """The core's :class:`~servoelastic.vehicle.fins.FinPlate`."""
        from servoelastic.io.materials import lookup

        young, shear, nu, density = None, None, None, None
        if self.material is not None:
            found = lookup(_table(), "", self.material, None, None, [])
            if found is None:
                raise _error(
                    "material",
                    self.material,
                    "not in the materials table (io/materials.toml, by name or family); give "
                    "youngs_modulus, poisson_ratio and density (Pa, -, kg/m^3) instead",
                )
            young, shear, nu, density = found.young, found.shear, found.poisson, found.density
        if self.youngs_modulus is not None and self.e1 is not None:
            raise _error(
                "e1", self.e1, "give the isotropic youngs_modulus or the orthotropic e1, not both"
            )
        if self.poisson_ratio is not None and self.nu12 is not None:
            raise _error("nu12", self.nu12, "give poisson_ratio or nu12, not both")
        nu = next((v for v in (self.nu12, self.poisson_ratio, nu) if v is not None), None)
        if self.youngs_modulus is not None:
            young = self.youngs_modulus
            shear = None if nu is None else young / (2.0 * (1.0 + nu))
        e1 = self.e1 if self.e1 is not None else young
        e2 = self.e2 if self.e2 is not None else e1
        density = self.density if self.density is not None else density
        for name, value, unit in (
            ("youngs_modulus", e1, "Pa"),
            ("poisson_ratio", nu, "-"),
            ("density", density, "kg/m^3"),
        ):
            if value is None:
                why = f"not in the table for {self.material!r}" if self.material else "missing"
                raise _error(name, None, f"{why}: give it ({unit})")
        assert e1 is not None and e2 is not None and nu is not None and density is not None
        g12 = next(v for v in (self.g12, shear, e1 / (2.0 * (1.0 + nu))) if v is not None)
        if nu**2 * e2 / e1 >= 1.0:
            raise _error(
                "nu12",
                nu,
                f"with e1 = {e1:g} Pa and e2 = {e2:g} Pa, nu12^2 e2/e1 must be < 1 (a "
                "positive-definite orthotropic material)",
            )
        hinged = self.root == "hinged"
        for name in ("hinge_station", "actuator_stiffness"):
            given = getattr(self, name)
            if hinged and given is None:
                raise _error(name, None, "missing: a hinged fin (root = 'hinged') needs it")
            if not hinged and given is not None:
                raise _error(name, given, "only for a hinged fin (root = 'hinged')")
        if not hinged and self.hinge_inertia != 0.0:
            raise _error(
                "hinge_inertia", self.hinge_inertia, "only for a hinged fin (root = 'hinged')"
            )
        if self.coupled_modes is not None and self.coupled_modes > self.modes:
            raise _error(
                "coupled_modes",
                self.coupled_modes,
                f"more than the plate's modes = {self.modes}: give at most that many",
            )
        root, tip = (
            (self.thickness.root, self.thickness.tip)
            if isinstance(self.thickness, TaperedThickness)
            else (self.thickness, self.thickness)
        )
        return FinPlate(
            root_thickness=root,
            tip_thickness=tip,
            e1=e1,
            e2=e2,
            g12=g12,
            nu12=nu,
            density=density,
            damping_ratio=self.damping_ratio,
            modes=self.modes,
            root=self.root,
            hinge_station=0.5 if self.hinge_station is None else self.hinge_station,
            actuator_stiffness=self.actuator_stiffness or 0.0,
            hinge_inertia=self.hinge_inertia,
            coupled=self.coupled,
            coupled_modes=self.coupled_modes,
        )

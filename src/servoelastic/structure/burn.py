"""The structure through the burn: how much propellant remains, and the vehicle then.

Pure functions. The case's tables are the dry vehicle; its grains
(:class:`~servoelastic.vehicle.Propellant`) hold ``propellant_fraction`` of their loaded
mass, spread uniformly over each grain (``grain.py``). Quasi-steady and frozen: at each
time the vehicle is a rigid-plus-elastic body of that mass; jet damping and the other
variable-mass terms are left out (docs/trajectory.md).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from servoelastic.structure.grain import loaded_propellant_mass
from servoelastic.structure.massprops import MassProperties, mass_properties
from servoelastic.vehicle import FloatArray, Structure


@dataclass(frozen=True)
class BurnLimits:
    """Dry (burnt-out) and loaded mass properties of a structure with grains."""

    dry: MassProperties
    loaded: MassProperties

    @property
    def propellant_mass(self) -> float:
        """Loaded propellant, kg."""
        return self.loaded.mass - self.dry.mass


def structure_at(structure: Structure, fraction: float) -> Structure:
    """The structure with ``fraction`` (0 burnt out .. 1 loaded) of its propellant."""
    if not 0.0 <= fraction <= 1.0:
        raise ValueError(f"propellant fraction {fraction!r} lies outside 0 .. 1")
    return replace(structure, propellant_fraction=float(fraction))


def burn_limits(structure: Structure) -> BurnLimits:
    """Mass properties burnt out (the dry tables) and loaded (every grain full)."""
    return BurnLimits(
        dry=mass_properties(structure_at(structure, 0.0)),
        loaded=mass_properties(structure_at(structure, 1.0)),
    )


def fraction_from_mass(structure: Structure, mass: FloatArray) -> FloatArray:
    """Remaining fraction ``(mass - dry) / propellant``, clipped to 0 .. 1 (1 without
    propellant: nothing burns). ``mass`` is the total vehicle mass, kg."""
    m = np.asarray(mass, dtype=float)
    propellant = loaded_propellant_mass(structure)
    if propellant == 0.0:
        return np.ones_like(m)
    dry = burn_limits(structure).dry.mass
    return np.clip((m - dry) / propellant, 0.0, 1.0)


def fraction_from_burn_time(time: FloatArray, burn_time: float) -> FloatArray:
    """Propellant burnt linearly in time from t = 0 to ``burn_time`` (s): ``1 - t / t_b``,
    clipped to 0 .. 1 (loaded before ignition, empty after burn-out)."""
    t = np.asarray(time, dtype=float)
    return np.clip(1.0 - t / burn_time, 0.0, 1.0)


__all__ = [
    "BurnLimits",
    "burn_limits",
    "fraction_from_burn_time",
    "fraction_from_mass",
    "structure_at",
]

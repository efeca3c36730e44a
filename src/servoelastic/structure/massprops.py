"""Rigid-body mass properties of the vehicle, exact for tables linear between stations.

The distributed mass is integrated in closed form interval by interval (Simpson's rule
is exact for the cubic integrands ``m(s) s^k``, k <= 2); point masses add their mass at
their station and their own inertias. The cross-sections' own rotary inertia in pitch is
not part of the Euler-Bernoulli model and is left out, consistently with the beam's
mass matrix (see docs/structure.md). Propellant grains add uniform rods (``grain.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from servoelastic.structure.grain import grain_moments, grain_roll_inertia
from servoelastic.vehicle import FloatArray, Structure


@dataclass(frozen=True)
class MassProperties:
    """Mass (kg), CG station (m), pitch inertia about the CG and roll inertia (kg m^2)."""

    mass: float
    cg_station: float
    pitch_inertia: float
    roll_inertia: float


def _moments(station: FloatArray, values: FloatArray) -> tuple[float, float, float]:
    """``int f ds``, ``int f s ds``, ``int f s^2 ds`` for ``f`` linear between stations."""
    a, b = station[:-1], station[1:]
    fa, fb = values[:-1], values[1:]
    mid, fm = 0.5 * (a + b), 0.5 * (fa + fb)
    h = b - a
    out = []
    for k in range(3):
        out.append(float(np.sum(h / 6.0 * (fa * a**k + 4.0 * fm * mid**k + fb * b**k))))
    return out[0], out[1], out[2]


def line_integral(station: FloatArray, values: FloatArray) -> float:
    """``int f ds`` of a table linear between stations (units of f times m)."""
    return _moments(station, values)[0]


def mass_properties(structure: Structure) -> MassProperties:
    """Total mass, CG, pitch inertia about the CG and roll inertia of the structure.

    Parameters
    ----------
    structure : Structure

    Returns
    -------
    MassProperties
        ``pitch_inertia = int m (s - s_cg)^2 ds + sum m_p (s_p - s_cg)^2 + sum I_p``;
        ``roll_inertia = int roll_inertia_per_length ds + sum roll_inertia_p`` (the
        integral is 0 when the case gives no roll inertia per length).
    """
    m0, m1, _ = _moments(structure.station, structure.mass_per_length)
    g0, g1, _ = grain_moments(structure)
    points = structure.point_masses
    mass = m0 + g0 + sum(p.mass for p in points)
    cg = (m1 + g1 + sum(p.mass * p.station for p in points)) / mass
    # second moment taken about the CG directly rather than by the parallel-axis shift,
    # which would cancel digits when the stations are large compared with the length
    _, _, about_cg = _moments(structure.station - cg, structure.mass_per_length)
    about_cg += grain_moments(structure, about=cg)[2]
    pitch = about_cg + sum(p.mass * (p.station - cg) ** 2 + p.pitch_inertia for p in points)
    roll = sum(p.roll_inertia for p in points) + grain_roll_inertia(structure)
    if structure.roll_inertia_per_length is not None:
        roll += line_integral(structure.station, structure.roll_inertia_per_length)
    return MassProperties(mass=mass, cg_station=cg, pitch_inertia=pitch, roll_inertia=roll)

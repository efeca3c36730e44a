"""The coupled channels' restrained divergence problem with the fin modes
(model/fin_coupling.py, ``_restrained``) against the isolated fin's (fins/flutter.py), an
independent formulation: on a body 1e6 times stiffer in bending (its modes a thousand times
higher) the body's elastic rows hold its deflection to nothing, the restrained problem
``(K - qbar A_e) [zeta; eta] = 0`` splits, and its fin block ``diag(m omega^2) - qbar Q_k``
is the isolated clamped fin's ``diag(omega^2) - qbar Q~_k`` scaled by ``diag(m)^(1/2)`` on
both sides (the same roots). The body's coupling moves the roots by about (coupling / body
stiffness): 7.6e-8 measured on the pitch channel (2e-2 on the example's own body); the
tolerance 1e-4 is far below a dropped factor (a fin block ``m / omega^2`` or ``m * 2 omega``
moves them by orders of magnitude) and above the coupling. The bundled example at Mach 4.7,
1400 m/s, with a 1 mm plate (E 18.6 GPa, 8 modes, coupled): the supersonic clamped fin has
no divergence, so every root (complex) is compared. Not checked here: the sign of the
carried incidence in the coupling rows (second order on the stiff body).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg

from servoelastic.aero.model import aerodynamics
from servoelastic.case import load_case
from servoelastic.fins.flutter import fin_flutter_model
from servoelastic.fins.modes import fin_set_modes
from servoelastic.model.build import channel_model
from servoelastic.structure.modes import free_free_modes
from servoelastic.vehicle.fins import FinPlate


def _roots(K: np.ndarray, A: np.ndarray) -> np.ndarray:
    """Every finite ``qbar`` (Pa, complex) with ``det(K - qbar A) = 0``: a divergence is a
    positive real one (the supersonic clamped fin has none; its roots are complex pairs)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        values = scipy.linalg.eigvals(K, A)
    return values[np.isfinite(values)]


def _matched(found: np.ndarray, wanted: np.ndarray) -> np.ndarray:
    """The root of ``found`` nearest each root of ``wanted``."""
    return found[np.argmin(np.abs(found[None, :] - wanted[:, None]), axis=1)]


@pytest.fixture(scope="module")
def stiff_body_with_plate():
    vehicle = load_case(None)
    plate = FinPlate.isotropic(0.001, 18.6e9, 0.12, 1850.0, modes=8, coupled=True)
    aero = vehicle.aerodynamics
    assert aero is not None and vehicle.flight is not None
    sets = (replace(aero.fin_sets[0], plate=plate), *aero.fin_sets[1:])
    structure = vehicle.structure
    stiff = replace(
        structure,
        bending_stiffness=tuple(1e6 * np.asarray(structure.bending_stiffness)),
    )
    return replace(vehicle, structure=stiff, aerodynamics=replace(aero, fin_sets=sets))


def test_the_restrained_divergence_of_a_stiff_body_is_the_isolated_fins(
    stiff_body_with_plate,
) -> None:
    vehicle = stiff_body_with_plate
    assert vehicle.aerodynamics is not None and vehicle.flight is not None
    modes = free_free_modes(vehicle.structure, 3, 1)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    model = channel_model(vehicle, modes, aero, "pitch")
    K, A = model.elastic_stiffness, model.elastic_aero_stiffness
    assert K is not None and A is not None
    assert K.shape == (3 + 8, 3 + 8)  # three bending modes, then every fin mode
    coupled = _roots(K, A)
    fin_set = vehicle.aerodynamics.fin_sets[0]
    fin_modes = fin_set_modes(fin_set)
    assert fin_modes is not None
    isolated = fin_flutter_model(fin_set.name, fin_modes, vehicle.flight.mach, vehicle.flight.speed)
    alone = _roots(isolated.stiffness, isolated.aero_stiffness)
    assert alone.size == 8
    np.testing.assert_allclose(_matched(coupled, alone), alone, rtol=1e-4)
    # the fin block alone, in the coupled model's own units: the same roots
    fins = slice(3, None)
    block = _roots(K[fins, fins], A[fins, fins])
    np.testing.assert_allclose(_matched(block, alone), alone, rtol=1e-9)

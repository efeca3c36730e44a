"""The uniform free-free beam under an end thrust with inertia relief (no aerodynamics).

Source: T. R. Beal, "Dynamic stability of a flexible missile under constant and pulsating
thrusts", AIAA Journal 3(3), 1965, 486-494: under a follower thrust ``T`` at the tail the
beam loses stability by flutter of its first two bending modes at ``T L^2 / EI = 109.69``.
The loaded frequencies are checked against an independent beam-column solution written
here (Chebyshev collocation of ``EI w'''' + (P w')' - m omega^2 w = 0``, free-free, with
the follower boundary condition), which shares no code with the finite elements.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from servoelastic.propulsion.axial import axial_load
from servoelastic.structure.fem import bending_matrices, build_mesh
from servoelastic.structure.geometric import (
    follower_stiffness,
    geometric_stiffness,
    modal_follower_stiffness,
    modal_geometric_stiffness,
)
from servoelastic.structure.modes import free_free_modes, rigid_bending_vectors
from servoelastic.vehicle import Structure

BEAL = 109.69
#: Unit beam: L = 1 m, EI = 1 N m^2, m = 1 kg/m, so T in N is T L^2 / EI.
BEAM = Structure(
    station=np.array([0.0, 1.0]),
    mass_per_length=np.array([1.0, 1.0]),
    bending_stiffness=np.array([1.0, 1.0]),
)


def _fe_roots(elements: int, thrust: float, follower: bool = True) -> np.ndarray:
    """omega^2 of the full FE model in the mean axes (the rigid modes projected out)."""
    mesh = build_mesh(BEAM, elements)
    k, m = (a.toarray() for a in bending_matrices(BEAM, mesh))
    basis = scipy.linalg.null_space(rigid_bending_vectors(mesh, 0.5).T @ m)
    load = axial_load(BEAM, thrust)
    loaded = k - geometric_stiffness(mesh, load.compression).toarray()
    if follower:
        loaded += follower_stiffness(mesh, thrust, 1.0).toarray()
    roots = scipy.linalg.eigvals(basis.T @ loaded @ basis, basis.T @ m @ basis)
    return roots[np.argsort(np.abs(roots))]


def _modal_roots(modes, thrust: float, follower: bool = True) -> np.ndarray:
    """omega^2 of the loaded modal stiffness on the unloaded free-free modes."""
    mass = modes.bending_generalized_mass
    load = axial_load(BEAM, thrust)
    stiffness = np.diag(mass * modes.bending_frequency**2)
    stiffness -= modal_geometric_stiffness(modes, load.compression, load.breakpoints)
    if follower:
        stiffness += modal_follower_stiffness(modes, thrust, 1.0)
    roots = np.linalg.eigvals(stiffness / mass[:, None])
    return roots[np.argsort(np.abs(roots))]


def _onset(roots) -> float:
    """The thrust (N) where the lowest two roots coalesce and leave the real omega^2 axis,
    by bisection on 'the lowest pair is complex' (to 1e-6 N)."""
    lo, hi = 80.0, 140.0
    while hi - lo > 1e-6:
        mid = 0.5 * (lo + hi)
        low = roots(mid)[:2]
        if np.max(np.abs(low.imag)) > 1e-8 * np.max(np.abs(low)):
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def test_follower_flutter_reproduces_beal_on_the_full_fe_model() -> None:
    """Mesh convergence: 10, 20, 40 elements give 109.77, 109.694, 109.690; 40 elements
    agree with Beal's 109.69 to 0.5 % (the brief's tolerance: Beal's figure has five
    digits, the FE error falls as h^4 and is below 1e-4 at 20 elements)."""
    onsets = [_onset(lambda t, e=e: _fe_roots(e, t)) for e in (10, 20, 40)]
    assert onsets[2] == pytest.approx(BEAL, rel=5e-3)
    assert abs(onsets[2] - BEAL) < 2e-4 * BEAL  # in fact it matches all five digits
    # h^4 convergence: each halving divides the change by about 16
    assert abs(onsets[1] - onsets[2]) < abs(onsets[0] - onsets[1]) / 8


def test_follower_flutter_reproduces_beal_on_the_free_free_modes() -> None:
    """Mode convergence of the linear model's form (unloaded modes + projected loaded
    terms): 4, 8, 12 modes give about 109.97, 109.72, 109.696 (from above), 12 within
    0.05 % of Beal and of the full FE model."""
    modes = free_free_modes(BEAM, 12, elements=100)
    onsets = [_onset(lambda t, n=n: _modal_roots(modes.truncated(n), t)) for n in (4, 8, 12)]
    assert onsets[0] > onsets[1] > onsets[2]
    assert onsets[2] == pytest.approx(BEAL, rel=5e-4)
    # two modes alone are not enough: the third mode matters (116.1)
    assert _onset(lambda t: _modal_roots(modes.truncated(2), t)) > 1.05 * BEAL


def test_fixed_direction_thrust_diverges_instead() -> None:
    """Thrust along the body axis (no follower term): the system is conservative (real
    omega^2 for every T) and the first mode softens to zero, a divergence, near
    T L^2 / EI = 17 (measured result: between 16 and 18 here, below the follower flutter)."""
    first = [float(_fe_roots(40, t, follower=False)[0].real) for t in (0.0, 16.0, 18.0)]
    assert first[0] == pytest.approx(4.730040744863**4, rel=1e-6)
    assert first[1] > 0.0 > first[2]
    roots = _fe_roots(40, 60.0, follower=False)
    assert np.max(np.abs(roots[:6].imag)) < 1e-8 * np.max(np.abs(roots[:6]))


def _collocation_roots(points: int, thrust: float) -> np.ndarray:
    """Chebyshev collocation of EI w'''' + (P w')' = m omega^2 w on [0, 1] with
    P = T s (inertia relief, tail thrust), w'' = w''' = 0 at both ends (at the tail the
    follower force's lateral part -T w' cancels the axial load's P w' in the shear)."""
    k = np.arange(points)
    x = np.cos(np.pi * k / (points - 1))  # Trefethen, Spectral Methods in MATLAB, cheb.m
    c = np.where((k == 0) | (k == points - 1), 2.0, 1.0) * (-1.0) ** k
    dx = x[:, None] - x[None, :]
    d = np.outer(c, 1.0 / c) / (dx + np.eye(points))
    d -= np.diag(d.sum(axis=1))
    s = 0.5 * (1.0 - x)  # s from 1 (x = -1) to 0 (x = 1)
    d = -2.0 * d  # d/ds
    d2, d3 = d @ d, d @ d @ d
    operator = d3 @ d + d @ np.diag(thrust * s) @ d
    mass = np.eye(points)
    for row, bc in ((0, d2[-1]), (1, d3[-1]), (points - 2, d2[0]), (points - 1, d3[0])):
        operator[row], mass[row] = bc, 0.0
    roots = scipy.linalg.eigvals(operator, mass)
    roots = roots[np.isfinite(roots) & (np.abs(roots) > 1.0)]  # drop the rigid zeros
    return roots[np.argsort(np.abs(roots))]


@pytest.mark.parametrize("thrust", [0.0, 50.0, 100.0])
def test_loaded_frequencies_match_beam_column_collocation(thrust: float) -> None:
    """The three lowest loaded omega^2 of the FE model (80 elements) and of the modal
    model (12 modes) against 30-point collocation, which converges spectrally (its change
    from 24 to 30 points is < 5e-7; beyond ~30 points the rounding of the fourth
    derivative matrix takes over). The FE error in omega^2 is about (beta h)^4 / 720,
    5e-7 for mode 3 at 80 elements; at T = 0 the roots are the
    exact beta_n^4; the 12-mode model's truncation error, measured, is 2.4e-4 at T = 100 N."""
    exact = _collocation_roots(30, thrust)[:3]
    np.testing.assert_allclose(_collocation_roots(24, thrust)[:3], exact, rtol=5e-7)
    np.testing.assert_allclose(_fe_roots(80, thrust)[:3], exact, rtol=2e-6)
    modes = free_free_modes(BEAM, 12, elements=100)
    np.testing.assert_allclose(_modal_roots(modes, thrust)[:3], exact, rtol=5e-4)
    if thrust > 0.0:
        assert exact[0].real < 4.730040744863**4  # the thrust softens the first mode

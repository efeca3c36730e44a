"""Free-free modes of soft structures (issue 26): a soft stretch between the held nose and a
stiff body made Cholesky of the held stiffness fail on a positive definite matrix."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from scipy import sparse

from servoelastic.structure import eigen
from servoelastic.structure.fem import bending_matrices, build_mesh
from servoelastic.structure.modes import free_free_modes
from servoelastic.vehicle import Structure


def _soft_nose(ratio: float) -> Structure:
    """1 m, 1 kg/m; the first 0.1 m has ``ratio`` times the body's EI = GJ = 1e6 N m^2."""
    station = np.array([0.0, 0.1, 0.1 + 1e-8, 1.0])
    stiffness = np.array([ratio, ratio, 1.0, 1.0]) * 1e6
    return Structure(
        station=station,
        mass_per_length=np.ones(4),
        bending_stiffness=stiffness,
        torsional_stiffness=stiffness,
        roll_inertia_per_length=np.full(4, 1e-3),
    )


def test_nose_held_cholesky_fails_on_the_soft_nose() -> None:
    """The failure the fix is for (so the test below exercises the fallback)."""
    structure = _soft_nose(1e-9)
    stiffness, _ = bending_matrices(structure, build_mesh(structure, 200))
    held = sparse.csr_array(stiffness[2:, 2:])
    with pytest.raises(np.linalg.LinAlgError, match="not positive definite"):
        scipy.linalg.cholesky_banded(eigen._banded_upper(held, 3))


def test_soft_nose_modes_follow_the_soft_limit() -> None:
    """Validation by dimensional analysis: as the soft stretch's EI and GJ tend to 0 against
    the body's, the body acts rigid and the lowest modes are the soft stretch's on a free rigid
    body, so omega / sqrt(EI_soft) tends to a constant. Contrasts of 1e-9 (where the nose-held
    Cholesky fails) and 1e-13 (where it passed but gave torsion 26 % off) must give the same
    scaled frequencies. The body's own flexibility moves them by about (omega / omega_body)^2,
    below 2e-4 for the 4th bending mode at 1e-9 (1.7e-6 seen), far less for the others; the
    torsion error of the nose-held factorisation was 0.26: 1e-5 separates the two."""
    scaled = []
    for ratio in (1e-9, 1e-13):
        result = free_free_modes(_soft_nose(ratio), 4, 2, elements=200)
        root = np.sqrt(ratio * 1e6)
        scaled.append(np.r_[result.bending_frequency, result.torsion_frequency] / root)
        assert np.all(np.diff(result.bending_frequency) > 0)
    np.testing.assert_allclose(scaled[0], scaled[1], rtol=1e-5)
    # the soft stretch is a cantilever on a body of 9 times its mass: above the clamped
    # cantilever's 1.8751^2 / L^2 sqrt(1 / m) = 351.6 (L = 0.1 m, m = 1 kg/m), not far above
    assert 351.6 < scaled[0][0] < 1.5 * 351.6


def test_a_singular_stiffness_is_one_plain_line() -> None:
    """No factorisation works on a singular held stiffness (a zero-stiffness element, a
    mechanism): one ValueError line naming what to check, not LAPACK's text."""
    k = np.array([[1.0, -1.0, 0.0], [-1.0, 1.0, 0.0], [0.0, 0.0, 0.0]])
    solve, free = eigen._held_solver(sparse.csr_array(k), 1, 1)
    with pytest.raises(
        ValueError,
        match=r"^free-free modes: the stiffness matrix .* singular; "
        r"check that the bending and torsional stiffness \(N m\^2\) are > 0",
    ):
        solve(np.ones(free.size))


def test_the_banded_lu_fallback_solves_the_held_stiffness(monkeypatch) -> None:
    """Where no Cholesky factorisation works, the banded LU (partial pivoting) solves the
    stiffness held at the nose: its band storage against a dense solve, on a bending
    stiffness of bandwidth 3 (every diagonal of the band is used)."""
    structure = _soft_nose(1e-3)
    stiffness, _ = bending_matrices(structure, build_mesh(structure, 20))

    def fails(*args, **kwargs):
        raise np.linalg.LinAlgError("not positive definite (forced by the test)")

    monkeypatch.setattr(scipy.linalg, "cholesky_banded", fails)
    solve, free = eigen._held_solver(sparse.csr_array(stiffness), 2, 3)
    np.testing.assert_array_equal(free, np.arange(2, stiffness.shape[0]))  # held at the nose
    load = np.random.default_rng(3).standard_normal((free.size, 2))
    dense = stiffness.toarray()[np.ix_(free, free)]
    x = solve(load)
    # backward stable: the residual is rounding of |K| |x| (a wrong diagonal of the band is
    # a residual of order one); the solution agrees with a dense solve to the conditioning
    residual = np.abs(dense @ x - load).max() / (np.abs(dense).max() * np.abs(x).max())
    assert residual < 1e-13
    np.testing.assert_allclose(x, np.linalg.solve(dense, load), rtol=1e-7, atol=0.0)


def test_every_elastic_mode_of_a_coarse_mesh_can_be_asked_for() -> None:
    """Two elements have 6 bending dofs, 2 rigid modes and so 4 elastic ones: all 4 are
    found (as many starting vectors as modes, the dense path) and a fifth is refused."""
    structure = _soft_nose(1.0)
    result = free_free_modes(structure, 4, 0, elements=2)
    assert result.bending_frequency.size == 4 and np.all(np.diff(result.bending_frequency) > 0)
    with pytest.raises(ValueError, match=r"^5 modes asked for; the mesh has 4 elastic modes$"):
        free_free_modes(structure, 5, 0, elements=2)


def test_the_dense_path_gives_the_subspace_iterations_modes() -> None:
    """On one 30-element mesh (60 elastic bending modes), 4 modes come from the subspace
    iteration and 12 from the dense solve (the subspace would be over a third of the
    space): their 4 lowest frequencies agree to the iteration's convergence."""
    structure = _soft_nose(0.2)
    few = free_free_modes(structure, 4, 0, elements=30)
    many = free_free_modes(structure, 12, 0, elements=30)
    width = 12 + max(12, 8)  # structure.modes._start_vectors' columns
    assert eigen.DENSE_FRACTION * width >= 60 > eigen.DENSE_FRACTION * (4 + 8)
    np.testing.assert_allclose(many.bending_frequency[:4], few.bending_frequency, rtol=1e-9)
    assert np.all(np.diff(many.bending_frequency) > 0)

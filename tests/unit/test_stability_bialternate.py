"""The bialternate pencil reduced of its structurally infinite eigenvalues against the full
pencil: the same finite real candidates (to rounding) and, after Newton's polishing, the
same onsets; the full pencil where the reduction does not apply."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from scipy.optimize import linear_sum_assignment

from servoelastic.aero.model import aerodynamics
from servoelastic.case.load import load_case
from servoelastic.model.build import channel_model
from servoelastic.stability import exact
from servoelastic.stability.bialternate import (
    bialternate_scattered,
    bialternate_sum,
    candidates,
    full_pencil,
    reduced_pencil,
)
from servoelastic.stability.structural import deflate_structural
from servoelastic.stability.synthetic import vehicle_like_model
from servoelastic.structure.modes import free_free_modes

GRID = (0.0, 6.0e5)  # Pa, the bundled example's range


def _bundled(channel: str, gain: float, stiffness: float):
    nominal = load_case(None, [])
    table = [float(v) * stiffness for v in nominal.structure.bending_stiffness]
    vehicle = load_case(
        None, [f"control.pitch.gain={gain!r}", f"structure.bending_stiffness={table!r}"]
    )
    analysis = vehicle.analysis
    assert vehicle.aerodynamics and vehicle.flight
    modes = free_free_modes(vehicle.structure, analysis.bending_modes, analysis.torsion_modes)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    model = channel_model(vehicle, modes, aero, channel)
    return deflate_structural(model.A0, model.A1)


def _deflations():
    out = [_bundled("pitch", g, c) for g, c in [(0.025, 1.0), (0.0, 0.93), (0.05, 1.08)]]
    out.append(_bundled("roll", 0.025, 1.0))
    for modes in (2, 4, 6):
        model = vehicle_like_model(modes)
        out.append(deflate_structural(model.A0, model.A1))
    return out


DEFLATIONS = _deflations()


def _real_in_range(mu: np.ndarray) -> np.ndarray:
    finite = np.isfinite(mu)
    real = finite & (np.abs(mu.imag) <= exact.REAL_RTOL * np.maximum(np.abs(mu.real), 1.0))
    values = np.sort(mu.real[real])
    return values[(values >= GRID[0] + 1.0) & (values <= GRID[1])]


@pytest.mark.parametrize("index", range(len(DEFLATIONS)))
def test_reduced_candidates_are_the_full_pencils(index: int) -> None:
    d = DEFLATIONS[index]
    full = _real_in_range(candidates(d.A0, d.A1))
    reduced = _real_in_range(candidates(d.A0, d.A1, reduced=True))
    assert reduced.size == full.size
    np.testing.assert_allclose(reduced, full, rtol=1e-9)


def test_the_bundled_pitch_pencil_loses_its_structural_infinities() -> None:
    d = DEFLATIONS[0]
    n = d.A0.shape[0]
    rank = np.linalg.matrix_rank(d.A1)
    B0, _ = reduced_pencil(d.A0, d.A1)
    full, _ = full_pencil(d.A0, d.A1)
    # every pair of the n - rank directions A1 does not reach is one row less
    assert full.shape[0] - B0.shape[0] == (n - rank) * (n - rank - 1) // 2 > 0
    # and the finite eigenvalues all stay, real or complex (QZ returns the infinite ones
    # as finite values beyond 1e13 Pa, of either pencil): only infinite ones went
    full_mu, reduced_mu = (
        mu[np.isfinite(mu) & (np.abs(mu) <= 1e9)]
        for mu in (candidates(d.A0, d.A1, reduced=r) for r in (False, True))
    )
    assert full_mu.size == reduced_mu.size > 0
    rows, cols = linear_sum_assignment(np.abs(full_mu[:, None] - reduced_mu[None, :]))
    # (the double root at 0 Pa, defective, is ~1e-7 Pa from zero in either: atol)
    np.testing.assert_allclose(reduced_mu[cols], full_mu[rows], rtol=1e-8, atol=1e-6)


@pytest.mark.parametrize("index", range(len(DEFLATIONS)))
def test_reduced_onsets_equal_the_full_pencils(index: int) -> None:
    d = DEFLATIONS[index]
    full = exact.lowest_onsets(d, *GRID)
    reduced = exact.lowest_onsets(d, *GRID, reduced=True)
    for a, b in zip(full, reduced, strict=True):
        assert (a is None) == (b is None)
        if a is not None and b is not None:
            assert (a.kind, a.onset) == (b.kind, b.onset)
            assert b.dynamic_pressure == pytest.approx(a.dynamic_pressure, rel=1e-12)
            assert b.frequency == pytest.approx(a.frequency, rel=1e-12)
    if index == 0:
        assert full[0] is not None and full[1] is not None  # something was compared


def test_a_full_rank_aerodynamic_matrix_is_not_reduced() -> None:
    rng = np.random.default_rng(5)
    A0, A1 = rng.standard_normal((2, 6, 6))
    for got, want in zip(reduced_pencil(A0, A1), full_pencil(A0, A1), strict=True):
        assert np.array_equal(got, want)


def test_dependent_rows_keep_the_full_pencil() -> None:
    # A0 = A1 of rank 1: B0 is zero on B1's zero rows, the pencil singular on them for every
    # qbar; removing them would drop what the full QZ returns
    u = np.array([1.0, 2.0, 0.0, 0.0, 0.0])
    A = np.outer(u, [0.5, -1.0, 3.0, 0.0, 1.0])
    assert np.linalg.matrix_rank(A) == 1
    got, _ = reduced_pencil(A, A)
    assert got.shape == full_pencil(A, A)[0].shape


@pytest.mark.parametrize("n", [2, 3, 4, 7, 15])
def test_the_scattered_bialternate_sum_has_the_same_values(n: int) -> None:
    A = np.random.default_rng(n).standard_normal((n, n))
    assert np.array_equal(bialternate_scattered(A), bialternate_sum(A))


@pytest.mark.parametrize("rank", [1, 2, 3, 4, 5])
def test_a_rank_deficient_aerodynamic_matrix_loses_a_row_per_unreached_pair(rank: int) -> None:
    """``A1`` of rank ``r`` on 6 states leaves ``n - r`` directions unreached and their
    ``(n - r)(n - r - 1)/2`` pairs go (none for ``n - r = 1``: the full pencil, to the bit);
    every finite eigenvalue ``mu`` of the reduced pencil is a ``qbar`` at which two roots of
    ``A0 + mu A1`` sum to zero, checked on those roots directly (numpy.linalg.eigvals, not
    the bialternate product; 1e-7 of the roots' scale: the conditioning of a random
    pencil's eigenvalues)."""
    n = 6
    rng = np.random.default_rng(rank)
    A0 = rng.standard_normal((n, n))
    A1 = rng.standard_normal((n, rank)) @ rng.standard_normal((rank, n))
    B0, B1 = reduced_pencil(A0, A1)
    gone = (n - rank) * (n - rank - 1) // 2
    size = n * (n - 1) // 2
    assert B0.shape == B1.shape == (size - gone, size - gone)
    if gone == 0:
        for got, want in zip((B0, B1), full_pencil(A0, A1), strict=True):
            assert np.array_equal(got, want)
    mu = scipy.linalg.eigvals(B0, -B1)
    finite = mu[np.isfinite(mu) & (np.abs(mu) < 1e6)]
    full = candidates(A0, A1)
    assert finite.size == np.count_nonzero(np.isfinite(full) & (np.abs(full) < 1e6)) > 0
    for value in finite:
        roots = np.linalg.eigvals(A0 + value * A1)
        sums = np.abs(roots[:, None] + roots[None, :])[np.triu_indices(n, 1)]
        assert sums.min() < 1e-7 * max(1.0, np.abs(roots).max()), value


def test_no_aerodynamics_keeps_the_full_pencil() -> None:
    # A1 = 0: every row of B1 is zero; the pencil is B0 alone at every qbar (no finite
    # candidate), and the full pencil is kept rather than reduced to nothing
    A0 = np.random.default_rng(7).standard_normal((5, 5))
    got = reduced_pencil(A0, np.zeros((5, 5)))
    for g, w in zip(got, full_pencil(A0, np.zeros((5, 5))), strict=True):
        assert np.array_equal(g, w)
    assert not np.any(np.isfinite(candidates(A0, np.zeros((5, 5)), reduced=True)))

"""The bialternate candidates from one standard eigenproblem about a shift
(:func:`servoelastic.stability.bialternate.shifted_candidates`) against the full pencil's
QZ: the same finite eigenvalues, real and complex, wherever the shift is regular; ``None``
where an eigenvalue is at or next to the shift, and the QZ then."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment
from test_stability_bialternate import DEFLATIONS, GRID, _real_in_range

from servoelastic.stability import bialternate, exact
from servoelastic.stability.bialternate import candidates, full_pencil, shifted_candidates

SPAN = GRID[1] - GRID[0]


@pytest.mark.parametrize("at", [0.5, 0.3, 0.9])
@pytest.mark.parametrize("index", range(len(DEFLATIONS)))
def test_shifted_candidates_are_the_full_pencils(index: int, at: float) -> None:
    """The real ones in the range to 1e-9 of them (the full QZ's own rounding; 1.2e-11 of
    the range at worst on 61 study samples' pencils, ``python benchmarks/bench_study.py
    --candidates``); every finite eigenvalue below 1e9 Pa matched one to one, to 1e-8
    within 10 ranges of the shift (farther out an eigenvalue is rounded by about
    ``eps |mu| (qbar - shift)^2``, as the module notes say)."""
    d = DEFLATIONS[index]
    shift = GRID[0] + at * SPAN
    got = shifted_candidates(d.A0, d.A1, shift, SPAN)
    assert got is not None
    full = candidates(d.A0, d.A1)
    assert _real_in_range(got).size == _real_in_range(full).size
    # (the defective double root at 0 Pa is ~1e-7 Pa from zero in either: atol)
    np.testing.assert_allclose(_real_in_range(got), _real_in_range(full), rtol=1e-9, atol=1e-6)
    full_mu, got_mu = (mu[np.isfinite(mu) & (np.abs(mu) <= 1e9)] for mu in (full, got))
    assert full_mu.size == got_mu.size > 0
    rows, cols = linear_sum_assignment(np.abs(full_mu[:, None] - got_mu[None, :]))
    near = np.abs(full_mu[rows] - shift) <= 10 * SPAN
    assert np.count_nonzero(near) >= 3
    np.testing.assert_allclose(got_mu[cols][near], full_mu[rows][near], rtol=1e-8, atol=1e-6)


def test_a_shift_on_a_candidate_declines() -> None:
    """At ``qbar = 0`` the bundled pitch pencil's rigid double zero root sums to zero with
    itself, and at a candidate two roots do: ``B0 + shift B1`` is singular there."""
    d = DEFLATIONS[0]
    assert shifted_candidates(d.A0, d.A1, 0.0, SPAN) is None
    on = _real_in_range(candidates(d.A0, d.A1))
    assert on.size > 0
    assert shifted_candidates(d.A0, d.A1, float(on[0]), SPAN) is None
    # 1e-7 of the range away (within SHIFT_RTOL): declined; 1e-4 away: taken
    assert shifted_candidates(d.A0, d.A1, float(on[0]) + 1e-7 * SPAN, SPAN) is None
    assert shifted_candidates(d.A0, d.A1, float(on[0]) + 1e-4 * SPAN, SPAN) is not None


def test_a_pencil_singular_for_every_dynamic_pressure_declines() -> None:
    # A0 = A1 of rank 1 (as in test_stability_bialternate): det(B0 + qbar B1) = 0 for all
    u = np.array([1.0, 2.0, 0.0, 0.0, 0.0])
    A = np.outer(u, [0.5, -1.0, 3.0, 0.0, 1.0])
    B0, B1 = full_pencil(A, A)
    assert np.linalg.matrix_rank(B0 + 0.3 * B1) < B0.shape[0]
    assert shifted_candidates(A, A, 0.3, 1.0) is None


def test_the_range_takes_the_second_shift_then_the_qz(monkeypatch) -> None:
    d = DEFLATIONS[0]
    want = exact.flutter_candidates(d.A0, d.A1, *GRID)  # the full pencil's QZ
    shifts: list[float] = []
    real = bialternate.shifted_candidates

    def first_singular(A0, A1, shift, span):
        shifts.append(shift)
        return None if len(shifts) == 1 else real(A0, A1, shift, span)

    monkeypatch.setattr(bialternate, "shifted_candidates", first_singular)
    got = exact.flutter_candidates(d.A0, d.A1, *GRID, reduced=True)
    assert shifts == [GRID[0] + at * SPAN for at in exact.SHIFTS]
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-6)

    monkeypatch.setattr(bialternate, "shifted_candidates", lambda *a: None)
    declined = exact.flutter_candidates(d.A0, d.A1, *GRID, reduced=True)
    monkeypatch.setattr(exact, "SHIFTS", ())  # the reduced pencil's QZ only
    assert np.array_equal(declined, exact.flutter_candidates(d.A0, d.A1, *GRID, reduced=True))
    np.testing.assert_allclose(declined, want, rtol=1e-9, atol=1e-6)


def test_no_aerodynamics_has_no_candidate() -> None:
    A0 = np.random.default_rng(7).standard_normal((5, 5))
    assert shifted_candidates(A0, np.zeros((5, 5)), 10.0, 100.0).size == 0


def test_a_random_rank_deficient_pencil() -> None:
    """A random 6-state pencil with ``A1`` of rank 3: every finite eigenvalue that the QZ
    of the full pencil finds (1e-8 relative: a random pencil's conditioning)."""
    rng = np.random.default_rng(11)
    A0 = rng.standard_normal((6, 6))
    A1 = rng.standard_normal((6, 3)) @ rng.standard_normal((3, 6))
    got = shifted_candidates(A0, A1, 0.37, 1.0)
    assert got is not None
    full = candidates(A0, A1)
    full_mu, got_mu = (mu[np.isfinite(mu) & (np.abs(mu) < 1e6)] for mu in (full, got))
    assert full_mu.size == got_mu.size > 0
    rows, cols = linear_sum_assignment(np.abs(full_mu[:, None] - got_mu[None, :]))
    np.testing.assert_allclose(got_mu[cols], full_mu[rows], rtol=1e-8)

"""``eig_lr`` is ``scipy.linalg.eig(A, left=True, right=True)`` to the bit, and Newton's
method on an axis crossing built on it gives the same crossing, to the bit, as with scipy's
``eig``."""

import numpy as np
import pytest
import scipy.linalg

from servoelastic.stability import exact
from servoelastic.stability.eigen import eig_lr
from servoelastic.stability.structural import deflate_structural
from servoelastic.stability.synthetic import vehicle_like_model


def _matrices():
    rng = np.random.default_rng(11)
    general = rng.standard_normal((15, 15))  # complex pairs and real roots
    symmetric = general + general.T  # every eigenvalue real: scipy keeps real vectors
    defective = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, -2.0]])
    rotation = np.array([[0.0, -3.0], [3.0, 0.0]])  # one pair, nothing else
    model = vehicle_like_model(4)
    return [general, symmetric, defective, rotation, model.A0 + 2e5 * model.A1]


@pytest.mark.parametrize("index", range(5))
def test_eig_lr_equals_scipy_eig_bit_for_bit(index):
    A = _matrices()[index]
    values, left, right = scipy.linalg.eig(A, left=True, right=True)
    eigen = eig_lr(A)
    assert np.array_equal(eigen.values, values)
    for k in range(A.shape[0]):
        assert eigen.left(k).dtype == left.dtype and eigen.right(k).dtype == right.dtype
        assert np.array_equal(eigen.left(k), left[:, k])
        assert np.array_equal(eigen.right(k), right[:, k])
    # the eigenvalues do not depend on which vectors are computed (dgeev's Schur form)
    assert np.array_equal(eig_lr(A, left=False).values, values)
    _, right_only = scipy.linalg.eig(A, right=True)
    assert all(np.array_equal(eig_lr(A, left=False).right(k), right_only[:, k]) for k in [0, 1])


@pytest.mark.parametrize("n", [1, 2, 15])
def test_eig_lr_of_a_complex_matrix_equals_scipy_eig_bit_for_bit(n):
    """A complex matrix (the half-size form of a spinning channel) by ``zgeev``: scipy
    returns its vectors unpacked, as ``eig_lr`` does; the workspace is ``zgeev``'s."""
    rng = np.random.default_rng(n)
    A = rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n))
    values, left, right = scipy.linalg.eig(A, left=True, right=True)
    eigen = eig_lr(A)
    assert np.array_equal(eigen.values, values)
    for k in range(n):
        assert eigen.left(k).dtype == left.dtype == complex
        assert np.array_equal(eigen.left(k), left[:, k])
        assert np.array_equal(eigen.right(k), right[:, k])
    _, right_only = scipy.linalg.eig(A, right=True)
    assert np.array_equal(eig_lr(A, left=False).values, values)
    assert np.array_equal(eig_lr(A, left=False).right(0), right_only[:, 0])
    # not the real part of the matrix: a real matrix's eigenvalues are conjugate pairs
    assert not np.array_equal(np.sort_complex(values), np.sort_complex(values.conj()))


def test_eig_lr_refuses_a_matrix_that_is_not_finite():
    with pytest.raises(ValueError):
        eig_lr(np.array([[np.nan, 0.0], [0.0, 1.0]]))
    with pytest.raises(ValueError):
        eig_lr(np.array([[complex(np.inf, 0.0), 0.0], [0.0, 1.0j]]))


def _scipy_newton(A0, A1, q, root):
    # exact._newton as it was written on scipy.linalg.eig
    lam, slope = root, None
    for _ in range(exact.NEWTON_STEPS + 1):
        values, left, right = scipy.linalg.eig(A0 + q * A1, left=True, right=True)
        k = int(np.argmin(np.abs(values - lam)))
        lam = complex(values[k])
        w, v = left[:, k], right[:, k]
        overlap = complex(np.vdot(w, v))
        if abs(overlap) <= 1e-8 * np.linalg.norm(w) * np.linalg.norm(v):
            return q, lam, None
        slope = complex(np.vdot(w, A1 @ v)) / overlap
        if slope.real == 0.0:
            return None, lam, None
        step = lam.real / slope.real
        q -= step
        if abs(step) <= exact.STEP_RTOL * max(abs(q), 1.0):
            break
    values, left, right = scipy.linalg.eig(A0 + q * A1, left=True, right=True)
    k = int(np.argmin(np.abs(values - lam)))
    return float(q), complex(values[k]), slope


@pytest.mark.parametrize("bending_modes", [2, 4, 6])
def test_newton_on_eig_lr_is_newton_on_scipy_eig(bending_modes):
    model = vehicle_like_model(bending_modes)
    d = deflate_structural(model.A0, model.A1)
    flutter = exact.flutter_crossings(d.A0, d.A1, 0.0, 4e5)
    assert flutter  # the synthetic models flutter on this range
    for crossing in flutter:
        # start off the crossing, on the pair near the axis there
        q0 = crossing.dynamic_pressure * (1.0 + 1e-4)
        values = np.linalg.eigvals(d.A0 + q0 * d.A1)
        root = complex(values[np.argmin(np.abs(values - 1j * crossing.frequency))])
        assert exact._newton(d.A0, d.A1, q0, root) == _scipy_newton(d.A0, d.A1, q0, root)


@pytest.mark.parametrize("shape", [(30, 15), (15, 30), (8, 8), (1, 5), (5, 1)])
def test_svd_full_equals_scipy_svd_bit_for_bit(shape):
    from servoelastic.stability.eigen import svd_full

    M = np.random.default_rng(shape[0] * 31 + shape[1]).standard_normal(shape)
    M[:, 0] = 0.0  # rank deficient, as the deflation's matrices are
    for got, want in zip(svd_full(M), scipy.linalg.svd(M, full_matrices=True), strict=True):
        assert np.array_equal(got, want)


def _pencils():
    rng = np.random.default_rng(21)
    A, B = rng.standard_normal((2, 12, 12))
    singular = B.copy()
    singular[:, :3] = 0.0  # infinite eigenvalues
    model = vehicle_like_model(4)
    d = deflate_structural(model.A0, model.A1)
    sym = A + A.T
    return [(A, B), (A, singular), (d.A0, -d.A1), (sym, np.eye(12)), (np.zeros((3, 3)), np.eye(3))]


@pytest.mark.parametrize("index", range(5))
def test_pencil_eig_lr_equals_scipy_eig_bit_for_bit(index):
    from servoelastic.stability.eigen import pencil_eig_lr

    A, B = _pencils()[index]
    with np.errstate(divide="ignore", invalid="ignore"):
        values, left, right = scipy.linalg.eig(A, B, left=True, right=True)
        eigen = pencil_eig_lr(A, B)
    assert np.array_equal(eigen.values, values, equal_nan=True)
    n = A.shape[0]
    for chosen in (np.ones(n, bool), np.arange(n) % 3 == 1, np.isfinite(values)):
        got = eigen.left(chosen)
        assert got.dtype == left.dtype
        assert got.flags.f_contiguous == left[:, chosen].flags.f_contiguous
        assert np.array_equal(got, left[:, chosen], equal_nan=True)
        assert np.array_equal(eigen.right(chosen), right[:, chosen], equal_nan=True)


@pytest.mark.parametrize("index", range(5))
def test_pencil_eigvals_equal_scipy_eigvals_bit_for_bit(index):
    from servoelastic.stability.eigen import pencil_eigvals

    A, B = _pencils()[index]
    alpha, beta = pencil_eigvals(A, B)
    want_alpha, want_beta = scipy.linalg.eigvals(A, B, homogeneous_eigvals=True)
    assert np.array_equal(alpha, want_alpha)
    assert np.array_equal(beta, want_beta.real) and not np.any(want_beta.imag)
    # a Rosenbrock pencil's identity block with a zero row, as the gain margin's
    M = np.arange(49.0).reshape(7, 7) % 5 - 2.0
    N = np.diag([1.0] * 6 + [0.0])
    got, want = pencil_eigvals(M, N), scipy.linalg.eigvals(M, N, homogeneous_eigvals=True)
    assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1].real)


def test_pencil_eigvals_refuse_a_matrix_that_is_not_finite():
    from servoelastic.stability.eigen import pencil_eigvals

    with pytest.raises(ValueError, match="infs or NaNs"):
        pencil_eigvals(np.array([[np.nan]]), np.eye(1))


def test_pencil_roots_equal_the_scipy_path():
    # real_crossings.pencil_roots as it was written on scipy.linalg.eig
    from servoelastic.stability.real_crossings import DEFECTIVE_RTOL, REAL_RTOL, pencil_roots

    for modes in (2, 4, 6):
        model = vehicle_like_model(modes)
        d = deflate_structural(model.A0, model.A1)
        with np.errstate(divide="ignore", invalid="ignore"):
            values, left, right = scipy.linalg.eig(d.A0, -d.A1, left=True, right=True)
        real = np.isfinite(values) & (
            np.abs(values.imag) <= REAL_RTOL * np.maximum(np.abs(values), 1.0)
        )
        w, v = left[:, real], right[:, real]
        overlap = np.einsum("ik,ik->k", w.conj(), v)
        forced = np.einsum("ik,ik->k", w.conj(), d.A1 @ v)
        norms = np.linalg.norm(w, axis=0) * np.linalg.norm(v, axis=0)
        simple = np.abs(overlap) > DEFECTIVE_RTOL * norms
        want = np.full(overlap.size, np.nan)
        want[simple] = (forced[simple] / overlap[simple]).real
        mu, slope = pencil_roots(d.A0, d.A1)
        assert mu.size and np.array_equal(mu, values.real[real])
        assert np.any(simple) and np.array_equal(slope, want, equal_nan=True)


def test_pencil_roots_within_a_range_are_the_full_ones_there():
    """``within``: the eigenvalues in the closed range, the same bits as those of the whole
    set, and their slopes to rounding (``A1 @ v`` on fewer columns: BLAS may sum in another
    order); a slope is used for its sign (the onset's direction)."""
    from servoelastic.stability.real_crossings import pencil_roots

    subsets = 0
    for modes in (2, 4, 6):
        model = vehicle_like_model(modes)
        d = deflate_structural(model.A0, model.A1)
        mu, slope = pencil_roots(d.A0, d.A1)
        ordered = np.sort(mu)
        ranges = [(-np.inf, np.inf), (ordered[0], ordered[0]), (ordered[1], ordered[-1])]
        ranges += [(ordered[-1] + 1.0, np.inf), (0.0, float(np.median(np.abs(mu))))]
        for lo, hi in ranges:
            inside = (mu >= lo) & (mu <= hi)
            subsets += 0 < inside.sum() < mu.size
            got_mu, got_slope = pencil_roots(d.A0, d.A1, within=(lo, hi))
            assert np.array_equal(got_mu, mu[inside])
            np.testing.assert_allclose(got_slope, slope[inside], rtol=1e-12, atol=0.0)
            assert np.array_equal(np.isnan(got_slope), np.isnan(slope[inside]))
    assert subsets >= 3  # strict, non-empty subsets among them

"""Restrained elastic divergence of a uniform free-free beam: uniform and nose-heavy l(s).

Source: an independent solution of the beam equation. The restrained problem
(docs/theory.md, "The two divergences": elastic modes alone, at fixed incidence and no
rates) loads the beam only through its elastic slope, ``N = qbar * l * w'`` (lift, up;
``w`` down), and the elastic deformation is measured in mean axes, so the rigid part of the load is
carried by inertia relief:

    EI w'''' = -qbar l w' + m (a + b (s - L/2)),    w'' = w''' = 0 at s = 0, L,
    int m w ds = 0,    int m (s - L/2) w ds = 0,

with ``a, b`` the rigid-body accelerations (Lagrange multipliers of the two constraints).
In ``x = s/L`` and ``lambda = qbar l0 L^3 / EI`` (``l = l0 * f(x)``) this is
``w'''' + lambda f w' = alpha + beta (x - 1/2)``: a linear eigenproblem in ``lambda``,
solved here twice, independently of any mode shapes: by shooting (the reference) and by
Chebyshev collocation (a cross-check). For uniform ``l`` (``f = 1``) the problem has no real
eigenvalue at all, so a second, nose-heavy profile ``f = 2 (1 - x)`` supplies a number.

Projected on the free-free modes ``phi_i`` the problem is ``K zeta = qbar A_e zeta`` with
``K = diag(EI beta_i^4 int phi_i^2 / L^3)`` and ``A_e[i, j] = -l int phi_i phi_j' ds`` (the
model's convention, ``model/pitch.py``), so the modal answer (what
:func:`restrained_divergence` solves) converges to the beam equation's as modes are added.
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import numpy as np
import pytest
import scipy.linalg
from scipy.optimize import brentq

from servoelastic.model.channel import ChannelModel
from servoelastic.stability import restrained_divergence

Lift = Callable[[np.ndarray], np.ndarray] | None


def _cheb(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Chebyshev points on [-1, 1] and the differentiation matrix (Trefethen, Spectral
    Methods in MATLAB, program cheb)."""
    x = np.cos(np.pi * np.arange(n + 1) / n)
    c = np.ones(n + 1)
    c[0] = c[-1] = 2.0
    c *= (-1.0) ** np.arange(n + 1)
    dx = x[:, None] - x[None, :]
    D = np.outer(c, 1.0 / c) / (dx + np.eye(n + 1))
    D -= np.diag(D.sum(axis=1))
    return x, D


def _clenshaw_curtis(n: int) -> np.ndarray:
    """Clenshaw-Curtis weights on the Chebyshev points of [-1, 1] (Trefethen, clencurt)."""
    theta = np.pi * np.arange(n + 1) / n
    w = np.zeros(n + 1)
    v = np.ones(n - 1)
    inner = theta[1:-1]
    if n % 2 == 0:
        w[0] = w[n] = 1.0 / (n**2 - 1)
        for k in range(1, n // 2):
            v -= 2.0 * np.cos(2 * k * inner) / (4 * k**2 - 1)
        v -= np.cos(n * inner) / (n**2 - 1)
    else:
        w[0] = w[n] = 1.0 / n**2
        for k in range(1, (n - 1) // 2 + 1):
            v -= 2.0 * np.cos(2 * k * inner) / (4 * k**2 - 1)
    w[1:-1] = 2.0 * v / n
    return w


def collocation_eigenvalues(n: int, lift: Lift = None) -> np.ndarray:
    """Finite eigenvalues ``lambda = qbar l0 L^3 / EI`` of the restrained beam problem
    with ``l(x) = l0 * lift(x)`` (uniform when ``lift`` is None)."""
    xi, D = _cheb(n)
    x = (xi + 1.0) / 2.0
    D1 = 2.0 * D
    D2 = D1 @ D1
    D3 = D2 @ D1
    D4 = D3 @ D1
    w = _clenshaw_curtis(n) / 2.0
    size = n + 3  # w at n+1 points, alpha, beta
    L0 = np.zeros((size, size))
    L1 = np.zeros((size, size))
    # the beam equation at the points away from the ends (4 rows go to the end conditions)
    rows = np.arange(2, n - 1)
    L0[: rows.size, : n + 1] = D4[rows]
    L0[: rows.size, n + 1] = -1.0
    L0[: rows.size, n + 2] = -(x[rows] - 0.5)
    profile = np.ones_like(x) if lift is None else lift(x)
    L1[: rows.size, : n + 1] = profile[rows, None] * D1[rows]
    r = rows.size
    for end in (0, n):  # free ends: no moment, no shear
        L0[r, : n + 1] = D2[end]
        L0[r + 1, : n + 1] = D3[end]
        r += 2
    L0[r, : n + 1] = w  # mean axes: no net displacement, no net rotation
    L0[r + 1, : n + 1] = w * (x - 0.5)

    with np.errstate(divide="ignore", invalid="ignore"):
        lam = scipy.linalg.eigvals(L0, -L1)
    return np.asarray(lam[np.isfinite(lam)])


def collocation_divergence(n: int, lift: Lift = None) -> float | None:
    """Lowest real positive eigenvalue of :func:`collocation_eigenvalues`, or None."""
    lam = collocation_eigenvalues(n, lift)
    real = lam.real[np.abs(lam.imag) <= 1e-8 * np.abs(lam)]
    positive = real[real > 0]
    return float(np.min(positive)) if positive.size else None


def _free_free_beta(count: int) -> np.ndarray:
    """Roots of cos(beta) cosh(beta) = 1 (free-free beam), beta_n ~ (n + 1/2) pi."""
    f = lambda b: np.cos(b) - 1.0 / np.cosh(b)  # noqa: E731
    return np.array(
        [brentq(f, (k + 0.5) * np.pi - 0.5, (k + 0.5) * np.pi + 0.5) for k in range(1, count + 1)]
    )


def _shape_and_slope(beta: float, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Free-free mode ``cosh + cos - sigma (sinh + sin)`` and its x-derivative, with the
    hyperbolic part written in exponentials so large ``beta`` does not cancel."""
    one_minus_sigma = (np.cos(beta) - np.sin(beta) - np.exp(-beta)) / (np.sinh(beta) - np.sin(beta))
    sigma = 1.0 - one_minus_sigma
    bx = beta * x
    grow = np.exp(bx - beta)  # e^{beta x} scaled by e^{-beta}: (1 - sigma) e^{beta} is O(1)
    scale = one_minus_sigma * np.exp(beta)
    decay = np.exp(-bx)
    hyper = 0.5 * (scale * grow + (1 + sigma) * decay)  # cosh - sigma sinh
    hyper_d = 0.5 * (scale * grow - (1 + sigma) * decay)  # sinh - sigma cosh
    shape = hyper + np.cos(bx) - sigma * np.sin(bx)
    slope = beta * (hyper_d - np.sin(bx) - sigma * np.cos(bx))
    return shape, slope


def modal_beam_model(modes: int, lift: Lift = None) -> ChannelModel:
    """Unit uniform beam (L = m = EI = l = 1) as a ChannelModel carrying only the
    restrained elastic matrices (A0/A1 are placeholders: not used here)."""
    x, wq = np.polynomial.legendre.leggauss(400)
    x = (x + 1.0) / 2.0
    wq = wq / 2.0
    beta = _free_free_beta(modes)
    shapes = np.array([_shape_and_slope(b, x) for b in beta])
    phi, dphi = shapes[:, 0], shapes[:, 1]
    mass = (phi**2) @ wq
    K = np.diag(beta**4 * mass)
    profile = np.ones_like(x) if lift is None else lift(x)
    Ae = -(phi * wq * profile) @ dphi.T
    eye = np.eye(1)
    return ChannelModel(
        "pitch", 1.0, eye, eye, ("x",), ("rigid",), elastic_stiffness=K, elastic_aero_stiffness=Ae
    )


def _shooting_determinant(lam: float, lift: Lift = None) -> float:
    """Determinant of the four end/mean-axes conditions on the four free parameters
    ``w(0), w'(0), alpha, beta`` (the free end at x = 0 fixes the 2nd and 3rd derivatives
    to zero), by integrating the ODE with the two constraint integrals as extra states
    (DOP853, rtol 1e-12)."""
    from scipy.integrate import solve_ivp

    def rhs(x: float, y: np.ndarray) -> np.ndarray:
        y = y.reshape(4, 6)  # per column: w and its 3 derivatives, int w, int (x - 1/2) w
        profile = 1.0 if lift is None else float(lift(np.array([x]))[0])
        out = np.empty_like(y)
        out[:, 0:3] = y[:, 1:4]
        relief = np.array([0.0, 0.0, 1.0, x - 0.5])  # the alpha and beta columns
        out[:, 3] = -lam * profile * y[:, 1] + relief
        out[:, 4] = y[:, 0]
        out[:, 5] = (x - 0.5) * y[:, 0]
        return out.ravel()

    start = np.zeros((4, 6))
    start[0, 0] = 1.0  # w(0)
    start[1, 1] = 1.0  # slope at 0
    sol = solve_ivp(rhs, (0.0, 1.0), start.ravel(), method="DOP853", rtol=1e-12, atol=1e-14)
    end = sol.y[:, -1].reshape(4, 6)
    return float(np.linalg.det(end[:, [2, 3, 4, 5]].T))


@functools.cache
def shooting_divergence(lift: Lift, upper: float) -> float | None:
    """Lowest ``lambda`` in [1, upper] where the shooting determinant changes sign."""
    grid = np.linspace(1.0, upper, 60)
    values = [_shooting_determinant(g, lift) for g in grid]
    for a, b, fa, fb in zip(grid, grid[1:], values, values[1:], strict=False):
        if np.sign(fa) != np.sign(fb):
            return float(brentq(_shooting_determinant, a, b, args=(lift,), xtol=1e-12, rtol=1e-13))
    return None


def _nose_heavy(x: np.ndarray) -> np.ndarray:
    return 2.0 * (1.0 - x)


def test_the_two_beam_solutions_agree() -> None:
    """The references: shooting and 24-point Chebyshev collocation (two independent
    discretisations of the same ODE) agree to 1e-7 on the nose-heavy divergence
    (collocation of a 4th derivative loses accuracy to round-off beyond ~30 points)."""
    shooting = shooting_divergence(_nose_heavy, 600.0)
    collocation = collocation_divergence(24, _nose_heavy)
    assert shooting is not None and collocation is not None
    assert collocation == pytest.approx(shooting, rel=1e-7)


def test_uniform_lift_has_no_restrained_divergence() -> None:
    """Uniform l(s) on a uniform free-free beam: the load ``-qbar l w'`` is
    non-conservative and the restrained problem has no real root (its lowest eigenvalues
    are the pair ``lambda = +-394.18 i``), so there is no restrained divergence. The beam
    equation (shooting: no sign change up to lambda = 2000; collocation: no real root) and
    the modal problem agree; the modal lowest pair matches the collocation one to 1e-6
    with 16 modes; :func:`restrained_divergence` returns None."""
    assert shooting_divergence(None, 2000.0) is None
    reference = collocation_eigenvalues(24)
    assert collocation_divergence(24) is None
    lowest = reference[np.argmin(np.abs(reference))]
    assert abs(lowest.real) < 1e-6 * abs(lowest)
    model = modal_beam_model(16)
    assert restrained_divergence(model) is None
    assert model.elastic_stiffness is not None and model.elastic_aero_stiffness is not None
    modal = scipy.linalg.eigvals(model.elastic_stiffness, model.elastic_aero_stiffness)
    assert np.min(np.abs(modal)) == pytest.approx(abs(lowest), rel=1e-6)


def test_nose_heavy_lift_restrained_divergence_matches_the_beam_equation() -> None:
    """``l(x) = 2 l0 (1 - x)`` (same total lift, concentrated forward like a body's): a
    real restrained divergence exists, ``lambda = qbar l0 L^3/EI = 232.334``. The modal
    value (the function under test, on analytic free-free modes) converges to the shooting
    solution of the beam equation as modes are added: within 1e-6 relative at 16 modes
    (errors about 6e-4, 1e-5, 1e-7 at 4, 8, 16 modes), and monotonically."""
    exact = shooting_divergence(_nose_heavy, 600.0)
    assert exact is not None
    errors = []
    for modes in (4, 8, 16):
        found = restrained_divergence(modal_beam_model(modes, _nose_heavy))
        assert found is not None
        errors.append(abs(found - exact) / exact)
    assert errors[-1] < 1e-6
    assert errors[0] > errors[1] > errors[2]

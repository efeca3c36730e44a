"""Slender-body interference factors against NACA Report 1307 and an independent model."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.fft import dct

from servoelastic.aero.interference import (
    K_body_wing,
    interference,
    k_body_wing,
    k_wing_body,
    radius_ratio,
)

TAU = [0.1, 0.2, 0.25, 0.3, 0.4, 0.5]
K_WB_TABLE = [1.0770, 1.1616, 1.2065, 1.2528, 1.3493, 1.4503]
K_BW_TABLE = [0.1330, 0.2784, 0.3560, 0.4372, 0.6107, 0.7997]


@pytest.mark.parametrize(("tau", "expected"), list(zip(TAU, K_WB_TABLE, strict=True)))
def test_K_WB_table(tau: float, expected: float) -> None:
    """K_W(B) at tau = r/s: the issue's table of the NACA Rep. 1307 slender-body closed form,
    printed to 4 decimals; tolerance 5e-5 = half a unit in the last printed place."""
    assert interference(tau).K_WB == pytest.approx(expected, abs=5e-5)


@pytest.mark.parametrize(("tau", "expected"), list(zip(TAU, K_BW_TABLE, strict=True)))
def test_K_BW_table(tau: float, expected: float) -> None:
    """K_B(W), same table and tolerance (4 printed decimals)."""
    assert interference(tau).K_BW == pytest.approx(expected, abs=5e-5)


def test_naca_1307_table_I_example() -> None:
    """NACA Rep. 1307 Table I: Mach 2 triangular wing, body radius 0.562, exposed semispan
    2.25: K_W(B) 1.16 and k_W(B) 0.94, printed to 2 decimals (tolerance 0.005). Its K_B(W)
    0.23 comes from the report's supersonic afterbody method, not slender-body theory, so
    it is not compared."""
    factors = interference(radius_ratio(0.562, 2.25))
    assert factors.K_WB == pytest.approx(1.16, abs=0.005)
    assert factors.k_WB == pytest.approx(0.94, abs=0.005)


def _crossflow_panel_lift(tau: float, body_moves: bool, samples: int = 40_000) -> float:
    """Independent model: the slender-body crossflow problem solved by conformal mapping.

    Circle radius ``tau`` with horizontal fins to ``s = 1``; ``zeta = z + tau^2/z`` maps it
    to a slit of half-width ``sigma = 1 + tau^2``, and ``zeta = sigma cos(theta)`` to the
    unit circle, where the stream function on the contour (``-w x`` on moving parts, each
    fin measured from its junction when the body is still) is expanded in ``cos(n theta)``;
    the potential jump on the fins is the conjugate ``sin`` series. The fin lift is
    ``rho V int jump dx``, divided by the wing alone's ``pi rho V w (1 - tau)^2``.
    """
    a, sigma = tau, 1.0 + tau * tau
    theta = (np.arange(samples) + 0.5) * np.pi / samples
    xi = sigma * np.cos(theta)
    inner = np.abs(xi) < 2.0 * a
    x = np.where(
        inner, xi / 2.0, (xi + np.sign(xi) * np.sqrt(np.maximum(xi**2 - 4 * a * a, 0))) / 2
    )
    psi = x if body_moves else np.where(inner, 0.0, x - np.sign(x) * a)
    coefficients = dct(psi, type=2)[1:2000] / samples
    n = np.arange(1, coefficients.size + 1)
    t = np.linspace(0.0, np.arccos(2.0 * a / sigma), 4000)
    phi = np.zeros_like(t)
    for k in range(0, n.size, 500):
        phi += np.sin(np.outer(t, n[k : k + 500])) @ coefficients[k : k + 500]
    fin_x = (sigma * np.cos(t) + np.sqrt(np.maximum((sigma * np.cos(t)) ** 2 - 4 * a * a, 0))) / 2
    lift = 4.0 * abs(np.trapezoid(phi[::-1], fin_x[::-1]))  # two fins, jump 2 phi
    return lift / (np.pi * (1.0 - a) ** 2)


@pytest.mark.parametrize("tau", [0.2, 0.5])
def test_against_crossflow_solution(tau: float) -> None:
    """K_W(B) (body and fins moving) and k_W(B) (fins only) from the closed forms agree with
    an independent numerical crossflow solution; tolerance 5e-4 covers that solution's
    series truncation and trapezoid errors (measured 4e-5 at tau 0.2, 2.3e-4 at 0.5)."""
    factors = interference(tau)
    assert _crossflow_panel_lift(tau, body_moves=True) == pytest.approx(factors.K_WB, abs=5e-4)
    assert _crossflow_panel_lift(tau, body_moves=False) == pytest.approx(factors.k_WB, abs=5e-4)


def _k_WB_extended(tau: float) -> float:
    """NACA Rep. 1307's eq. 23 for ``k_W(B)`` (``t = 1 / tau``) in numpy's extended
    precision: its terms of order ``t^2`` cancel to order one, so its rounding error is
    about ``eps / tau^2`` (eps 1.1e-19 here: 3e-10 at tau 2e-5)."""
    one = np.longdouble(1)
    pi = 4 * np.arctan(one)
    t = one / np.longdouble(tau)
    g = np.arcsin((t * t - one) / (t * t + one))
    a = (t * t + one) ** 2 / (t * t * (t - one) ** 2)
    b = (t + one) / (t * (t - one))
    total = (
        pi**2 / 4 * (t + one) ** 2 / t**2
        + pi * a * g
        - 2 * pi * b
        + a * g * g
        - 4 * b * g
        + 8 / (t - one) ** 2 * np.log((t * t + one) / (2 * t))
    )
    return float(total / pi**2)


@pytest.mark.skipif(
    np.finfo(np.longdouble).eps > 1e-18, reason="no extended precision for the reference"
)
@pytest.mark.parametrize("tau", [2e-5, 5e-5, 9e-5])
def test_k_WB_below_the_small_tau_switch_follows_the_closed_form(tau: float) -> None:
    """Below ``tau = 1e-4`` ``k_W(B)`` is interpolated linearly to its limit 1 at
    ``tau = 0`` (guarding the closed form's double-precision cancellation). Against eq. 23
    in extended precision: the chord's own error is the curvature's, measured at about
    ``6.5 tau (1e-4 - tau)`` (1.6e-8 at 5e-5), the reference's 3e-10 at most; tolerance
    5e-8, against a difference of ``k`` from 1 of 1e-5 to 5e-5 (a sign or a factor wrong
    in the chord moves ``k`` by that much or more)."""
    assert k_wing_body(0.0) == 1.0
    assert k_wing_body(tau) == pytest.approx(_k_WB_extended(tau), abs=5e-8)
    assert 1.0 - k_wing_body(tau) > 0.5 * tau


@pytest.mark.parametrize(("tau", "K_WB"), [(0.2, 1.1616), (0.5, 1.4503)])
def test_k_BW_is_the_tables_K_WB_less_the_crossflow_k_WB(tau: float, K_WB: float) -> None:
    """``k_B(W)``, the body's carryover of a fin deflection (it enters every control
    force, ``k_W(B) + k_B(W)``), by the reverse-flow theorem ``k_B(W) = K_W(B) - k_W(B)``
    (NACA Rep. 1307): against the table's ``K_W(B)`` (4 decimals) less the independent
    crossflow solution's ``k_W(B)`` above; tolerance 5e-4 + 5e-5, the two sources' own."""
    expected = K_WB - _crossflow_panel_lift(tau, body_moves=False)
    assert interference(tau).k_BW == pytest.approx(expected, abs=5.5e-4)
    assert interference(tau).k_BW > 0.05


@pytest.mark.parametrize("tau", [0.0, 3e-5, 0.1, 0.35, 0.8])
def test_the_single_factor_functions_are_the_bundles(tau: float) -> None:
    """``K_body_wing`` and ``k_body_wing`` (public, one factor each) give the factors of
    ``interference`` (which also clips a round-off negative ``K_B(W)`` near ``tau = 0``)."""
    factors = interference(tau)
    assert max(K_body_wing(tau), 0.0) == pytest.approx(factors.K_BW, abs=1e-15)
    assert k_body_wing(tau) == pytest.approx(factors.k_BW, abs=1e-15)

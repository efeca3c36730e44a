"""The fin aerodynamics' range boundaries and the isolated fin's state matrices, entry by
entry (single-line bugs: a bound moved by one ulp of the comparison, a dropped square).

Sources: the ranges are docs/fins.md's (doublet lattice at ``M <= 0.8``, no linear theory
for ``0.8 < M < 1.2``, supersonic theory from ``M = 1.2``, the quasi-steady damping factor
``(M^2 - 2)/(M^2 - 1)`` negative below ``sqrt(2)``, piston theory flagged below ``M = 2``);
the matrices are ``fins/flutter.py``'s module notes (docs/theory.md, "Flexible fins:
aerodynamics and flutter"), checked here against the same formulas written out by hand.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from servoelastic.fins.aero import FinAero, analysed, pressure_factors, range_warnings
from servoelastic.fins.flutter import fin_state_matrices


def test_supersonic_theory_holds_from_mach_1_2_inclusive() -> None:
    a_k, a_c = pressure_factors(1.2)
    beta = math.sqrt(1.2**2 - 1.0)
    assert a_k == pytest.approx(4.0 / beta, rel=1e-15)
    assert a_c == pytest.approx(4.0 / beta * (1.44 - 2.0) / (1.44 - 1.0), rel=1e-15)
    with pytest.raises(ValueError, match=r"Mach >= 1\.2"):
        pressure_factors(math.nextafter(1.2, 0.0))
    assert analysed(1.2) and analysed(0.8) and analysed(0.0)
    assert not analysed(math.nextafter(1.2, 0.0)) and not analysed(math.nextafter(0.8, 2.0))


def test_range_warnings_at_each_bound() -> None:
    assert range_warnings(0.8) == ()  # the doublet lattice's own range: no warning here
    just_above = range_warnings(math.nextafter(0.8, 2.0))
    assert len(just_above) == 1 and "transonic" in just_above[0]
    at_1_2 = range_warnings(1.2)  # supersonic theory, with its negative damping factor
    assert len(at_1_2) == 1 and "transonic" not in at_1_2[0] and "sqrt(2)" in at_1_2[0]
    # at sqrt(2) the damping factor is zero, not negative: no warning
    assert range_warnings(math.sqrt(2.0)) == ()
    assert range_warnings(1.5) == ()


def test_piston_theory_is_flagged_below_mach_2_only() -> None:
    (message,) = range_warnings(1.5, "piston")
    # the two stiffness factors it quotes: 4/M and 4/beta at M = 1.5
    assert f"4/M = {4.0 / 1.5:.4g}" in message
    assert f"4/beta = {4.0 / math.sqrt(1.25):.4g}" in message
    assert range_warnings(2.0, "piston") == ()
    assert range_warnings(3.0, "piston") == ()
    assert len(range_warnings(math.nextafter(2.0, 0.0), "piston")) == 1


def _aero(n: int) -> FinAero:
    rng = np.random.default_rng(4)
    return FinAero(
        mach=2.0,
        theory="quasi-steady",
        stiffness=rng.standard_normal((n, n)),
        damping=rng.standard_normal((n, n)),
        stiffness_factor=1.0,
        damping_factor=1.0,
    )


def test_state_matrices_entry_by_entry() -> None:
    omega = np.array([30.0, 110.0, 250.0])
    mass = np.array([0.2, 0.5, 3.0])
    zeta, speed = 0.02, 400.0
    aero = _aero(3)
    A0, A1, stiffness, q_k = fin_state_matrices(omega, mass, zeta, aero, speed)
    scale = np.diag(1.0 / np.sqrt(mass))
    expected_k = scale @ aero.stiffness @ scale
    expected_c = scale @ aero.damping @ scale
    np.testing.assert_array_equal(A0[:3, :3], 0.0)
    np.testing.assert_array_equal(A0[:3, 3:], np.eye(3))
    np.testing.assert_allclose(A0[3:, :3], -np.diag(omega**2), rtol=1e-15)
    np.testing.assert_allclose(A0[3:, 3:], -np.diag(2.0 * zeta * omega), rtol=1e-15)
    np.testing.assert_array_equal(A1[:3], 0.0)
    np.testing.assert_allclose(A1[3:, :3], expected_k, rtol=1e-14)
    np.testing.assert_allclose(A1[3:, 3:], expected_c / speed, rtol=1e-14)
    np.testing.assert_allclose(stiffness, np.diag(omega**2), rtol=1e-15)
    np.testing.assert_allclose(q_k, expected_k, rtol=1e-14)


@pytest.mark.parametrize(
    ("speed", "mass", "message"),
    [
        (0.0, [1.0, 1.0], "positive finite speed"),
        (-5.0, [1.0, 1.0], "positive finite speed"),
        (300.0, [1.0, 0.0], "generalized masses must be positive"),
        (300.0, [1.0, -1.0], "generalized masses must be positive"),
    ],
)
def test_state_matrices_refuse_a_zero_speed_or_mass(speed, mass, message) -> None:
    with pytest.raises(ValueError, match=message):
        fin_state_matrices(np.array([10.0, 20.0]), np.array(mass), 0.02, _aero(2), speed)


def test_the_models_state_matrix_is_a0_plus_qbar_a1() -> None:
    from servoelastic.fins.flutter import FinFlutterModel

    omega, mass = np.array([30.0, 110.0]), np.array([0.2, 0.5])
    aero = _aero(2)
    A0, A1, stiffness, q_k = fin_state_matrices(omega, mass, 0.02, aero, 400.0)
    model = FinFlutterModel(
        "tail", 2.0, 400.0, A0, A1, ("a", "b", "c", "d"), ("a", "b", "a", "b"), omega,
        ("bending-1", "torsion-1"), stiffness, q_k, aero,
    )  # fmt: skip
    np.testing.assert_allclose(model.state_matrix(2.5e4), A0 + 2.5e4 * A1, rtol=1e-15)

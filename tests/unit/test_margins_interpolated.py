"""One linear interpolation in a narrow bracket around a close estimate of a root
(:func:`servoelastic.margins.crossovers.interpolated`, the phase crossovers from the odd
part's zeros), and the checks around both refinements of :mod:`~servoelastic.margins.
crossovers` (a zero at a bracket's end, a jump of the phase, the grid's bracket).

Independent references: functions of ``x = log omega`` with a known root ``x_r``, linear
(the interpolation is exact) and quadratic, ``f = (x - x_r) + c (x - x_r)^2``, whose
interpolant across ``near .. end`` is off by ``c |x_r - near| |x_r - end| / |f'|``
(1e-19 for the values below, far under rounding), while the interpolant across the whole
bracket would be off by ``c h^2 / 4`` (1e-13): the tolerance tells the two apart.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from servoelastic.margins.crossovers import interpolated

ROOT = 3.7  # rad/s
HALF_WIDTH = 1e-8  # relative, phase_zeros.BRACKETS[0]


def _bracket(near: float = ROOT * (1.0 + 1e-14)) -> tuple[float, float, float]:
    return near * (1.0 - HALF_WIDTH), near * (1.0 + HALF_WIDTH), near


def _quadratic(c: float, sign: float = 1.0):
    x_r = math.log(ROOT)

    def f(w: float) -> float:
        x = math.log(w) - x_r
        return sign * (x + c * x * x)

    return f


@pytest.mark.parametrize("sign", [1.0, -1.0])
@pytest.mark.parametrize("near", [ROOT * (1.0 + 1e-14), ROOT * (1.0 - 3e-14)])
def test_the_root_of_a_curved_function_to_rounding(sign: float, near: float) -> None:
    lo, hi, near = _bracket(near)
    root = interpolated(_quadratic(2e3, sign), lo, hi, near)
    assert root is not None
    assert root == pytest.approx(ROOT, rel=4e-16, abs=0.0)


def test_a_linear_function_is_exact() -> None:
    lo, hi, near = _bracket()
    root = interpolated(lambda w: math.log(w) - math.log(ROOT), lo, hi, near)
    assert root == pytest.approx(ROOT, rel=4e-16, abs=0.0)


def test_four_evaluations() -> None:
    """The bracket's ends, ``near`` (given to the function as it is, so that the caller's
    value there is shared) and the root's residual."""
    calls: list[float] = []
    f = _quadratic(2e3)

    def counted(w: float) -> float:
        calls.append(w)
        return f(w)

    lo, hi, near = _bracket()
    assert interpolated(counted, lo, hi, near) is not None
    assert len(calls) == 4 and calls[1] == near


def test_no_sign_change_is_no_root() -> None:
    lo, hi, near = _bracket()
    assert interpolated(lambda w: 1.0 + (w - ROOT) ** 2, lo, hi, near) is None


def test_a_bracket_not_finite_at_an_end_is_no_root() -> None:
    lo, hi, near = _bracket()
    f = _quadratic(2e3)
    assert interpolated(lambda w: np.nan if w > near else f(w), lo, hi, near) is None
    assert interpolated(lambda w: np.nan if w < near else f(w), lo, hi, near) is None


def test_a_jump_is_not_a_root() -> None:
    """``sin(phase)`` jumps from -1 to +1 at a zero of ``L`` on the axis: the interpolated
    point is not a root (its residual is about 1) and the crossing is refused."""
    lo, hi, near = _bracket()
    assert interpolated(lambda w: math.copysign(1.0, w - ROOT), lo, hi, near) is None


def test_near_not_finite_interpolates_the_whole_bracket() -> None:
    """Without ``f(near)`` the interpolation spans the bracket: the root of a linear
    function is still exact, that of the curved one off by about ``c h^2 / 4``."""
    lo, hi, near = _bracket()
    linear = interpolated(
        lambda w: np.nan if w == near else math.log(w) - math.log(ROOT), lo, hi, near
    )
    assert linear == pytest.approx(ROOT, rel=4e-16, abs=0.0)
    f = _quadratic(2e3)
    curved = interpolated(lambda w: np.nan if w == near else f(w), lo, hi, near)
    assert curved is not None and abs(curved / ROOT - 1.0) > 1e-15


@pytest.mark.parametrize("at", ["lo", "near", "hi"])
def test_a_zero_at_a_point_evaluated_is_the_root(at: str) -> None:
    lo, hi, near = _bracket()
    point = {"lo": lo, "near": near, "hi": hi}[at]

    def f(w: float) -> float:
        return 0.0 if w == point else math.log(w) - math.log(point)

    assert interpolated(f, lo, hi, near) == pytest.approx(point, rel=1e-15, abs=0.0)


def test_the_half_with_the_sign_change_is_interpolated() -> None:
    """Linear where the root is (``near .. hi``), kinked below ``near``: the line through
    ``lo`` and ``near`` would put the root about ``|x_r - near|`` (3e-14) off."""
    lo, hi, near = _bracket(ROOT * (1.0 - 3e-14))
    x_r, x_near = math.log(ROOT), math.log(near)

    def f(w: float) -> float:
        x = math.log(w)
        return x - x_r if x >= x_near else (x - x_r) - 50.0 * (x_near - x)

    assert interpolated(f, lo, hi, near) == pytest.approx(ROOT, rel=4e-16, abs=0.0)


@pytest.mark.parametrize("at", ["lo", "hi"])
def test_brent_takes_a_zero_at_an_end_of_the_bracket(at: str) -> None:
    """``crossovers.brent`` with the function exactly zero at an end (a crossing on a grid
    point): that end is the root, not "no sign change"."""
    from servoelastic.margins.crossovers import brent

    lo, hi = 3.0, 4.0
    end = lo if at == "lo" else hi

    def f(w: float) -> float:
        return 0.0 if abs(w - end) <= 1e-12 * end else math.log(w / end)

    assert brent(f, lo, hi) == pytest.approx(end, rel=1e-12)
    assert brent(lambda w: 1.0 + f(w) ** 2, lo, hi) is None  # touches without a root


def test_a_zero_of_the_loop_on_the_axis_is_a_jump_of_sin_phase() -> None:
    """``L = 2 (s^2 + 4) / (s + 1)^3`` is zero at ``s = 2j``: ``L(j w) = 2 (4 - w^2) (-11 +
    2j) / 125`` near it, so ``sin(phase)`` jumps from ``2/sqrt(125)`` to its negative
    (normalised by ``|L|``: ``Im L`` alone would pass through zero there). Neither
    refinement takes the jump for a crossing."""
    from servoelastic.margins.crossovers import brent, sin_phase_of
    from servoelastic.margins.frequency_response import OpenLoop, SchurLoop

    A = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, -3.0, -3.0]])
    loop = OpenLoop(A=A, B=np.array([0.0, 0.0, 1.0]), C=np.array([8.0, 0.0, 2.0]), gain=-1.0)
    sin_phase, _ = sin_phase_of(SchurLoop.from_loop(loop).at)
    jump = 2.0 / math.sqrt(125.0)
    assert sin_phase(2.0 * (1.0 - 1e-6)) == pytest.approx(jump, rel=1e-4)
    assert sin_phase(2.0 * (1.0 + 1e-6)) == pytest.approx(-jump, rel=1e-4)
    assert brent(sin_phase, 2.0 * (1.0 - 1e-6), 2.0 * (1.0 + 1e-6)) is None
    assert interpolated(sin_phase, 2.0 * (1.0 - 1e-8), 2.0 * (1.0 + 1e-8), 2.0) is None


def test_the_grids_bracket_needs_the_negative_real_axis_at_both_its_ends() -> None:
    """``crossovers.phase_crossovers`` on a grid: ``L(j w) = exp(j theta(w))`` with
    ``theta`` rising by 90 deg per rad/s from 45 deg at ``w = 1``: the point before the
    bracket (``w = 1``) is right of the imaginary axis, the bracket ``2 .. 3`` on the left
    at both ends, and the crossing at ``theta = 180 deg``, ``w = 2.5`` rad/s, where
    ``|L| = 1`` (0 dB)."""
    from servoelastic.margins.crossovers import gain_margin_db, phase_crossovers

    def at(s: complex) -> complex:
        theta = math.radians(45.0 + 90.0 * (s.imag - 1.0))
        return complex(math.cos(theta), math.sin(theta))

    omega = np.array([1.0, 2.0, 3.0])
    response = np.array([at(1j * w) for w in omega])
    assert response[0].real > 0.0 and response[1].real < 0.0 and response[2].real < 0.0
    found = phase_crossovers(lambda s: at(complex(s)), omega, response)
    assert len(found) == 1
    assert found[0][0] == pytest.approx(2.5, rel=1e-12)
    assert gain_margin_db(found[0][1]) == pytest.approx(0.0, abs=1e-9)

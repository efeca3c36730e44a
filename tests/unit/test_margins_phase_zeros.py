"""Phase crossovers from the zeros of the loop's odd part (:mod:`servoelastic.margins.
phase_zeros`), against the adaptive grid and against closed forms.

Independent references:

- the grid method (:func:`servoelastic.margins.crossovers.phase_crossovers` on
  :func:`~servoelastic.margins.frequency_response.response_and_evaluator`, what ``run``
  reports): on the bundled example's loops, plain (pitch, yaw, roll at 41 dynamic
  pressures each) and spinning (the coupled channel's pitch loop at 11), the same
  crossovers. Both refine each crossing by Brent's method to ``1e-13`` in ``log omega``
  from different brackets, so the frequencies agree to ``1e-12`` relative and the margins
  to ``1e-9`` dB (a bracket's end moves a root by at most its tolerance);
- ``L = K / (s + 1)^3``: each pole gives -60 deg at ``omega = sqrt 3`` rad/s, where
  ``|L| = K / 8``: ``GM = 20 log10(8 / K)`` dB exactly; its odd part is
  ``L(s) - L(-s) = -2 K s (s^2 + 3) / (1 - s^2)^3``, zeros ``0`` and ``+-j sqrt 3``;
- ``L(j w)`` by Gaussian elimination with partial pivoting in 80-bit extended precision
  (``numpy.clongdouble``, ``tests/extended_precision.py``), for the loop evaluator
  ``loop_at``;
- the odd part's own ``2n``-state realisation ``(diag(A, -A), [B; B], [C, C])``, whose
  Rosenbrock pencil's zeros :func:`~servoelastic.margins.phase_zeros.odd_part_zeros`
  finds from the ``n``-state ``(A^2, B, C)`` instead.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from extended_precision import extended_precision_L
from servoelastic.case.load import load_case
from servoelastic.cli.margins import build_loop_models
from servoelastic.margins import crossovers, phase_zeros
from servoelastic.margins.frequency_response import (
    OpenLoop,
    default_frequency_range,
    open_loop,
    response_and_evaluator,
)


def _grid(loop: OpenLoop) -> list[tuple[float, complex]]:
    response, evaluate = response_and_evaluator(loop)
    return crossovers.phase_crossovers(evaluate, response.omega, response.response)


def _same(loop: OpenLoop) -> tuple[int, int]:
    """(crossovers compared, 1 where the pencil was singular and the grid took over)."""
    grid = _grid(loop)
    exact = phase_zeros.phase_crossovers(loop)
    if exact is None:  # the grid's, to the bit
        assert phase_zeros.smallest_gain_margin_db(loop) == crossovers.smallest_gain_margin_db(loop)
        return 0, 1
    assert len(exact) == len(grid), (loop.channel, loop.dynamic_pressure)
    for (w, value), (w_grid, value_grid) in zip(exact, grid, strict=True):
        assert w == pytest.approx(w_grid, rel=1e-12)
        gm = crossovers.gain_margin_db(value)
        assert gm == pytest.approx(crossovers.gain_margin_db(value_grid), abs=1e-9)
    smallest = phase_zeros.smallest_gain_margin_db(loop)
    on_grid = crossovers.smallest_gain_margin_db(loop)
    assert (smallest is None) == (on_grid is None)
    if smallest is not None:
        assert smallest == pytest.approx(on_grid, abs=1e-9)
    return len(exact), 0


def test_the_grids_crossovers_on_the_bundled_loops() -> None:
    """At ``qbar = 0`` (no aerodynamics) a loop's rigid-body zero roots are roots of both
    ``A`` and ``-A`` that no input or output sees: the odd part's pencil is singular there,
    and only there, and the grid takes over."""
    vehicle = load_case(None)
    top = vehicle.analysis.dynamic_pressure.values()[-1]
    models = build_loop_models(vehicle)
    counts = [
        _same(open_loop(m, float(q))) for m in models.values() for q in np.linspace(0, top, 41)
    ]
    assert sum(c for c, _ in counts) > 100  # several crossovers per loop, not an empty test
    assert sum(s for _, s in counts) <= len(models)  # singular at qbar = 0 at most


def test_the_grids_crossovers_on_the_spinning_loop() -> None:
    vehicle = load_case(None, ["flight.roll_rate=20"])
    model = build_loop_models(vehicle)["pitch_yaw"]
    top = vehicle.analysis.dynamic_pressure.values()[-1]
    counts = [_same(open_loop(model, float(q))) for q in np.linspace(0.0, top, 11)]
    assert sum(c for c, _ in counts) > 10 and sum(s for _, s in counts) <= 1


def _cubic(K: float, zero: float | None = None) -> OpenLoop:
    # companion form of (s + 1)^3 = s^3 + 3 s^2 + 3 s + 1; output K (times s^2 + zero^2)
    A = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, -3.0, -3.0]])
    B = np.array([0.0, 0.0, 1.0])
    C = np.array([K, 0.0, 0.0]) if zero is None else np.array([K * zero**2, 0.0, K])
    return OpenLoop(A=A, B=B, C=C, gain=-1.0)  # L = -gain C (sI - A)^-1 B


@pytest.mark.parametrize("K", [0.5, 2.0, 7.9])
def test_the_closed_form_crossover(K: float) -> None:
    found = phase_zeros.phase_crossovers(_cubic(K))
    assert found is not None and len(found) == 1
    w, value = found[0]
    assert w == pytest.approx(math.sqrt(3.0), rel=1e-13)
    assert value.real == pytest.approx(-K / 8.0, rel=1e-12)
    expected = 20.0 * math.log10(8.0 / K)
    assert phase_zeros.smallest_gain_margin_db(_cubic(K)) == pytest.approx(expected, rel=1e-12)


def _pencil_rows(monkeypatch) -> list[int]:
    rows: list[int] = []
    real = phase_zeros.pencil_eigvals
    monkeypatch.setattr(
        phase_zeros, "pencil_eigvals", lambda M, N: rows.append(M.shape[0]) or real(M, N)
    )
    return rows


@pytest.mark.parametrize("K", [0.5, 7.9])
@pytest.mark.parametrize("omega_min", [0.0, 0.01])
def test_the_odd_parts_zeros_in_closed_form(K: float, omega_min: float, monkeypatch) -> None:
    """Both pencils (the odd part's own for ``omega_min = 0``, that of ``(A^2, B, C)`` for
    the loop's range from 0.01 rad/s) give ``+-j sqrt 3`` and no other zero in the range
    (the ``2n + 1`` rows also give round-off values of the infinite zeros and one at the
    origin, outside it)."""
    rows = _pencil_rows(monkeypatch)
    zeros = phase_zeros.odd_part_zeros(_cubic(K), None, omega_min)
    assert rows == [4 if omega_min else 7] and zeros is not None
    lo, hi = default_frequency_range(_cubic(K))
    in_range = np.sort_complex(zeros[(np.abs(zeros) >= lo) & (np.abs(zeros) <= hi)])
    assert in_range.size == 2
    assert np.max(np.abs(in_range - [-1j * math.sqrt(3.0), 1j * math.sqrt(3.0)])) < 1e-14


def _odd_part_pencil_zeros(loop: OpenLoop) -> np.ndarray:
    """The finite zeros of the odd part's own ``2n``-state realisation, unbalanced."""
    import scipy.linalg

    n = loop.n_states
    M = np.zeros((2 * n + 1, 2 * n + 1))
    M[:n, :n], M[n : 2 * n, n : 2 * n] = loop.A, -loop.A
    M[:n, 2 * n] = M[n : 2 * n, 2 * n] = loop.B
    M[2 * n, :n] = M[2 * n, n : 2 * n] = loop.C
    N = np.diag([1.0] * (2 * n) + [0.0])
    values = scipy.linalg.eigvals(M, N)
    return values[np.isfinite(values) & (values != 0.0)]


@pytest.mark.parametrize("q", [20e3, 40e3, 80e3])
def test_the_squared_zeros_are_the_odd_parts_own(q: float, monkeypatch) -> None:
    """On the bundled pitch loop (its range qualifies) the zeros in the range from the
    ``n + 1`` rows of ``(A^2, B, C)`` are those of the ``2n + 1``-row pencil of the odd part
    (both balanced): within the accuracy :data:`~servoelastic.margins.phase_zeros.
    SQUARED_RTOL` promises at the range's bottom (relative, falling as ``1/w^2`` above it),
    or 1e-12 (the rounding of either)."""
    loop = open_loop(build_loop_models(load_case(None))["pitch"], q)
    lo, hi = default_frequency_range(loop)
    rows = _pencil_rows(monkeypatch)
    squared, own = phase_zeros.odd_part_zeros(loop, None, lo), phase_zeros.odd_part_zeros(loop)
    assert rows == [loop.n_states + 1, 2 * loop.n_states + 1]
    assert squared is not None and own is not None
    in_range = [z[(np.abs(z) >= lo) & (np.abs(z) <= hi)] for z in (squared, own)]
    assert in_range[0].size == in_range[1].size > 10
    for values, others in (in_range, in_range[::-1]):
        gap = np.min(np.abs(values[:, None] - others[None, :]), axis=1) / np.abs(values)
        promised = np.maximum(phase_zeros.SQUARED_RTOL * (lo / np.abs(values)) ** 2, 1e-12)
        assert np.all(gap <= promised), gap.max()
    # the module's 2n + 1 rows are the pencil written again here (unbalanced)
    unbalanced = _odd_part_pencil_zeros(loop)
    gap = np.min(np.abs(unbalanced[:, None] - in_range[1][None, :]), axis=0)
    assert np.all(gap <= 1e-9 * np.abs(in_range[1]))


def test_a_range_reaching_too_low_takes_the_odd_parts_own_pencil(monkeypatch) -> None:
    """``L = 1 / ((s + 1e-3)(s + 1)(s + 1e3))``: its range starts at 1e-5 rad/s, where the
    zeros of ``(A^2, B, C)`` would be found to ``eps |A^2| / w^2`` relative (``|A^2|`` about
    1e6 1/s^2: of order one there), so the ``2n + 1`` rows are used; its crossover is the
    grid's."""
    p = np.array([1e-3, 1.0, 1e3])
    A = np.diag(-p) + np.diag([1.0, 1.0], 1)  # a chain of three first-order lags
    loop = OpenLoop(A=A, B=np.array([0.0, 0.0, 1.0]), C=np.array([1.0, 0.0, 0.0]), gain=-1.0)
    rows = _pencil_rows(monkeypatch)
    assert default_frequency_range(loop)[0] == pytest.approx(1e-5)
    assert _same(loop) == (1, 0)
    assert rows and set(rows) == {7}


def test_a_zero_of_the_loop_on_the_axis_is_not_a_crossover() -> None:
    """``L = K (s^2 + 4) / (s + 1)^3``: ``L(2j) = 0``, a zero of the odd part where the phase
    jumps by 180 deg without crossing; the crossovers are the grid's."""
    loop = _cubic(2.0, zero=2.0)
    zeros = phase_zeros.odd_part_zeros(loop)
    assert zeros is not None and np.min(np.abs(zeros - 2j)) < 1e-9
    found = phase_zeros.phase_crossovers(loop)
    assert found is not None
    assert all(abs(w - 2.0) > 1e-3 for w, _ in found)
    assert [w for w, _ in found] == pytest.approx([w for w, _ in _grid(loop)], rel=1e-12)


def test_an_even_loop_is_left_to_the_grid(monkeypatch) -> None:
    """``L = 1 / (s^2 + 1)`` is real on the whole axis: the odd part is identically zero,
    its pencil singular, and the smallest margin is the grid's."""
    loop = OpenLoop(
        A=np.array([[0.0, 1.0], [-1.0, 0.0]]), B=np.array([0.0, 1.0]), C=np.array([1.0, 0.0]),
        gain=-1.0,
    )  # fmt: skip
    assert phase_zeros.odd_part_zeros(loop) is None
    assert phase_zeros.phase_crossovers(loop) is None
    calls = []
    monkeypatch.setattr(crossovers, "smallest_gain_margin_db", lambda *a: calls.append(a) or 1.5)
    assert phase_zeros.smallest_gain_margin_db(loop) == 1.5 and len(calls) == 1


def test_the_range_bounds_the_crossovers() -> None:
    loop = _cubic(2.0)
    assert phase_zeros.phase_crossovers(loop, 2.0, 10.0) == []
    assert len(phase_zeros.phase_crossovers(loop, 1.0, 2.0) or []) == 1
    with pytest.raises(ValueError, match="empty or inverted"):
        phase_zeros.phase_crossovers(loop, 2.0, 1.0)


def test_the_schur_form_is_the_grids() -> None:
    """The crossovers are evaluated on the grid's own Schur form, to the bit (the balancing
    computed once for the zeros and the form)."""
    from servoelastic.margins.frequency_response import SchurLoop, _balancing

    vehicle = load_case(None)
    loop = open_loop(build_loop_models(vehicle)["pitch"], 6.0e4)
    mine, theirs = SchurLoop.from_loop(loop, _balancing(loop)), SchurLoop.from_loop(loop)
    for name in ("T", "b", "c"):
        np.testing.assert_array_equal(getattr(mine, name), getattr(theirs, name))
    assert mine.gain == theirs.gain


@pytest.mark.skipif(np.finfo(np.longdouble).eps > 1e-18, reason="no extended precision")
@pytest.mark.parametrize(
    ("overrides", "channel", "q", "w"),
    [
        ([], "pitch", 60e3, 29.99),  # near the bundled pitch loop's first crossover
        ([], "roll", 40e3, 56.0),
        (["flight.roll_rate=20"], "pitch_yaw", 60e3, 30.0),
        (["flight.roll_rate=20"], "pitch_yaw", 10e3, 0.01),  # the Schur form: 1.6e-8 off
        (["flight.roll_rate=20"], "pitch_yaw", 50e3, 0.01),  # and 1.3e-8
    ],
)
def test_the_loop_evaluator_against_extended_precision(overrides, channel, q, w) -> None:
    """``loop_at``'s LU solve is within 1e-13 of ``L(j w)`` in extended precision near
    crossovers and at 0.01 rad/s on the spinning loop, where the Schur form's substitution
    is 1.6e-8 off (``python benchmarks/bench_study.py --phase-zeros`` prints both errors:
    the LU solve's 2e-16 to 5e-15)."""
    loop = open_loop(build_loop_models(load_case(None, overrides))[channel], q)
    reference = extended_precision_L(loop, 1j * w)
    got = phase_zeros.loop_at(loop)(1j * w)
    assert abs(got - reference) <= 1e-13 * abs(reference)


def test_the_loop_evaluator_on_a_pole_is_nan() -> None:
    loop = _cubic(2.0)
    assert math.isnan(phase_zeros.loop_at(loop)(-1.0 + 0j).real)
    assert phase_zeros.loop_at(loop)(1j * math.sqrt(3.0)) == pytest.approx(-2.0 / 8.0)

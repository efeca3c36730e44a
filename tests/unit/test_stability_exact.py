"""Exact crossings (bialternate and determinant pencils) against the refined sweep.

Independent model: :func:`servoelastic.stability.find_instabilities` on a tracked sweep
(eigenvalues on a grid, sign changes of the real parts, each bracket refined by root
finding). Both locate the same crossings; the sweep refines each to ~1e-12 relative and
the exact pencils are polished by Newton's method to rounding, so 1e-8 relative (the
issue's tolerance) leaves four decades. Roots at the grid's ends (the rigid-body double
zero at 0 Pa, defective) are left out: there neither method defines a direction.
"""

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from servoelastic.model.channel import ChannelModel
from servoelastic.stability import find_instabilities, sweep_roots
from servoelastic.stability.exact import (
    bialternate_sum,
    divergence_crossings,
    exact_crossings,
    flutter_crossings,
)
from servoelastic.stability.structural import deflate_structural
from servoelastic.stability.synthetic import vehicle_like_model

RTOL = 1e-8


def _interior(crossings, q):
    end = 1e-9 * (q[-1] - q[0])  # the rigid-body zero at 0 Pa comes out at ~1e-23 Pa
    return [c for c in crossings if q[0] + end < c.dynamic_pressure < q[-1] - end]


def _compare(model, q):
    sweep = _interior(find_instabilities(model, sweep_roots(model, q)), q)
    flutter, divergence = exact_crossings(deflate_structural(model.A0, model.A1), q[0], q[-1])
    exact = sorted(_interior(flutter + divergence, q), key=lambda c: c.dynamic_pressure)
    assert len(exact) == len(sweep)
    for e, s in zip(exact, sweep, strict=True):
        assert e.kind == s.kind and e.onset == s.onset
        assert e.dynamic_pressure == pytest.approx(s.dynamic_pressure, rel=RTOL)
        assert e.frequency / (2 * np.pi) == pytest.approx(s.frequency_hz, rel=RTOL, abs=1e-9)
    return len(exact)


def test_bialternate_sum_has_every_pairwise_sum():
    rng = np.random.default_rng(3)
    A = rng.standard_normal((7, 7))
    lam = np.linalg.eigvals(A)
    i, j = np.tril_indices(7, -1)
    sums = lam[i] + lam[j]
    got = np.linalg.eigvals(bialternate_sum(A))
    rows, cols = linear_sum_assignment(np.abs(sums[:, None] - got[None, :]))
    np.testing.assert_allclose(got[cols], sums[rows], atol=1e-12 * np.max(np.abs(lam)))


@pytest.mark.parametrize("bending_modes", [2, 4, 6])
def test_vehicle_like_models_same_crossings_as_the_sweep(bending_modes):
    model = vehicle_like_model(bending_modes)
    assert _compare(model, np.linspace(0.0, 4e5, 400)) >= 2


def test_bundled_example_same_crossings_as_the_sweep():
    from servoelastic.case.load import load_case
    from servoelastic.cli.margins import build_loop_models

    vehicle = load_case(None)
    model = build_loop_models(vehicle)["pitch"]
    assert _compare(model, vehicle.analysis.dynamic_pressure.values()) >= 3


@pytest.mark.parametrize("seed", range(5))
def test_random_pencils_same_crossings_as_the_sweep(seed):
    rng = np.random.default_rng(seed)
    n = 6
    A0 = rng.standard_normal((n, n)) - 2.0 * np.eye(n)
    A1 = rng.standard_normal((n, n)) * 1e-5
    names = tuple(f"s{k}" for k in range(n))
    model = ChannelModel("pitch", 1.0, A0, A1, names, names)
    assert _compare(model, np.linspace(0.0, 1e6, 1500)) >= 1


def test_two_pairs_crossing_close_together_exact_solution():
    """Exact solution: pairs ``(q - 1) +- 5j`` and ``(1.02 - q) +- 9j`` cross at 1 and 1.02.

    Both lie between two points of any grid coarser than 0.02; the pencil finds them with
    their frequencies and directions, whatever the grid.
    """
    w1, w2 = 5.0, 9.0
    A0 = np.zeros((4, 4))
    A1 = np.zeros((4, 4))
    A0[:2, :2] = [[-1.0, w1], [-w1, -1.0]]
    A1[:2, :2] = np.eye(2)
    A0[2:, 2:] = [[1.02, w2], [-w2, 1.02]]
    A1[2:, 2:] = -np.eye(2)
    flutter = flutter_crossings(A0, A1, 0.0, 3.0)
    assert [(round(c.dynamic_pressure, 12), c.onset) for c in flutter] == [
        (1.0, True),
        (1.02, False),
    ]
    assert [c.frequency for c in flutter] == pytest.approx([w1, w2], rel=1e-12)
    assert divergence_crossings(A0, A1, 0.0, 3.0) == []


def test_pair_at_the_origin_and_real_pairs_are_not_flutter():
    # roots +-sqrt(q): a real pair for q > 0 (sums to zero), a double zero at q = 0
    A0 = np.array([[0.0, 1.0], [0.0, 0.0]])
    A1 = np.array([[0.0, 0.0], [1.0, 0.0]])
    assert flutter_crossings(A0, A1, -1.0, 1.0) == []

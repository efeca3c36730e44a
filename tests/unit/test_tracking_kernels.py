"""The tracker's cost kernels against their formulas, by hand, and a batch of grids with
eigenvectors against the grids tracked one by one.

The module's statement (``stability/tracking.py``): the first pass pairs roots ``l`` and
``m`` at the cost ``|l - m| / (|l| + |m| + floor)``, ``floor`` a fraction
``DISTANCE_FLOOR`` of the next point's spectral radius, plus ``1 - |v^H w|`` for unit
eigenvectors. These pin the formulas themselves (a swapped operator in either changes the
numbers below by a factor of ten or more), which the tracked sweeps of the other tests do
not: on well separated roots any distance that grows with ``|l - m|`` pairs them alike.
"""

from __future__ import annotations

import numpy as np

from servoelastic.stability import tracking


def test_the_relative_distance_is_the_stated_formula() -> None:
    a = np.array([1e-6, 3.0 + 4.0j, 2.0])
    b = np.array([0.0, 3.0, -2.0])
    rho = np.array([10.0, 10.0, 10.0])
    floor = tracking.DISTANCE_FLOOR * 10.0
    expected = np.array([1e-6 / (1e-6 + floor), 4.0 / (5.0 + 3.0 + floor), 4.0 / (4.0 + floor)])
    np.testing.assert_allclose(tracking._relative_distance(a, b, rho), expected, rtol=1e-14)
    # by hand: the floor dominates a root near zero (1e-6 against 1e-5): 1/11, not 1/2
    assert abs(tracking._relative_distance(a, b, rho)[0] - 1.0 / 11.0) < 1e-12


def test_the_correlation_cost_is_one_less_the_overlap_of_unit_vectors() -> None:
    """Shape (batch, steps, n, n) with steps != n, so that an axis taken for another fails;
    ``cost[b, k, i, j] = 1 - |left[b, k, :, i]^H right[b, k, :, j]|``."""
    rng = np.random.default_rng(3)
    shape = (1, 3, 2, 2)
    left = rng.standard_normal(shape) + 1j * rng.standard_normal(shape)
    right = rng.standard_normal(shape) + 1j * rng.standard_normal(shape)
    left /= np.linalg.norm(left, axis=-2, keepdims=True)
    right /= np.linalg.norm(right, axis=-2, keepdims=True)
    cost = tracking._correlation_cost(left, right)
    for k in range(3):
        for i in range(2):
            for j in range(2):
                overlap = abs(np.vdot(left[0, k, :, i], right[0, k, :, j]))
                assert abs(cost[0, k, i, j] - (1.0 - min(overlap, 1.0))) < 1e-14


def test_a_batch_of_grids_with_vectors_is_each_grid_tracked() -> None:
    """Two grids of a 3-state pencil (the second's roots cross), their roots shuffled at
    every point, stacked, tracked with eigenvectors: the branch order of each is that of the
    grid tracked alone (and the two differ, so a batch that mixed them up would show)."""
    q = np.linspace(0.0, 2.0, 9)
    A0 = np.diag([-1.0, -2.0, -3.0])
    pencils = [np.diag([1.0, 0.0, -0.5]), np.diag([0.0, 1.5, 1.0])]
    rng = np.random.default_rng(7)
    values, vectors = [], []
    for A1 in pencils:
        w, v = np.linalg.eig(A0[None] + q[:, None, None] * A1[None])
        shuffle = np.argsort(rng.random((q.size, 3)), axis=-1)
        values.append(np.take_along_axis(w, shuffle, -1).astype(complex))
        vectors.append(np.take_along_axis(v, shuffle[:, None, :], -1).astype(complex))
    batch = tracking.track(np.stack(values), np.stack(vectors))
    alone = [tracking.track(w, v) for w, v in zip(values, vectors, strict=True)]
    np.testing.assert_array_equal(batch[0], alone[0])
    np.testing.assert_array_equal(batch[1], alone[1])
    assert not np.array_equal(alone[0], alone[1])
    # each branch is one diagonal entry, a straight line in q through the crossing
    for w, order in zip(values, alone, strict=True):
        branches = np.take_along_axis(w, order, -1)
        assert np.max(np.abs(np.diff(branches, 2, axis=0))) < 1e-12

"""Work the sweep and its refinement share instead of repeating, with the same numbers.

- :func:`servoelastic.stability.crossings.refine` solves each dynamic pressure's
  eigenproblem once (``brentq`` evaluates both bracket ends again, and its root is one of
  its evaluations): counted, and its crossing compared to the bit with the plain
  (unshared) refinement written out here.
- :func:`servoelastic.stability.tracking.track`'s corrector passes take the eigenvector
  correlations of the tracked vectors from the first pass's (the same vectors, rows in
  branch order): compared with the corrector that recomputes them, on synthetic grids
  where the eigenvector term decides some assignments.
- :class:`servoelastic.stability.refinement.RefineCache` shares the refined brackets of one
  pencil between the prefixes of one grid (the gain study's prefix onsets): the same
  crossings as without it, each bracket's eigenproblems solved once.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from scipy.optimize import brentq

from servoelastic.model.channel import ChannelModel
from servoelastic.stability import crossings as crossings_module
from servoelastic.stability import tracking
from servoelastic.stability.crossings import QBAR_RTOL, Crossing, refine, resolved_crossings
from servoelastic.stability.gain_study import _block_solver
from servoelastic.stability.prefix_onsets import lowest_onsets, prefix_onsets
from servoelastic.stability.refinement import RefineCache
from servoelastic.stability.sign_changes import sign_changes
from servoelastic.stability.structural import deflate_structural
from servoelastic.stability.sweep import sweep_roots
from servoelastic.stability.synthetic import hump_model, section_model, vehicle_like_model


def _plain_refine(deflation, q, roots, tol, change) -> Crossing:
    """The refinement with every evaluation solved (no shared solves)."""
    a, b = change.start, change.stop
    qa, qb = float(q[a]), float(q[b])
    la, lb = complex(roots[a, change.branch]), complex(roots[b, change.branch])

    def continued(qq: float) -> complex:
        guess = la + (qq - qa) / (qb - qa) * (lb - la)
        values = np.linalg.eigvals(deflation.A0 + qq * deflation.A1)
        return complex(values[np.argmin(np.abs(values - guess))])

    fa, fb = continued(qa).real, continued(qb).real
    if fa == 0.0:
        qc = qa
    elif fb == 0.0:
        qc = qb
    elif np.sign(fa) == np.sign(fb):
        qc = qa
    else:
        qc = float(brentq(lambda x: continued(x).real, qa, qb, xtol=1e-300, rtol=QBAR_RTOL))
    root = continued(qc)
    if abs(root.imag) <= float(np.interp(qc, q, tol)):
        return Crossing("divergence", qc, complex(root.real, 0.0))
    return Crossing("flutter", qc, root)


@pytest.mark.parametrize(
    ("model", "grid"),
    [
        (hump_model(), np.linspace(0.0, 800.0, 41)),
        (vehicle_like_model(), np.linspace(0.0, 2.0e5, 81)),
    ],
)
def test_refine_solves_each_dynamic_pressure_once_with_the_same_crossing(
    model, grid, monkeypatch
) -> None:
    sweep = sweep_roots(model, grid)
    deflation = deflate_structural(model.A0, model.A1)
    changes = [
        c
        for c in sign_changes(sweep.roots, sweep.zero_tolerance, sweep.structural)
        if c.branch < deflation.A0.shape[0]
    ]
    assert changes, "the model must cross the axis on the grid"
    original = np.linalg.eigvals
    for change in changes:
        expected = _plain_refine(deflation, grid, sweep.roots, sweep.zero_tolerance, change)
        solved: list[bytes] = []

        def counting(matrix, solved=solved):
            solved.append(np.asarray(matrix).tobytes())
            return original(matrix)

        monkeypatch.setattr(crossings_module.np.linalg, "eigvals", counting)
        found = refine(deflation, grid, sweep.roots, sweep.zero_tolerance, change)
        monkeypatch.setattr(crossings_module.np.linalg, "eigvals", original)
        assert found == expected  # to the bit
        assert len(solved) == len(set(solved)) >= 2  # each matrix once, both ends included


def _recomputing_track(roots, vectors, passes=2):
    """:func:`tracking.track` whose corrector recomputes the tracked vectors'
    correlations (no sharing with the first pass), for one grid."""
    flat, vflat = roots[None], vectors[None]
    rho = np.max(np.abs(flat), axis=-1)[:, 1:, None, None]
    cost = tracking._relative_distance(flat[:, :-1, :, None], flat[:, 1:, None, :], rho)
    cost = cost + tracking._correlation_cost(vflat[:, :-1], vflat[:, 1:])
    first_step = cost[:, :1].copy()
    order = tracking._compose(tracking._assign(cost), None)
    for _ in range(passes):
        tracked = np.take_along_axis(flat, order, axis=-1)
        step = np.concatenate([np.zeros_like(tracked[:, :1]), np.diff(tracked, axis=1)[:, :-1]], 1)
        predicted = tracked[:, :-1] + step
        scale = (
            np.abs(step)
            + tracking.STEP_FLOOR * np.abs(predicted)
            + tracking.DISTANCE_FLOOR * rho[..., 0]
        )
        cost = np.abs(predicted[..., :, None] - flat[:, 1:, None, :]) / scale[..., :, None]
        moved = np.take_along_axis(vflat[:, :-1], order[:, :-1, None, :], axis=-1)
        cost = cost + tracking.CORRELATION_WEIGHT * tracking._correlation_cost(moved, vflat[:, 1:])
        cost[:, :1] = first_step
        new = tracking._compose(tracking._assign(cost), order)
        if np.array_equal(new, order):
            break
        order = new
    return order[0]


def _contested_grid(seed: int, nq: int = 40, n: int = 6):
    """Branches that move a few times their spacing over the grid, with noise near their
    spacing, shuffled at every point, each with its own slowly turning eigenvector: the
    assignments are contested, and the corrector's eigenvector term decides some."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0.0, 1.0, nq)

    def normal(*shape):
        return rng.standard_normal(shape) + 1j * rng.standard_normal(shape)

    true = normal(n)[None] + 3.0 * t[:, None] * normal(n)[None] + 0.15 * normal(nq, n)
    vectors = normal(n, n)[None] + 0.05 * normal(nq, n, n)
    vectors /= np.linalg.norm(vectors, axis=1, keepdims=True)
    shuffle = np.argsort(rng.random((nq, n)), axis=-1)
    return (
        np.take_along_axis(true, shuffle, axis=-1),
        np.take_along_axis(vectors, shuffle[:, None, :], axis=-1),
    )


SEEDS = range(20)


@pytest.mark.parametrize("seed", SEEDS)
def test_corrector_shares_the_first_pass_correlations(seed: int) -> None:
    roots, vectors = _contested_grid(seed)
    assert np.array_equal(tracking.track(roots, vectors), _recomputing_track(roots, vectors))


def test_the_contested_grids_depend_on_the_corrector_correlations(monkeypatch) -> None:
    """Without the corrector's eigenvector term some of the grids track otherwise: the
    comparison above tests that term."""
    orders = [tracking.track(*_contested_grid(seed)) for seed in SEEDS]
    monkeypatch.setattr(tracking, "CORRELATION_WEIGHT", 0.0)
    changed = [
        not np.array_equal(order, tracking.track(*_contested_grid(seed)))
        for seed, order in zip(SEEDS, orders, strict=True)
    ]
    assert sum(changed) >= 3


def _found(deflation, q, sweep, stop, cache=None):
    groups = resolved_crossings(
        deflation,
        q[:stop],
        sweep.roots[:stop],
        sweep.zero_tolerance[:stop],
        sweep.structural,
        cache=cache,
    )
    return [f for group in groups for f in group]


@pytest.mark.parametrize(
    ("model", "grid", "stops"),
    [
        (vehicle_like_model(), np.linspace(0.0, 2.0e5, 81), (30, 60, 81)),
        (hump_model(), np.linspace(0.0, 800.0, 41), (18, 41)),
        (section_model(), np.linspace(0.0, 3000.0, 31), (15, 22, 31)),
    ],
)
def test_refine_cache_shares_brackets_between_prefixes(model, grid, stops, monkeypatch) -> None:
    """The crossings of growing prefixes of one grid with one :class:`RefineCache` are the
    uncached ones (every field, to the bit), and a longer prefix solves no eigenproblem
    for a bracket a shorter one refined, nor the pencil's generalised eigenvalues again."""
    sweep = sweep_roots(model, grid)
    deflation = deflate_structural(model.A0, model.A1)
    expected = [_found(deflation, grid, sweep, stop) for stop in stops]
    solves: list[int] = []
    original = np.linalg.eigvals

    def counting(matrix):
        solves[-1] += 1
        return original(matrix)

    pencils: list[int] = [0]
    plain_pencil = crossings_module.pencil_roots

    def counting_pencil(A0, A1):
        pencils[0] += 1
        return plain_pencil(A0, A1)

    resolves = [0]
    plain_resolve = crossings_module._resolve

    def counting_resolve(*args):
        resolves[0] += 1
        return plain_resolve(*args)

    monkeypatch.setattr(crossings_module.np.linalg, "eigvals", counting)
    monkeypatch.setattr(crossings_module, "pencil_roots", counting_pencil)
    monkeypatch.setattr(crossings_module, "_resolve", counting_resolve)
    plain = []
    for stop in (stops[0], stops[-1]):  # uncached: the first prefix and the whole grid
        solves.append(0)
        _found(deflation, grid, sweep, stop)
        plain.append(solves.pop())
    plain_resolves, pencils[0], resolves[0] = resolves[0], 0, 0
    cache = RefineCache()
    for stop, want in zip(stops, expected, strict=True):
        solves.append(0)
        assert _found(deflation, grid, sweep, stop, cache) == want
    monkeypatch.setattr(crossings_module.np.linalg, "eigvals", original)
    assert pencils[0] == 1
    assert resolves[0] == plain_resolves // 2  # a swept interval of the first prefix: once
    assert cache.refined or cache.resolved
    # every bracket once: the prefixes together solve what the whole grid alone does, and
    # the whole grid after the first prefix only what the first prefix did not
    assert sum(solves) == plain[1]
    assert 0 < plain[0] and sum(solves[1:]) == plain[1] - plain[0]


def _two_sections(first: float, second: float) -> ChannelModel:
    """Two uncoupled sections (:func:`section_model`) diverging at ``first`` and
    ``second`` Pa (``wp^2 / moment_slope``, moment slope 0.5): two intervals in which a
    pair meets on the real axis and one of its roots diverges."""
    parts = [section_model(pitch_frequency=float(np.sqrt(0.5 * q))) for q in (first, second)]
    A0 = scipy.linalg.block_diag(*(p.A0 for p in parts))
    A1 = scipy.linalg.block_diag(*(p.A1 for p in parts))
    names = tuple(f"{n}-{k}" for k, p in enumerate(parts) for n in p.state_names)
    labels = tuple(label for p in parts for label in p.state_labels)
    return ChannelModel("pitch", 1.0, A0, A1, names, labels)


def test_refine_cache_keeps_each_swept_interval_apart() -> None:
    model = _two_sections(1250.0, 2000.0)
    grid = np.linspace(0.0, 3000.0, 31)
    sweep = sweep_roots(model, grid)
    deflation = deflate_structural(model.A0, model.A1)
    cache = RefineCache()
    found = _found(deflation, grid, sweep, grid.size, cache)
    assert found == _found(deflation, grid, sweep, grid.size)
    assert [round(f.crossing.dynamic_pressure, 6) for f in found] == [1250.0, 2000.0]
    assert len(cache.resolved) == 2


def test_prefix_onsets_keeps_each_pencils_refinements_apart(monkeypatch) -> None:
    """A block of pencils that diverge at different dynamic pressures: the early-stopped
    onsets of each are its own uncached whole-grid onsets, each pencil's generalised
    eigenvalues solved once for it."""
    grid = np.linspace(0.0, 3000.0, 61)
    models = [_two_sections(q, 2600.0) for q in (900.0, 1500.0, 2100.0)]
    block = [deflate_structural(m.A0, m.A1) for m in models]
    solve, _, _ = _block_solver(block, grid)
    pencils: list[bytes] = []
    plain_pencil = crossings_module.pencil_roots

    def counting_pencil(A0, A1):
        pencils.append(A0.tobytes())
        return plain_pencil(A0, A1)

    monkeypatch.setattr(crossings_module, "pencil_roots", counting_pencil)
    onsets = prefix_onsets(block, grid, solve, 5)
    monkeypatch.setattr(crossings_module, "pencil_roots", plain_pencil)
    assert sorted(pencils) == sorted(d.A0.tobytes() for d in block)
    for deflation, model, (flutter, divergence) in zip(block, models, onsets, strict=True):
        sweep = sweep_roots(model, grid)
        want = lowest_onsets(deflation, grid, sweep.roots, sweep.zero_tolerance, sweep.structural)
        assert (flutter, divergence) == want
        assert divergence is not None

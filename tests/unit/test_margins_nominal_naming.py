"""The shared nominal eigenpairs name a study's phase rows exactly as a fresh sweep does.

Independent computation: :func:`servoelastic.stability.sweep.sweep_roots` on each row's own
naming path (what every phase row cost before the eigenpairs were shared). The names must
be identical (a name is a string: no tolerance) and the tracked roots equal to rounding
(1e-12 relative: both are the same LAPACK calls on the same matrices; only the batching
differs).
"""

import numpy as np
import pytest

from servoelastic.margins.crossing_roots import naming_path
from servoelastic.margins.nominal_naming import NominalRoots
from servoelastic.stability.sweep import sweep_roots


@pytest.fixture(scope="module")
def example():
    from servoelastic.case.load import load_case
    from servoelastic.cli.margins import build_loop_models

    vehicle = load_case(None)
    models = build_loop_models(vehicle)
    grid = vehicle.analysis.dynamic_pressure.values()
    return {name: models[name] for name in ("pitch", "roll")}, grid


@pytest.mark.parametrize("block_bytes", [None, 50_000])
@pytest.mark.parametrize("channel", ["pitch", "roll"])
def test_sweep_to_equals_a_fresh_sweep(example, channel, block_bytes, monkeypatch):
    """Also with sweeps streamed in small blocks (50 kB: a few dozen points per block, as a
    66-state model on a long grid streams): the rows' paths are tracked in the same blocks."""
    if block_bytes is not None:
        import importlib

        sweep_module = importlib.import_module("servoelastic.stability.sweep")
        monkeypatch.setattr(sweep_module, "TRACK_BYTES", block_bytes)
    models, grid = example
    nominal = NominalRoots.on_grid(models[channel], grid)
    # off the grid, on a grid point, next to the start (a two-point path), at the end
    for q in (0.37 * grid[-1], grid[len(grid) // 2], 0.5 * (grid[0] + grid[1]), grid[-1]):
        path, _ = naming_path(grid, q)
        fresh = sweep_roots(models[channel], path)
        shared = nominal.sweep_to(path)
        assert shared.branch_labels == fresh.branch_labels
        np.testing.assert_array_equal(shared.structural, fresh.structural)
        scale = np.max(np.abs(fresh.roots))
        np.testing.assert_allclose(shared.roots, fresh.roots, rtol=0, atol=1e-12 * scale)


def test_study_names_unchanged_by_sharing(example):
    from servoelastic.margins.study import analyse_loop

    models, grid = example
    model = models["pitch"]
    nominal = NominalRoots.on_grid(model, grid)
    phase_rows = 0
    for q in (2e4, 6.3e4, 1e5):
        shared = analyse_loop(model, q, naming_grid=grid, nominal=nominal).margins
        fresh = analyse_loop(model, q, naming_grid=grid).margins
        assert [p.branch for p in shared.phase_margins] == [p.branch for p in fresh.phase_margins]
        assert [g.branch for g in shared.gain_margins] == [g.branch for g in fresh.gain_margins]
        phase_rows += len(shared.phase_margins)
    assert phase_rows > 0


@pytest.mark.parametrize("channel", ["pitch", "roll"])
def test_sweep_to_equals_a_fresh_sweep_along_the_grid(example, channel):
    """Each row's path is the grid's tracked prefix plus one tracking step: on 40 rows
    spread over the whole grid (on grid points, between them, next to the start) the names,
    the structural flags and the roots are a fresh sweep's of the row's own path."""
    models, grid = example
    nominal = NominalRoots.on_grid(models[channel], grid)
    rows = np.concatenate([grid[2::20], 0.5 * (grid[1:-1:20] + grid[2::20]), grid[-1:]])
    for q in rows:
        path, _ = naming_path(grid, q)
        fresh = sweep_roots(models[channel], path)
        shared = nominal.sweep_to(path)
        assert shared.branch_labels == fresh.branch_labels, q
        np.testing.assert_array_equal(shared.structural, fresh.structural)
        scale = np.max(np.abs(fresh.roots))
        np.testing.assert_allclose(shared.roots, fresh.roots, rtol=0, atol=1e-12 * scale)

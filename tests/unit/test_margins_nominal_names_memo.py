"""``NominalRoots.sweep_to`` names a study's paths once per distinct reading.

The names of a naming path are read from its first point, the roots at its first two
points, its structural flags and the first point's eigenvectors; the paths of one study's
rows share all but (at most) the flags, so ``sweep_to`` keeps the names by those bits and
a second path with the same ones takes them. Independent computation: every path swept
afresh by ``sweep_roots``, compared to the bit, on the spinning coupled channel (whirl
names) and the plain pitch channel, at the rows' dynamic pressures between grid points
and beyond the grid.
"""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.margins.crossing_roots import naming_path
from servoelastic.margins.nominal_naming import NominalRoots
from servoelastic.stability.sweep import sweep_roots, thinned_grid


def _model(sets: list[str], channel: str):
    from servoelastic.case.load import load_case
    from servoelastic.cli.margins import build_loop_models

    vehicle = load_case(
        None, [*sets, "analysis.bending_modes=2", "analysis.dynamic_pressure.points=41"]
    )
    models = build_loop_models(vehicle)
    return models[channel], thinned_grid(vehicle.analysis.dynamic_pressure.values(), 41)


@pytest.mark.parametrize(
    ("sets", "channel"), [(["flight.roll_rate=20"], "pitch_yaw"), ([], "pitch")]
)
def test_every_path_has_the_names_of_its_own_sweep(sets: list[str], channel: str) -> None:
    model, grid = _model(sets, channel)
    nominal = NominalRoots.on_grid(model, grid)
    qs = [*(0.5 * (grid[1:] + grid[:-1]))[1::3], float(grid[-1]) * 1.2]
    for q in qs:
        path, _ = naming_path(grid, q)
        shared, fresh = nominal.sweep_to(path), sweep_roots(model, path)
        assert shared.branch_labels == fresh.branch_labels, q
        np.testing.assert_array_equal(shared.roots, fresh.roots)
        np.testing.assert_array_equal(shared.structural, fresh.structural)
    # the names were read once per distinct reading, fewer times than there are paths
    assert 1 <= len(nominal._names) < len(qs)


def test_paths_that_differ_in_their_first_points_are_named_apart() -> None:
    """A path from another first point (or with other roots there) is not given a kept
    name: the reading's bits are part of its key."""
    model, grid = _model(["flight.roll_rate=20"], "pitch_yaw")
    nominal = NominalRoots.on_grid(model, grid)
    path, _ = naming_path(grid, float(0.5 * (grid[5] + grid[6])))
    first = nominal.sweep_to(path)
    roots = np.asarray(first.roots)
    labels = nominal._labels(path, roots, np.asarray(first.structural))
    assert labels == first.branch_labels and len(nominal._names) == 1
    # the second point's roots exchanged: other names (or at least another reading)
    swapped = roots.copy()
    swapped[1] = roots[1][::-1]
    nominal._labels(path, swapped, np.asarray(first.structural))
    assert len(nominal._names) == 2
    flags = np.asarray(first.structural).copy()
    flags[0] = not flags[0]
    nominal._labels(path, roots, flags)
    assert len(nominal._names) == 3
    nominal._labels(path + 1.0, roots, np.asarray(first.structural))
    assert len(nominal._names) == 4
    nominal._labels(path, roots * (1 + 1e-15j), np.asarray(first.structural))
    assert len(nominal._names) == 5

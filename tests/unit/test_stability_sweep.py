"""Unit tests of the batched, tracked, labelled root sweep."""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.stability import sweep_roots
from servoelastic.stability.structural import deflate_structural
from servoelastic.stability.synthetic import (
    hump_model,
    section_model,
    vehicle_like_model,
    with_held_integrator,
)


def _sorted(values: np.ndarray) -> np.ndarray:
    return np.sort_complex(np.round(values, 9))


def test_sweep_roots_are_the_eigenvalues_at_every_point() -> None:
    """Batched sweep equals one eigvals call per point (set equality, up to round-off)."""
    model = vehicle_like_model(bending_modes=3)
    q = np.linspace(0.0, 8e4, 9)
    sweep = sweep_roots(model, q)
    assert sweep.roots.shape == (9, model.n_states)
    for k, qk in enumerate(q):
        direct = np.linalg.eigvals(model.state_matrix(qk))
        scale = np.max(np.abs(direct))
        for root in sweep.roots[k]:
            assert np.min(np.abs(direct - root)) <= 1e-8 * scale


def test_labels_name_the_mode_each_branch_starts_from() -> None:
    """At qbar = 0 the vehicle-like model's modes are decoupled from the loop: each
    bending pair is named after its mode, with a ``(conj)`` partner; labels are unique."""
    model = vehicle_like_model(bending_modes=6)
    sweep = sweep_roots(model, np.linspace(0.0, 1e4, 11))
    labels = sweep.branch_labels
    assert len(set(labels)) == len(labels) == model.n_states
    for i in range(1, 7):
        j = labels.index(f"bending-{i}")
        assert sweep.roots[0, j].imag > 0
        assert labels.index(f"bending-{i} (conj)") >= 0
    expected_hz = 20.0 * (1 + 1.75 * np.arange(6)) ** 1.3
    got = [sweep.frequency_hz[0, labels.index(f"bending-{i + 1}")] for i in range(6)]
    np.testing.assert_allclose(got, expected_hz, rtol=5e-3)  # damping 0.02 shifts them a bit
    assert {"rigid", "rigid #2", "actuator", "sensor", "sensor (conj)"} <= set(labels)


def test_tracking_follows_a_root_through_a_coincident_point() -> None:
    """In the section model the pitch pair's frequency falls through the heave frequency
    (10 rad/s at qbar = 1050 Pa, a grid point, where the two pairs coincide): the heave
    branch must stay at 10 rad/s (its equation does not depend on qbar)."""
    model = section_model()
    sweep = sweep_roots(model, np.linspace(0.0, 1200.0, 121))
    heave = sweep.branch("bending-1")
    np.testing.assert_allclose(np.abs(heave.imag), np.sqrt(100.0 - 0.01), rtol=1e-9)
    pitch = sweep.branch("torsion-1")
    assert np.all(np.diff(np.abs(pitch.imag)) < 0.0)


def test_branches_are_continuous_on_the_hump_model() -> None:
    """Each step along a branch is no larger than the exact motion allows: away from the
    two exceptional points the roots move ``|d delta| = 0.05`` rad/s per step; at them
    ``sqrt(c^2 - delta^2)`` moves by at most ``sqrt(2 c |d delta|) = 0.316`` rad/s. A swap
    between the two pairs would jump by about ``2 w = 60`` rad/s."""
    sweep = sweep_roots(hump_model(), np.linspace(0.0, 800.0, 161))
    steps = np.abs(np.diff(sweep.roots, axis=0))
    assert np.max(steps) <= np.sqrt(2 * 1.0 * 0.05) + 0.05


def test_damping_ratio_and_frequency() -> None:
    """zeta = -Re/|lambda|, f = |Im|/(2 pi); an exact zero root has zero damping ratio."""
    model = with_held_integrator(section_model(), feedback=0.0)
    sweep = sweep_roots(model, np.array([0.0, 1.0]))
    lam = sweep.roots[0]
    nonzero = np.abs(lam) > 0
    np.testing.assert_allclose(
        sweep.damping_ratio[0][nonzero], -lam.real[nonzero] / np.abs(lam[nonzero])
    )
    assert np.all(sweep.damping_ratio[0][~nonzero] == 0.0)
    np.testing.assert_allclose(sweep.frequency_hz, np.abs(sweep.roots.imag) / (2 * np.pi))


def test_structural_zeros_are_deflated_and_flagged() -> None:
    """The held integrator (a common left null vector) and the unread angle (a common
    right null vector) are both found exactly, flagged, and stored as exact zeros."""
    model = with_held_integrator(section_model(), feedback=0.3)
    deflation = deflate_structural(model.A0, model.A1)
    assert deflation.n_structural == 2
    sweep = sweep_roots(model, np.linspace(0.0, 2000.0, 21))
    assert int(np.sum(sweep.structural)) == 2
    assert np.all(sweep.roots[:, sweep.structural] == 0.0)
    # the deflated pencil keeps every other root of the full one
    q = 700.0
    full = np.linalg.eigvals(model.state_matrix(q))
    reduced = np.linalg.eigvals(deflation.A0 + q * deflation.A1)
    moving = full[np.abs(full) > 1e-8 * np.max(np.abs(full))]
    np.testing.assert_allclose(_sorted(moving), _sorted(reduced), atol=1e-7)


def test_the_loop_integrator_is_structural_at_every_gain() -> None:
    """The actuator integrator behind the sensor's zero (docs/theory.md, "Structural zero roots")
    is structural
    with the loop open (gain 0) and closed."""
    model = vehicle_like_model(bending_modes=2)
    for gain in (0.0, 1.0, 5.0):
        sweep = sweep_roots(model.with_gain(gain), np.linspace(0.0, 5e4, 11))
        assert int(np.sum(sweep.structural)) == 1
        assert sweep.branch_labels[int(np.flatnonzero(sweep.structural)[0])].startswith("actuator")


@pytest.mark.parametrize("grid", [[0.0], [1.0, 0.5], [0.0, np.nan]])
def test_bad_grid_is_rejected(grid: list[float]) -> None:
    """A grid must be ascending, finite, at least two points."""
    with pytest.raises(ValueError, match="dynamic_pressure"):
        sweep_roots(section_model(), np.array(grid))


@pytest.mark.parametrize(
    ("model", "grid"),
    [
        (section_model(), np.linspace(0.0, 1200.0, 121)),  # a coincident point at 1050 Pa
        (hump_model(), np.linspace(0.0, 800.0, 161)),  # two exceptional points
        (vehicle_like_model(bending_modes=4), np.linspace(0.0, 4e5, 201)),
    ],
)
def test_a_sweep_streamed_in_blocks_is_the_same(
    monkeypatch: pytest.MonkeyPatch, model: object, grid: np.ndarray
) -> None:
    """A block budget of one byte (three points per block, each block continuing the last
    two points of the one before) gives bit for bit the roots and names of the whole grid
    tracked at once: the blocks bound the memory, not the branches. A seam without the
    overlap (the prediction restarted at each block) swaps branches of the vehicle model."""
    import importlib

    module = importlib.import_module("servoelastic.stability.sweep")  # not the function
    whole = sweep_roots(model, grid)  # type: ignore[arg-type]
    monkeypatch.setattr(module, "TRACK_BYTES", 1)
    streamed = sweep_roots(model, grid)  # type: ignore[arg-type]
    np.testing.assert_array_equal(streamed.roots, whole.roots)
    assert streamed.branch_labels == whole.branch_labels


def test_thinned_grid_keeps_the_ends_and_bounds_the_points() -> None:
    """A short grid is returned as is; a long one keeps every k-th point, its first and
    last included, in at most the points asked (6,401 -> 401: every 16th)."""
    from servoelastic.stability.sweep import thinned_grid

    short = np.linspace(0.0, 6e5, 401)
    np.testing.assert_array_equal(thinned_grid(short, 401), short)
    long = np.linspace(0.0, 6e5, 6401)
    thin = thinned_grid(long, 401)
    assert thin.size == 401
    np.testing.assert_array_equal(thin, long[::16])
    odd = thinned_grid(long[:-3], 401)  # 6,398 points: the last one appended
    assert odd.size <= 401 and odd[0] == long[0] and odd[-1] == long[-4]
    assert np.all(np.isin(odd, long)) and np.all(np.diff(odd) > 0)

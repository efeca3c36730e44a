"""Unit tests of the instability crossings: kinds, directions, refinement, structural zeros."""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.model.channel import ChannelModel
from servoelastic.stability import find_instabilities, sweep_roots
from servoelastic.stability.synthetic import (
    hump_crossings,
    hump_model,
    permuted,
    random_model,
    section_model,
    vehicle_like_model,
    with_held_integrator,
)


def _find(model: ChannelModel, q: np.ndarray) -> tuple:
    return find_instabilities(model, sweep_roots(model, q))


def test_hump_mode_gives_onset_and_recovery_exactly() -> None:
    """Exact solution of the hump model (see ``hump_model``): unstable for
    ``qbar`` in [313.397..., 486.602...] Pa at 30/(2 pi) Hz. Refined to brentq's
    tolerance, so 1e-9 relative is far inside the 1e-6 the issue asks for."""
    onset, recovery, frequency = hump_crossings()
    found = _find(hump_model(), np.linspace(0.0, 800.0, 41))
    assert [(i.kind, i.onset) for i in found] == [("flutter", True), ("flutter", False)]
    assert found[0].dynamic_pressure == pytest.approx(onset, rel=1e-9)
    assert found[1].dynamic_pressure == pytest.approx(recovery, rel=1e-9)
    assert found[0].frequency_hz == pytest.approx(frequency, rel=1e-9)
    assert found[0].branch == found[1].branch
    assert not found[0].branch.endswith("(conj)")


def test_section_divergence_is_exact() -> None:
    """det(K - qbar E) = 0 at qbar = wp^2/moment_slope = 1250 Pa (``section_model``);
    the divergence comes from the generalised eigenvalues, so it is exact to round-off.
    The branch is the pitch (torsion) mode whose stiffness the load removes."""
    found = _find(section_model(), np.linspace(0.0, 2000.0, 57))
    assert len(found) == 1
    (div,) = found
    assert (div.kind, div.onset, div.frequency_hz) == ("divergence", True, 0.0)
    assert div.dynamic_pressure == pytest.approx(1250.0, rel=1e-12)
    assert div.branch.startswith("torsion-1")


def test_structural_zeros_never_reported_and_change_nothing() -> None:
    """A held integrator that does not act back (docs/theory.md, "Structural zero roots") adds two
    roots at
    exactly zero for every qbar: the crossings are those of the model without it.

    The hump model's two modes meet at an exceptional point (equal damping: a double root
    with one eigenvector), after which which of them carries the unstable root is decided
    by round-off, so its branch name is not compared."""
    cases = [
        (section_model(), np.linspace(0.0, 2000.0, 61), True),
        (hump_model(), np.linspace(0.0, 800.0, 61), False),
        (random_model(7, 3), np.linspace(0.0, 1.0, 61), True),
    ]
    for model, q, named in cases:
        plain = _find(model, q)
        held = _find(with_held_integrator(model, feedback=0.0), q)
        assert len(plain) > 0
        assert [(i.kind, i.onset, i.branch if named else "") for i in held] == [
            (i.kind, i.onset, i.branch if named else "") for i in plain
        ]
        np.testing.assert_allclose(
            [i.dynamic_pressure for i in held], [i.dynamic_pressure for i in plain], rtol=1e-8
        )


def test_coupled_structural_zeros_are_not_instabilities() -> None:
    """With the integrator acting back the zero roots remain exactly (a left and a right
    null vector) but no crossing is ever named after them."""
    model = with_held_integrator(section_model(), feedback=0.5)
    sweep = sweep_roots(model, np.linspace(0.0, 3000.0, 101))
    structural = {sweep.branch_labels[j] for j in np.flatnonzero(sweep.structural)}
    assert len(structural) == 2
    for q in (0.0, 1500.0, 3000.0):
        lam = np.linalg.eigvals(model.state_matrix(q))
        assert np.sum(np.abs(lam) < 1e-9 * np.max(np.abs(lam))) == 2
    found = find_instabilities(model, sweep)
    assert all(i.branch not in structural for i in found)


def _rigid_pair(moment_slope: float) -> ChannelModel:
    """Rigid pitch without aerodynamic load at qbar = 0: alpha' = q, q' = M qbar alpha,
    a defective double root at zero at qbar = 0 (``moment_slope`` < 0: stable)."""
    A0 = np.array([[0.0, 1.0], [0.0, 0.0]])
    A1 = np.array([[-1e-3, 0.0], [moment_slope, -1e-4]])
    return ChannelModel("pitch", 1.0, A0, A1, ("alpha", "q"), ("rigid", "rigid"))


def test_root_leaving_zero_into_the_left_half_plane_is_not_an_instability() -> None:
    """Statically stable: both roots leave the origin into the left half plane."""
    assert _find(_rigid_pair(-1e-2), np.linspace(0.0, 100.0, 51)) == ()


def test_root_leaving_zero_into_the_right_half_plane_is_an_onset_at_zero() -> None:
    """Statically unstable: lambda ~ +sqrt(M qbar): divergence from qbar = 0."""
    found = _find(_rigid_pair(1e-2), np.linspace(0.0, 100.0, 51))
    assert [(i.kind, i.onset) for i in found] == [("divergence", True)]
    assert found[0].dynamic_pressure == 0.0


def test_refined_crossings_agree_with_a_ten_times_finer_sweep() -> None:
    """The same crossings come out of a grid 10x finer, to 1e-6 relative; and the
    finer grid's sign changes (its own brackets) contain the coarse refined values."""
    cases = [
        (hump_model(), np.linspace(0.0, 800.0, 21)),
        (section_model(), np.linspace(0.0, 2000.0, 21)),
        (random_model(7, 3), np.linspace(0.0, 1.0, 21)),
        (random_model(11, 4), np.linspace(0.0, 1.0, 21)),
        (vehicle_like_model(6), np.linspace(0.0, 1e5, 31)),
    ]
    for model, coarse in cases:
        fine = np.linspace(coarse[0], coarse[-1], 10 * (coarse.size - 1) + 1)
        a = _find(model, coarse)
        b = _find(model, fine)
        assert len(a) == len(b) > 0
        for x, y in zip(a, b, strict=True):
            assert (x.kind, x.onset, x.branch) == (y.kind, y.onset, y.branch)
            assert x.dynamic_pressure == pytest.approx(y.dynamic_pressure, rel=1e-6, abs=1e-9)
            assert x.frequency_hz == pytest.approx(y.frequency_hz, rel=1e-6, abs=1e-9)
            step = fine[1] - fine[0]
            k = np.searchsorted(fine, y.dynamic_pressure)
            assert fine[max(k - 1, 0)] - step <= x.dynamic_pressure <= fine[k] + step


def test_loop_flutter_and_divergence_on_the_vehicle_like_model() -> None:
    """Regression on the synthetic vehicle-like loop (not a validation): the statically
    unstable airframe diverges from qbar = 0, the loop brings a flutter of the sensor
    pair, and opening the loop removes the flutter."""
    q = np.linspace(0.0, 1e5, 101)
    model = vehicle_like_model(6)
    found = _find(model, q)
    kinds = [(i.kind, i.onset) for i in found]
    assert ("divergence", True) in kinds and ("flutter", True) in kinds
    open_loop = _find(model.with_gain(0.0), q)
    assert [i.kind for i in open_loop] == ["divergence"]


def test_degenerate_models() -> None:
    """A model whose only root is structural gives a sweep and no crossing; a root in the
    right half plane over the whole range is not a crossing (nothing changes sign)."""
    zero = np.zeros((1, 1))
    only_structural = ChannelModel("pitch", 1.0, zero, zero, ("x",), ("rigid",))
    sweep = sweep_roots(only_structural, np.linspace(0.0, 1.0, 5))
    assert sweep.structural.tolist() == [True]
    assert find_instabilities(only_structural, sweep) == ()
    unstable = ChannelModel("pitch", 1.0, np.eye(1), zero, ("x",), ("rigid",))
    assert _find(unstable, np.linspace(0.0, 1.0, 5)) == ()
    crossing = ChannelModel("pitch", 1.0, -np.eye(1), 0.5 * np.eye(1), ("x",), ("rigid",))
    (div,) = _find(crossing, np.linspace(0.0, 10.0, 5))
    assert (div.kind, div.onset, div.dynamic_pressure) == ("divergence", True, 2.0)


@pytest.mark.parametrize("gain", [1.0, 2.5])
def test_state_order_does_not_change_the_vehicle_like_results(gain: float) -> None:
    """Reordering the states of the vehicle-like loop (rigid double zero at qbar = 0,
    a structural zero, a flutter, a divergence from 0 and, at gain 2.5, its recovery)
    changes no reported kind, direction, branch or value (1e-8 relative)."""
    q = np.linspace(0.0, 1e5, 101)
    model = vehicle_like_model(6).with_gain(gain)
    reference = _find(model, q)
    rng = np.random.default_rng(1)
    for _ in range(4):
        other = permuted(model, rng.permutation(model.n_states))
        found = _find(other, q)
        assert [(i.kind, i.onset, i.branch) for i in found] == [
            (i.kind, i.onset, i.branch) for i in reference
        ]
        for x, y in zip(found, reference, strict=True):
            assert x.dynamic_pressure == pytest.approx(y.dynamic_pressure, rel=1e-8, abs=1e-12)

"""Several crossings between two grid points, against exact solutions.

Source: block-diagonal models whose roots are known in closed form. A real block
``lambda = a + qbar`` diverges (onset) at ``qbar = -a``, a block ``lambda = a - qbar``
recovers at ``qbar = a``; an oscillator block ``[[s + qbar, w], [-w, s + qbar]]`` has the
pair ``s + qbar +- i w``, a flutter onset at ``qbar = -s`` at ``w / 2 pi`` Hz. Every
model is swept on the two-point grid ``[0, 2.5]`` (or a coarse one), so all the crossings
lie inside one interval. Divergences come from the generalised eigenvalues and flutter from
``brentq`` to 1e-10 relative (``QBAR_RTOL``): the tolerance 1e-9 relative is round-off
and the refinement, far inside the 1e-6 the project requires. Each model is also checked
after a random orthogonal change of state coordinates (the same roots, full matrices).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from servoelastic.model.channel import ChannelModel
from servoelastic.stability import find_instabilities, sweep_roots
from servoelastic.stability.gain_study import gain_study

GRID = np.array([0.0, 2.5])


def _real(a: float, slope: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    return np.array([[a]]), np.array([[slope]])


def _oscillator(s: float, w: float) -> tuple[np.ndarray, np.ndarray]:
    return np.array([[s, w], [-w, s]]), np.eye(2)


def _model(*blocks: tuple[np.ndarray, np.ndarray], labels: tuple[str, ...]) -> ChannelModel:
    A0 = scipy.linalg.block_diag(*(b[0] for b in blocks))
    A1 = scipy.linalg.block_diag(*(b[1] for b in blocks))
    names = tuple(f"x{k}" for k in range(A0.shape[0]))
    return ChannelModel("pitch", 1.0, A0, A1, names, labels)


def _rotated(model: ChannelModel, seed: int) -> ChannelModel:
    """The same roots in other state coordinates ``x = Q y``; the labels still name the
    block each state mostly belongs to, so the state-to-label map is kept as it is."""
    skew = np.random.default_rng(seed).normal(size=(model.n_states,) * 2)
    # a small rotation only: a state must still be dominated by its own block to be named
    small = scipy.linalg.expm(0.05 * (skew - skew.T))
    return ChannelModel(
        model.channel,
        model.speed,
        small.T @ model.A0 @ small,
        small.T @ model.A1 @ small,
        model.state_names,
        model.state_labels,
    )


def _found(model: ChannelModel, q: np.ndarray = GRID) -> list[tuple[str, bool, float, float, str]]:
    return [
        (i.kind, i.onset, i.dynamic_pressure, i.frequency_hz, i.branch)
        for i in find_instabilities(model, sweep_roots(model, q))
    ]


def _check(found: list, expected: list) -> None:
    assert [(k, o, b) for k, o, _, _, b in found] == [(k, o, b) for k, o, _, _, b in expected]
    for (_, _, q, f, _), (_, _, qe, fe, _) in zip(found, expected, strict=True):
        assert q == pytest.approx(qe, rel=1e-9, abs=1e-12)
        assert f == pytest.approx(fe, rel=1e-9, abs=1e-12)


CASES = {
    # the case: A0 = diag(-1, -1.9), A1 = I
    "two divergences": (
        _model(_real(-1.0), _real(-1.9), labels=("a", "b")),
        [("divergence", True, 1.0, 0.0, "a"), ("divergence", True, 1.9, 0.0, "b")],
    ),
    "divergence onset and recovery": (
        _model(_real(-1.0), _real(1.5, -1.0), labels=("a", "b")),
        [("divergence", True, 1.0, 0.0, "a"), ("divergence", False, 1.5, 0.0, "b")],
    ),
    "divergence and flutter": (
        _model(_real(-1.0), _oscillator(-1.7, 10.0), labels=("a", "f", "f")),
        [("divergence", True, 1.0, 0.0, "a"), ("flutter", True, 1.7, 10.0 / (2 * np.pi), "f")],
    ),
    "two flutters": (
        _model(_oscillator(-0.8, 10.0), _oscillator(-2.1, 20.0), labels=("f", "f", "g", "g")),
        [
            ("flutter", True, 0.8, 10.0 / (2 * np.pi), "f"),
            ("flutter", True, 2.1, 20.0 / (2 * np.pi), "g"),
        ],
    ),
    "three divergences and a flutter": (
        _model(
            _real(-0.3),
            _real(-1.2),
            _real(2.2, -1.0),
            _oscillator(-0.6, 5.0),
            labels=("a", "b", "c", "f", "f"),
        ),
        [
            ("divergence", True, 0.3, 0.0, "a"),
            ("flutter", True, 0.6, 5.0 / (2 * np.pi), "f"),
            ("divergence", True, 1.2, 0.0, "b"),
            ("divergence", False, 2.2, 0.0, "c"),
        ],
    ),
}


@pytest.mark.parametrize("name", list(CASES))
def test_every_crossing_in_one_interval_is_found_once(name: str) -> None:
    model, expected = CASES[name]
    _check(_found(model), expected)


@pytest.mark.parametrize("name", list(CASES))
def test_several_crossings_survive_a_change_of_state_coordinates(name: str) -> None:
    model, expected = CASES[name]
    for seed in (1, 2):
        _check(_found(_rotated(model, seed)), expected)


def test_two_divergences_named_after_their_own_branch_on_a_two_point_grid() -> None:
    """The two-point sweep follows each real root (q - 1 and q - 1.9 reach 1.5 and 0.6):
    the first step is matched on eigenvectors as well, not on distance alone."""
    model = CASES["two divergences"][0]
    sweep = sweep_roots(model, GRID)
    assert sweep.branch("a")[-1] == pytest.approx(1.5)
    assert sweep.branch("b")[-1] == pytest.approx(0.6)


def test_several_divergences_on_a_coarse_grid_and_in_the_gain_study() -> None:
    """Four divergences at 0.3, 1.2, 1.25 and 1.9 on a 3-point grid (three in one
    interval); the gain study's lowest divergence onset is the lowest of them."""
    model = _model(_real(-1.9), _real(-1.25), _real(-1.2), _real(-0.3), labels=tuple("abcd"))
    q = np.array([0.0, 1.0, 2.0])
    found = _found(model, q)
    assert [(k, o, b) for k, o, _, _, b in found] == [
        ("divergence", True, b) for b in ("d", "c", "b", "a")
    ]
    np.testing.assert_allclose([x[2] for x in found], [0.3, 1.2, 1.25, 1.9], rtol=1e-12)
    study = gain_study(_looped(model), [0.0], q)
    assert study.points[0].divergence_dynamic_pressure == pytest.approx(0.3, rel=1e-12)


def _looped(model: ChannelModel) -> ChannelModel:
    """``model`` with a loop that does nothing at gain 0 (B C = 0 there)."""
    from servoelastic.model.channel import LoopBreak

    n = model.n_states
    loop = LoopBreak(model.A0, model.A1, np.ones((n, 1)), np.ones((1, n)), gain=0.0)
    return ChannelModel(
        model.channel, model.speed, model.A0, model.A1, model.state_names, model.state_labels, loop
    )

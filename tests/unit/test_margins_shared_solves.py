"""One loop's solves shared by its margins and its Nyquist count, to the bit.

``analyse_loop`` forms the loop's Schur form once (``response_and_evaluator``) and hands it
to ``loop_margins`` and ``nyquist``; ``loop_margins`` solves ``eig(A)`` once
(``margins.LoopEigen``) for its pole labels and its dominant branches; ``nyquist`` counts
the eigenvalues it has already solved. Independent computation: each function as it is
called without the shared solves (its own Schur form, its own ``eig``), and the textbook
formulas of the participation factors and the residues written out here; the results are
compared exactly.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from servoelastic.margins.frequency_response import (
    OpenLoop,
    SchurLoop,
    open_loop,
    response_and_evaluator,
)
from servoelastic.margins.margins import (
    AIRFRAME_PREFIXES,
    LoopEigen,
    dominant_branches,
    loop_branches,
    loop_margins,
    participation,
    pole_labels,
)
from servoelastic.margins.nyquist import eigen_counts, nyquist
from servoelastic.margins.study import analyse_loop
from servoelastic.margins.synthetic import synthetic_pitch_channel


@pytest.fixture(scope="module")
def loop() -> OpenLoop:
    return open_loop(synthetic_pitch_channel(), 5e4)


def _participation_by_hand(A: np.ndarray) -> np.ndarray:
    values, V = np.linalg.eig(A)
    W = np.linalg.inv(V)  # rows: left eigenvectors
    P = np.array([[abs(V[i, k] * W[k, i]) for k in range(len(values))] for i in range(len(A))])
    return P / P.sum(axis=0, keepdims=True)


def test_participation_is_right_times_left_eigenvectors(loop: OpenLoop) -> None:
    poles, P = participation(loop.A)
    assert np.array_equal(poles, np.linalg.eig(loop.A)[0])
    assert np.allclose(P, _participation_by_hand(loop.A), rtol=1e-12, atol=1e-15)
    assert np.allclose(P.sum(axis=0), 1.0, rtol=1e-12)


def test_defective_matrix_falls_back_to_right_vectors() -> None:
    # a Jordan block: the eigenvectors are parallel, cond(V) is huge
    A = np.array([[1.0, 1.0], [0.0, 1.0]])
    eigen = LoopEigen.of(A)
    assert eigen.cond > 1e10 and eigen.W is None
    P = eigen.participation()
    V = np.abs(eigen.V) ** 2
    assert np.array_equal(P, V / V.sum(axis=0, keepdims=True))
    assert dominant_branches(_labelled_loop(A), eigen)(1.0) == ""


def _labelled_loop(A: np.ndarray) -> OpenLoop:
    n = A.shape[0]
    return OpenLoop(A, np.ones(n), np.ones(n), 1.0, ("rigid",) * n, 0.0, "pitch")


def test_shared_eigen_gives_the_same_labels_and_dominant_branches(loop: OpenLoop) -> None:
    eigen = LoopEigen.of(loop.A)
    labelled = pole_labels(loop, eigen)
    alone = pole_labels(loop)
    assert np.array_equal(labelled[0], alone[0]) and labelled[1] == alone[1]
    assert loop_branches(loop, labelled) == loop_branches(loop)
    shared = dominant_branches(loop, eigen, labelled)
    fresh = dominant_branches(loop)
    # the residues written out: r_k = -gain (C v_k)(w_k B), the largest summed |r_k / (jw - p_k)|
    poles, V = np.linalg.eig(loop.A)
    W = np.linalg.inv(V)
    residues = -loop.gain * (loop.C @ V) * (W @ loop.B)
    labels = alone[1]
    names = sorted({lab for lab in labels if lab.startswith(AIRFRAME_PREFIXES)})
    for omega in np.geomspace(0.1, 3e3, 40):
        term = np.abs(residues / (1j * omega - poles))
        totals = [sum(t for t, lab in zip(term, labels, strict=True) if lab == n) for n in names]
        assert shared(omega) == fresh(omega) == names[int(np.argmax(totals))]


def test_loop_margins_with_the_grids_schur_form_is_unchanged(loop: OpenLoop) -> None:
    response, evaluate = response_and_evaluator(loop)
    alone = loop_margins(loop)
    given = loop_margins(loop, response=response, evaluate=evaluate)
    own_schur = loop_margins(loop, response=response)
    for other in (given, own_schur):
        assert other.gain_margins == alone.gain_margins
        assert other.phase_margins == alone.phase_margins
        assert other.modes == alone.modes and other.branches == alone.branches
        assert np.array_equal(other.response.omega, alone.response.omega)
        assert np.array_equal(other.response.response, alone.response.response)


def test_nyquist_reuses_the_schur_form_only_at_its_own_gain(loop: OpenLoop) -> None:
    evaluate = SchurLoop.from_loop(loop)
    assert nyquist(loop, evaluate=evaluate) == nyquist(loop)
    # at another gain factor the given form (of the unscaled loop) is not used: a form of a
    # different loop passed in must not change that verdict
    wrong = dataclasses.replace(evaluate, gain=evaluate.gain * 50.0)
    assert nyquist(loop, 2.0, evaluate=wrong) == nyquist(loop, 2.0)
    assert nyquist(loop, evaluate=wrong) != nyquist(loop)


@pytest.mark.parametrize("factor", [1.0, 3.0, 40.0])
def test_nyquist_eigen_counts_are_those_of_the_scaled_loop(loop: OpenLoop, factor: float) -> None:
    result = nyquist(loop, factor)
    unstable, free_axis = eigen_counts(loop, factor)
    assert (result.eigen_unstable_poles, result.eigen_axis_roots) == (unstable, free_axis)
    closed = np.linalg.eigvals(loop.closed_loop_matrix(factor))
    assert unstable == int(np.sum(closed.real > 1e-9 * np.max(np.abs(closed))))


def test_analyse_loop_equals_its_parts(loop: OpenLoop) -> None:
    model = synthetic_pitch_channel()
    a = analyse_loop(model, 5e4)
    assert a.nyquist == nyquist(loop)
    alone = loop_margins(loop, label=False)
    assert [g.db for g in a.margins.gain_margins] == [g.db for g in alone.gain_margins]
    assert [p.deg for p in a.margins.phase_margins] == [p.deg for p in alone.phase_margins]
    assert np.array_equal(a.margins.response.response, alone.response.response)


def test_dominant_branch_follows_the_residues_of_a_non_normal_loop() -> None:
    # a random non-normal loop: the left eigenvectors are not the right ones conjugated
    rng = np.random.default_rng(7)
    A = rng.normal(size=(6, 6)) - 2.0 * np.eye(6)
    B, C = rng.normal(size=6), rng.normal(size=6)
    labels = ("rigid", "rigid", "bending-1", "bending-1", "bending-2", "bending-2")
    loop = OpenLoop(A, B, C, 0.7, labels, 0.0, "pitch")
    eigen = LoopEigen.of(A)
    labelled = pole_labels(loop, eigen)
    shared = dominant_branches(loop, eigen, labelled)
    poles, V = np.linalg.eig(A)
    W = np.linalg.inv(V)
    residues = [-0.7 * (C @ V[:, k]) * (W[k] @ B) for k in range(6)]
    names = sorted(set(labelled[1]))
    seen = set()
    for omega in np.geomspace(1e-2, 1e2, 200):
        term = [abs(r / (1j * omega - p)) for r, p in zip(residues, poles, strict=True)]
        pairs = list(zip(term, labelled[1], strict=True))
        totals = [sum(t for t, lab in pairs if lab == n) for n in names]
        seen.add(names[int(np.argmax(totals))])
        assert shared(omega) == names[int(np.argmax(totals))]
    assert len(seen) > 1  # the test tells the branches apart


def _labels_one_by_one(loop: OpenLoop) -> list[str]:
    # the participation summed state by state, the first largest label in order of
    # first appearance (dict order, max keeps the first)
    _, P = participation(loop.A)
    out = []
    for k in range(P.shape[1]):
        share: dict[str, float] = {}
        for i, lab in enumerate(loop.state_labels):
            share[lab] = share.get(lab, 0.0) + float(P[i, k])
        out.append(max(share, key=lambda name: share[name]))
    return out


def test_pole_labels_are_the_state_by_state_sums(loop: OpenLoop) -> None:
    assert pole_labels(loop)[1] == _labels_one_by_one(loop)
    rng = np.random.default_rng(11)
    for _ in range(30):
        n = int(rng.integers(2, 9))
        A = rng.normal(size=(n, n))
        labels = tuple(rng.choice(["rigid", "bending-1", "sensor", "actuator"], size=n))
        other = OpenLoop(A, np.ones(n), np.ones(n), 1.0, labels, 0.0, "pitch")
        assert pole_labels(other)[1] == _labels_one_by_one(other)


def test_a_tie_goes_to_the_label_met_first() -> None:
    # eigenvectors (1, 1) and (1, -1): every pole shares 1/2 with each state
    A = np.array([[0.0, 1.0], [1.0, 0.0]])
    first = OpenLoop(A, np.ones(2), np.ones(2), 1.0, ("sensor", "bending-1"), 0.0, "pitch")
    assert pole_labels(first)[1] == ["sensor", "sensor"]
    swapped = OpenLoop(A, np.ones(2), np.ones(2), 1.0, ("bending-1", "sensor"), 0.0, "pitch")
    assert pole_labels(swapped)[1] == ["bending-1", "bending-1"]


def test_a_loop_without_states_has_no_labels() -> None:
    empty = OpenLoop(np.zeros((0, 0)), np.zeros(0), np.zeros(0), 1.0, (), 0.0, "pitch")
    poles, labels = pole_labels(empty, LoopEigen(np.zeros(0, complex), np.zeros((0, 0)), 1.0, None))
    assert poles.size == 0 and labels == []

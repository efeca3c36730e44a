"""The lowest onsets polish the flutter candidates only up to the lowest onset
(:func:`servoelastic.stability.exact.lowest_onsets`): the same onsets, to the bit, as
classifying every crossing of :func:`~servoelastic.stability.exact.exact_crossings` (the
definition, written out below as the function was before), on the bundled example's
channels over gains and stiffness factors, and on the synthetic models; and fewer
candidates polished where the lowest onset is not the last one."""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.case.load import load_case
from servoelastic.cli.margins import build_loop_models
from servoelastic.stability import exact
from servoelastic.stability.structural import deflate_structural
from servoelastic.stability.synthetic import (
    hump_model,
    random_model,
    section_model,
    vehicle_like_model,
    with_held_integrator,
)


def _definition(deflation, q_min: float, q_max: float, reduced: bool):
    span = max(abs(q_max - q_min), 1.0)
    flutter, divergence = exact.exact_crossings(
        deflation, q_min - exact.EDGE_RTOL * span, q_max, reduced=reduced
    )
    found = []
    for crossings in (flutter, divergence):
        onsets = (exact._classified(deflation, c, q_min, span) for c in crossings)
        found.append(next((c for c in onsets if c.onset), None))
    return tuple(found)


def _models():
    vehicle = load_case(None)
    for gain in (0.5, 1.0, 3.0, 8.0):
        for name, model in build_loop_models(vehicle).items():
            if model.loop is None:
                continue
            loop = model.loop
            A0 = loop.A0 + gain * loop.gain * np.outer(loop.B, loop.C)
            yield f"{name}-gain-{gain}", A0, loop.A1, 0.0, 6.0e5
    for modes in (2, 6):
        other = load_case(None, [f"analysis.bending_modes={modes}"])
        for name, model in build_loop_models(other).items():
            yield f"{name}-{modes}-modes", model.A0, model.A1, 0.0, 6.0e5
    for model, top in (
        (section_model(), 4000.0),
        (hump_model(), 4000.0),
        (with_held_integrator(section_model(), feedback=0.3), 4000.0),
        (vehicle_like_model(4), 2.0e5),
        *((random_model(seed, unstable=seed % 2 == 1), 1.0e4) for seed in range(8)),
    ):
        yield model.channel, model.A0, model.A1, 0.0, top


@pytest.mark.parametrize("reduced", [False, True], ids=["full-pencil", "reduced-pencil"])
def test_the_lowest_onsets_are_the_definitions(reduced: bool, monkeypatch) -> None:
    polished = []
    axis_pairs = exact._axis_pairs
    monkeypatch.setattr(exact, "_axis_pairs", lambda *a: polished.append(a[2]) or axis_pairs(*a))
    cases = fewer = onsets = 0
    for name, A0, A1, q_min, q_max in _models():
        deflation = deflate_structural(A0, A1)
        if deflation.A0.shape[0] > exact.EXACT_MAX_STATES:
            continue
        polished.clear()
        lowest = exact.lowest_onsets(deflation, q_min, q_max, reduced=reduced)
        lazy = len(polished)
        polished.clear()
        assert lowest == _definition(deflation, q_min, q_max, reduced), name
        cases += 1
        onsets += lowest[0] is not None
        fewer += lazy < len(polished)
    assert cases >= 30 and onsets >= 10
    assert fewer >= 5  # the early stop is taken, not only the fallback


def test_a_crossing_away_from_its_candidate_polishes_them_all(monkeypatch) -> None:
    """Where a candidate's crossing lies farther from it than ``CANDIDATE_RTOL`` of the
    range, every candidate is polished (the definition's list)."""
    model = build_loop_models(load_case(None))["pitch"]
    deflation = deflate_structural(model.A0, model.A1)
    expected = _definition(deflation, 0.0, 6.0e5, False)
    assert expected[0] is not None
    low = -exact.EDGE_RTOL * 6.0e5
    mu = exact.flutter_candidates(deflation.A0, deflation.A1, low, 6.0e5)
    assert mu.size >= 2
    monkeypatch.setattr(exact, "CANDIDATE_RTOL", 0.0)  # every crossing is "away"
    polished = []
    axis_pairs = exact._axis_pairs
    monkeypatch.setattr(exact, "_axis_pairs", lambda *a: polished.append(a[2]) or axis_pairs(*a))
    assert exact.lowest_onsets(deflation, 0.0, 6.0e5) == expected
    assert len(polished) == mu.size


def test_the_stop_waits_for_a_lower_crossing_of_the_next_candidate(monkeypatch) -> None:
    """Two candidates closer than ``CANDIDATE_RTOL`` of the range: the first one's onset
    lies above the second candidate, whose own onset is lower. Polishing stops only once
    the lowest onset lies below the next candidate's reach, so the second is polished and
    its onset is the lowest, as in the definition."""
    span = 1.0e5
    tiny = 1e-3 * exact.CANDIDATE_RTOL * span
    mu = np.array([5.0e4, 5.0e4 + tiny])
    pairs = {
        float(mu[0]): [exact.ExactCrossing("flutter", 5.0e4 + 2 * tiny, 30.0, True)],
        float(mu[1]): [exact.ExactCrossing("flutter", 5.0e4 + tiny / 2, 60.0, True)],
    }
    polished = []
    monkeypatch.setattr(exact, "flutter_candidates", lambda *a, **k: mu)
    monkeypatch.setattr(exact, "_axis_pairs", lambda A0, A1, q0: polished.append(q0) or pairs[q0])
    monkeypatch.setattr(exact, "divergence_crossings", lambda *a: [])
    deflation = deflate_structural(np.eye(2), np.eye(2))
    flutter, divergence = exact.lowest_onsets(deflation, 0.0, span)
    assert flutter == pairs[float(mu[1])][0] and divergence is None
    assert polished == [float(mu[0]), float(mu[1])]
    # a third candidate beyond the reach of the lowest onset is never polished
    mu = np.array([5.0e4, 5.0e4 + tiny, 9.0e4])
    pairs[9.0e4] = []
    polished.clear()
    assert exact.lowest_onsets(deflation, 0.0, span)[0] == pairs[float(mu[1])][0]
    assert polished == [float(mu[0]), float(mu[1])]

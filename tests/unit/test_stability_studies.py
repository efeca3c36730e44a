"""Unit tests of the gain study, mode convergence, restrained divergence and the bundle."""

from __future__ import annotations

import dataclasses
import itertools
import json
from typing import Any

import numpy as np
import pytest

from servoelastic.model.channel import ChannelModel
from servoelastic.stability import (
    analyse_channel,
    find_instabilities,
    gain_study,
    mode_convergence,
    restrained_divergence,
    sweep_roots,
)
from servoelastic.stability.synthetic import section_model, vehicle_like_model

GRID = np.linspace(0.0, 1e5, 101)


def _lowest(model: ChannelModel, kind: str) -> tuple[float | None, float | None]:
    found = [
        i for i in find_instabilities(model, sweep_roots(model, GRID)) if i.kind == kind and i.onset
    ]
    if not found:
        return None, None
    first = min(found, key=lambda i: i.dynamic_pressure)
    return first.dynamic_pressure, first.frequency_hz


def test_gain_study_agrees_with_a_full_analysis_at_each_gain() -> None:
    """The cheap path (eigenvalues only, distance tracking, lowest brackets refined) gives
    the same lowest onsets as ``find_instabilities`` on ``with_gain(g)``, to 1e-8."""
    model = vehicle_like_model(4)
    gains = [0.0, 0.5, 1.0, 2.0, 4.0]
    study = gain_study(model, gains, GRID)
    assert [p.gain for p in study.points] == gains
    assert study.roots is None
    for point in study.points:
        flutter, frequency = _lowest(model.with_gain(point.gain), "flutter")
        divergence, _ = _lowest(model.with_gain(point.gain), "divergence")
        for got, want in [
            (point.flutter_dynamic_pressure, flutter),
            (point.flutter_frequency_hz, frequency),
            (point.divergence_dynamic_pressure, divergence),
        ]:
            assert (got is None) == (want is None)
            if want is not None:
                assert got == pytest.approx(want, rel=1e-8, abs=1e-12)


def test_gain_study_flutter_falls_as_gain_rises() -> None:
    """Regression on the synthetic loop (the paper's Fig. 4 in kind): no flutter with the loop
    open, then a flutter whose dynamic pressure falls as the gain rises."""
    study = gain_study(vehicle_like_model(6), np.linspace(0.0, 3.0, 7), GRID)
    assert study.points[0].flutter_dynamic_pressure is None
    flutter = [p.flutter_dynamic_pressure for p in study.points[2:]]
    assert all(f is not None for f in flutter)
    assert all(b < a for a, b in itertools.pairwise(flutter))  # type: ignore[operator]


def test_gain_study_keeps_roots_and_reports_progress() -> None:
    """``keep_roots`` returns the (ngain, nq, n) cube; progress is called once per gain."""
    calls: list[tuple[int, int]] = []
    model = vehicle_like_model(2)
    study = gain_study(
        model,
        [0.0, 1.0, 2.0],
        GRID[:11],
        keep_roots=True,
        progress=lambda d, t: calls.append((d, t)),
    )
    assert study.roots is not None and study.roots.shape == (3, 11, model.n_states)
    assert calls == [(1, 3), (2, 3), (3, 3)]
    np.testing.assert_array_equal(study.gains, [0.0, 1.0, 2.0])


def test_gain_study_needs_a_loop() -> None:
    """A channel without a loop has no gain to vary."""
    with pytest.raises(ValueError, match="no control loop"):
        gain_study(section_model(), [1.0], GRID)


def test_restrained_divergence_of_the_section() -> None:
    """det(K - qbar E) = wh^2 (wp^2 - 0.5 qbar): 1250 Pa exactly (``section_model``)."""
    assert restrained_divergence(section_model()) == pytest.approx(1250.0, rel=1e-12)


def test_restrained_divergence_none_cases() -> None:
    """No elastic data, no positive root: None."""
    model = section_model()
    assert restrained_divergence(ChannelModel("pitch", 1.0, model.A0, model.A1, (), ())) is None
    negative = ChannelModel(
        "pitch",
        1.0,
        model.A0,
        model.A1,
        (),
        (),
        elastic_stiffness=np.diag([1.0, 2.0]),
        elastic_aero_stiffness=-np.eye(2),
    )
    assert restrained_divergence(negative) is None


def test_mode_convergence_rows() -> None:
    """One row per count, in order; the builder is called with each count."""
    built: list[int] = []

    def build(count: int) -> ChannelModel:
        built.append(count)
        return vehicle_like_model(count)

    result = mode_convergence(build, [1, 2, 3], GRID)
    assert built == [1, 2, 3]
    assert [r.bending_modes for r in result.rows] == [1, 2, 3]
    # the rigid divergence from qbar = 0 does not depend on the mode count
    assert all(r.divergence_dynamic_pressure == 0.0 for r in result.rows)
    assert result.channel == "pitch"
    assert all(r.torsion_modes is None for r in result.rows)
    assert result.mode_kind == "bending"


def test_mode_convergence_roll_rows_count_torsion_modes() -> None:
    """A roll channel's counts are torsion modes: ``torsion_modes`` carries them and
    ``bending_modes`` is ``None`` (in the dict too)."""

    def build(count: int) -> ChannelModel:
        return dataclasses.replace(vehicle_like_model(count), channel="roll")

    result = mode_convergence(build, [1, 2], GRID)
    assert result.mode_kind == "torsion"
    assert [r.torsion_modes for r in result.rows] == [1, 2]
    assert [r.modes for r in result.rows] == [1, 2]
    assert all(r.bending_modes is None for r in result.rows)
    assert result.to_dict()[0]["bending_modes"] is None
    assert result.to_dict()[1]["torsion_modes"] == 2


def test_analyse_channel_to_dict_is_json_with_the_issue_keys() -> None:
    """The per-channel dict has the keys of issue 5 (and a few more), JSON-serialisable."""
    calls: list[tuple[int, int]] = []
    result = analyse_channel(
        vehicle_like_model(6),
        GRID,
        gains=np.array([0.0, 1.0]),
        build_for_modes=vehicle_like_model,
        mode_counts=(1, 2),
        progress=lambda d, t: calls.append((d, t)),
    )
    data = json.loads(json.dumps(result.to_dict()))
    assert {
        "instabilities",
        "restrained_divergence_dynamic_pressure",
        "gain_study",
        "mode_convergence",
    } <= set(data)
    assert set(data["instabilities"][0]) == {
        "kind",
        "onset",
        "dynamic_pressure",
        "frequency_hz",
        "branch",
    }
    assert set(data["gain_study"][0]) == {
        "gain",
        "flutter_dynamic_pressure",
        "flutter_frequency_hz",
        "divergence_dynamic_pressure",
    }
    assert {
        "bending_modes",
        "divergence_dynamic_pressure",
        "flutter_dynamic_pressure",
        "flutter_frequency_hz",
    } <= set(data["mode_convergence"][0])
    assert calls[-1] == (4, 4)
    assert result.flutter_onset is not None and result.divergence_onset is not None


def test_analyse_channel_without_studies() -> None:
    """No gains, no builder: empty lists, not missing keys."""
    data = analyse_channel(section_model(), np.linspace(0.0, 2000.0, 41)).to_dict()
    assert data["gain_study"] == [] and data["mode_convergence"] == []
    assert data["gain"] is None
    assert data["restrained_divergence_dynamic_pressure"] == pytest.approx(1250.0)


def test_kept_root_cube_follows_the_nominal_branch_order() -> None:
    """With ``keep_roots`` each gain's columns carry names; through ``analyse_channel``
    they follow the nominal sweep's order: the cube at the nominal gain starts as the
    nominal sweep and holds its roots at every point (to round-off: eigenvalues with and
    without eigenvectors differ in the last bits). Column for column they may differ after
    a pair splits on the real axis, where which member goes which way is arbitrary."""
    model = vehicle_like_model(4)
    result = analyse_channel(model, GRID, gains=[0.5, 1.0, 2.0], keep_roots=True)
    study = result.gain_study
    assert study is not None and study.roots is not None and study.branch_labels is not None
    assert all(labels == result.sweep.branch_labels for labels in study.branch_labels)
    nominal = study.roots[1]
    scale = np.max(np.abs(nominal))
    np.testing.assert_allclose(nominal[0], result.sweep.roots[0], rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(
        np.sort_complex(nominal), np.sort_complex(result.sweep.roots), rtol=0, atol=1e-9 * scale
    )


@pytest.mark.parametrize("bending_modes", [4, 6])
def test_gain_study_exact_path_equals_the_sweep_path(bending_modes: int) -> None:
    """Independent model: the same gain study through the tracked sweep (``keep_roots=True``
    takes it, whatever the size) and through the exact pencils (the default up to
    ``EXACT_MAX_STATES``): same onsets and frequencies to 1e-8 (both are refined to
    rounding; the tolerance leaves four decades), also at gains where there is none."""
    model = vehicle_like_model(bending_modes)
    gains = np.linspace(0.0, 3.0, 7)
    exact = gain_study(model, gains, GRID).points
    swept = gain_study(model, gains, GRID, keep_roots=True).points
    assert sum(p.flutter_dynamic_pressure is not None for p in exact) >= 3
    _assert_same_onsets(exact, swept)


def test_mode_convergence_exact_rows_equal_the_sweep_rows(monkeypatch: pytest.MonkeyPatch) -> None:
    """Rows from the exact pencils equal the rows from the labelled sweep (forced by a size
    limit of 0 states) to 1e-8, the rigid divergence at 0 Pa included."""
    import servoelastic.stability.convergence as convergence

    counts = [1, 2, 4]

    def build(count: int) -> ChannelModel:
        return vehicle_like_model(count).with_gain(1.0)

    exact = mode_convergence(build, counts, GRID).rows
    monkeypatch.setattr(convergence, "EXACT_MAX_STATES", 0)
    swept = mode_convergence(build, counts, GRID).rows
    assert any(r.flutter_dynamic_pressure is not None for r in exact)
    _assert_same_onsets(exact, swept)


def test_gain_study_streamed_in_slices_is_the_same(monkeypatch: pytest.MonkeyPatch) -> None:
    """A stack budget of one byte (one gain per block, one grid point per eigenvalue call)
    gives bit for bit the tracked roots and points of the default blocks: slicing changes
    the memory, not the numbers."""
    import importlib

    module = importlib.import_module("servoelastic.stability.gain_study")  # not the function
    model = vehicle_like_model(4)
    gains = [0.5, 1.0, 2.0]
    whole = gain_study(model, gains, GRID, keep_roots=True)
    monkeypatch.setattr(module, "STACK_BYTES", 1)
    sliced = gain_study(model, gains, GRID, keep_roots=True)
    assert whole.roots is not None and sliced.roots is not None
    np.testing.assert_array_equal(sliced.roots, whole.roots)
    assert sliced.points == whole.points
    assert sliced.branch_labels == whole.branch_labels


def _assert_same_onsets(exact: Any, swept: Any) -> None:
    """Row by row: the same lowest flutter onset, its frequency and the lowest divergence
    onset (or none of each) to 1e-8 relative."""
    for e, s in zip(exact, swept, strict=True):
        for got, want in [
            (e.flutter_dynamic_pressure, s.flutter_dynamic_pressure),
            (e.flutter_frequency_hz, s.flutter_frequency_hz),
            (e.divergence_dynamic_pressure, s.divergence_dynamic_pressure),
        ]:
            assert (got is None) == (want is None)
            if want is not None:
                assert got == pytest.approx(want, rel=1e-8, abs=1e-12)

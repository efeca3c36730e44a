"""The transonic fin onsets (analysis/fins.py, ``0.8 < M < 1.2``): docs/fins.md states them
as the linear interpolation in Mach of the onsets at Mach 0.8 and 1.2, each end at the same
speed of sound as the flight (``u M_end / M``). The two ends are replaced here by stand-ins
whose onsets are known functions of the Mach number and speed they are asked at (the ends'
own analyses are checked elsewhere: the doublet lattice and the supersonic law), so the
weights and the speeds are checked exactly: a weight ``(M - 0.8)/(1.2 - 0.8)`` with a sign
or a bound flipped, or an end asked at the flight's own speed, fails here."""

from __future__ import annotations

import numpy as np
import pytest

import servoelastic.analysis.fins as fins_analysis
from servoelastic.analysis.fins import FinFlutter, isolated_fin_flutter
from servoelastic.stability.crossings import Instability


class _Modes:
    frequencies = np.array([100.0, 300.0])
    kinds = ("bending-1", "torsion-1")


def _end(name, modes, mach, speed, grid, theory="quasi-steady") -> FinFlutter:
    # onsets that depend on both the Mach number and the speed they are asked at
    flutter = Instability(
        "flutter", True, 1e4 * mach + speed, 10.0 * mach + 0.01 * speed, "torsion-1"
    )
    divergence = Instability("divergence", True, 5e4 * mach + 2.0 * speed, 0.0, "bending-1")
    return FinFlutter(
        name, mach, speed, modes.frequencies, modes.kinds, True, flutter, divergence,
        (flutter, divergence), None, (), "stand-in",
    )  # fmt: skip


def test_transonic_onsets_are_the_ends_interpolated_in_mach(monkeypatch) -> None:
    monkeypatch.setattr(fins_analysis, "isolated_fin_flutter", _end)
    mach, speed = 0.9, 300.0
    got = isolated_fin_flutter("tail", _Modes(), mach, speed, np.linspace(0.0, 1e5, 11))
    t = (0.9 - 0.8) / (1.2 - 0.8)  # 0.25
    low, high = (
        _end("tail", _Modes(), 0.8, speed * 0.8 / 0.9, None),
        _end("tail", _Modes(), 1.2, speed * 1.2 / 0.9, None),
    )
    assert got.method == "interpolated"
    assert got.flutter is not None and got.divergence is not None
    assert got.flutter.dynamic_pressure == pytest.approx(
        (1 - t) * low.flutter.dynamic_pressure + t * high.flutter.dynamic_pressure, rel=1e-14
    )
    assert got.flutter.frequency_hz == pytest.approx(
        (1 - t) * low.flutter.frequency_hz + t * high.flutter.frequency_hz, rel=1e-14
    )
    assert got.divergence.dynamic_pressure == pytest.approx(
        (1 - t) * low.divergence.dynamic_pressure + t * high.divergence.dynamic_pressure,
        rel=1e-14,
    )
    assert [e.speed for e in got.endpoints] == pytest.approx([speed * 0.8 / 0.9, speed * 1.2 / 0.9])
    assert got.flutter.branch == "torsion-1"

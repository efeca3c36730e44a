"""Study summary: Wilson interval, censored quantiles, rank correlations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from servoelastic.study.summary import quantiles, spearman, summarise, wilson_interval


def _wilson(k: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    # the score interval written out (Wilson 1927, J. Am. Stat. Assoc. 22, 209)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return centre - half, centre + half


@pytest.mark.parametrize(("k", "n"), [(0, 10), (3, 10), (37, 200), (200, 200)])
def test_wilson_interval_matches_the_formula(k: int, n: int) -> None:
    assert wilson_interval(k, n) == pytest.approx(_wilson(k, n), abs=1e-12)


def test_quantiles_treat_above_range_as_infinite_and_drop_failures() -> None:
    values = np.array([1.0, 2.0, 3.0, np.inf, np.nan])
    q = quantiles(values)
    assert q["q01"] == 1.0 and q["q50"] == 2.0
    assert q["q99"] is None  # falls on "above the range"


def test_spearman_sign_and_undefined() -> None:
    x = np.arange(10.0)
    assert spearman(x, -(x**3)) == pytest.approx(-1.0)
    assert spearman(x, np.full(10, 2.0)) is None


def test_summary_counts_exclude_failures_from_the_probability() -> None:
    columns = {
        "k": np.array([0.0, 1.0, 2.0, 3.0]),
        "p.flutter_dynamic_pressure": np.array([1.0, np.nan, 5.0, np.nan]),
        "p.divergence_dynamic_pressure": np.array([np.nan, np.nan, 4.0, np.nan]),
        "p.min_gain_margin_db": np.array([1.0, 2.0, 3.0, np.nan]),
    }
    failed = np.array([False, False, False, True])
    unstable = np.array([True, False, False, False])
    s = summarise(columns, ["k"], ["p"], unstable, failed, threshold_dynamic_pressure=2.0)
    assert (s.samples, s.failed, s.unstable) == (4, 1, 1)
    assert s.probability == pytest.approx(1 / 3)
    assert s.quantiles["critical_dynamic_pressure"]["q01"] == 1.0

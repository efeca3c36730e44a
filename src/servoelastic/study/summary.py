"""What a study says: probability of instability with its confidence interval, quantiles
of each critical dynamic pressure, and rank-correlation sensitivities.

Pure functions of the result table's columns (numpy arrays, ``NaN`` for an empty cell).
A critical dynamic pressure with no onset in the sweep range is above the range: it is
counted as ``+inf`` in quantiles and ranks (a quantile that falls there is reported as
``None``, "above the sweep range").
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from servoelastic.vehicle import FloatArray

#: Probabilities of the reported quantiles.
QUANTILE_LEVELS = (0.01, 0.05, 0.5, 0.95, 0.99)


def wilson_interval(successes: int, trials: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (``scipy.stats.binomtest``).

    Returns ``(0.0, 1.0)`` for no trials.
    """
    if trials == 0:
        return 0.0, 1.0
    from scipy import stats

    ci = stats.binomtest(successes, trials).proportion_ci(confidence, method="wilson")
    return float(ci.low), float(ci.high)


def quantiles(values: FloatArray) -> dict[str, float | None]:
    """Quantiles (``"q01"``, ``"q05"``, ``"q50"``, ``"q95"``, ``"q99"``) of ``values``.

    ``NaN`` entries (failed samples, no value) are dropped; ``+inf`` (no onset in the
    sweep range) takes part, and a quantile that falls on it is ``None``.
    """
    data = np.asarray(values, dtype=float)
    data = data[~np.isnan(data)]
    out: dict[str, float | None] = {}
    for level in QUANTILE_LEVELS:
        name = f"q{round(level * 100):02d}"
        if data.size == 0:
            out[name] = None
            continue
        # "inverted_cdf": an order statistic, never an interpolation with +inf
        value = float(np.quantile(data, level, method="inverted_cdf"))
        out[name] = value if np.isfinite(value) else None
    return out


def spearman(x: FloatArray, y: FloatArray) -> float | None:
    """Spearman rank correlation of ``x`` and ``y`` over the rows where both are not NaN
    (``scipy.stats.spearmanr``); ``None`` when undefined (fewer than 3 rows, a constant)."""
    from scipy import stats

    xs, ys = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    keep = ~(np.isnan(xs) | np.isnan(ys))
    if keep.sum() < 3 or np.ptp(xs[keep]) == 0 or np.unique(ys[keep]).size < 2:
        return None
    rho = float(stats.spearmanr(xs[keep], ys[keep]).statistic)
    return rho if np.isfinite(rho) else None


@dataclass(frozen=True)
class StudySummary:
    """The study's counts, probability and statistics (``to_dict`` is ``study.json``)."""

    samples: int
    failed: int
    unstable: int
    threshold_dynamic_pressure: float
    probability: float | None
    probability_ci: tuple[float, float]
    quantiles: Mapping[str, Mapping[str, float | None]]
    sensitivities: Mapping[str, Mapping[str, float | None]]

    def to_dict(self) -> dict[str, Any]:
        return {
            "samples": self.samples,
            "failed": self.failed,
            "unstable": self.unstable,
            "threshold_dynamic_pressure": self.threshold_dynamic_pressure,
            "probability": self.probability,
            "probability_ci": list(self.probability_ci),
            "probability_method": (
                "unstable / (samples - failed); 95 % Wilson score interval "
                "(scipy.stats.binomtest(...).proportion_ci(method='wilson'))"
            ),
            "quantiles": {k: dict(v) for k, v in self.quantiles.items()},
            "sensitivities": {k: dict(v) for k, v in self.sensitivities.items()},
            "sensitivity_method": "Spearman rank correlation (scipy.stats.spearmanr)",
        }


def critical_dynamic_pressure(
    columns: Mapping[str, FloatArray], channels: Sequence[str], failed: np.ndarray
) -> FloatArray:
    """Per sample the lowest flutter or divergence onset over every channel (Pa);
    ``+inf`` with none in range, ``NaN`` for a failed sample."""
    stacked = [
        _censored(columns[f"{c}.{kind}_dynamic_pressure"], failed)
        for c in channels
        for kind in ("flutter", "divergence")
    ]
    return np.min(np.vstack(stacked), axis=0) if stacked else np.full(failed.size, np.inf)


def _censored(column: FloatArray, failed: np.ndarray) -> FloatArray:
    data = np.asarray(column, dtype=float).copy()
    data[np.isnan(data)] = np.inf
    data[failed] = np.nan
    return data


def summarise(
    columns: Mapping[str, FloatArray],
    keys: Sequence[str],
    channels: Sequence[str],
    unstable: np.ndarray,
    failed: np.ndarray,
    threshold_dynamic_pressure: float,
) -> StudySummary:
    """Summarise the result columns (``NaN`` for empty cells).

    Parameters
    ----------
    columns : mapping of str to ndarray
        The per-channel quantity columns and each key's values, by column name.
    keys : sequence of str
        The varied keys.
    channels : sequence of str
    unstable, failed : ndarray of bool
        Per sample (``unstable`` is false for a failed sample).
    threshold_dynamic_pressure : float
        Pa.
    """
    n, n_failed = int(failed.size), int(failed.sum())
    n_unstable = int((unstable & ~failed).sum())
    trials = n - n_failed
    critical = critical_dynamic_pressure(columns, channels, failed)
    quantity: dict[str, FloatArray] = {"critical_dynamic_pressure": critical}
    for c in channels:
        for kind in ("flutter", "divergence"):
            name = f"{c}.{kind}_dynamic_pressure"
            quantity[name] = _censored(columns[name], failed)
        margin = np.asarray(columns[f"{c}.min_gain_margin_db"], dtype=float).copy()
        margin[failed] = np.nan
        quantity[f"{c}.min_gain_margin_db"] = margin
    return StudySummary(
        samples=n,
        failed=n_failed,
        unstable=n_unstable,
        threshold_dynamic_pressure=float(threshold_dynamic_pressure),
        probability=None if trials == 0 else n_unstable / trials,
        probability_ci=wilson_interval(n_unstable, trials),
        quantiles={name: quantiles(values) for name, values in quantity.items()},
        sensitivities={
            name: {key: spearman(np.asarray(columns[key], dtype=float), values) for key in keys}
            for name, values in quantity.items()
        },
    )


__all__ = [
    "QUANTILE_LEVELS",
    "StudySummary",
    "critical_dynamic_pressure",
    "quantiles",
    "spearman",
    "summarise",
    "wilson_interval",
]

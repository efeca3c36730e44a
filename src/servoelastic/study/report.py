"""``DIR/report.md`` of a study: the verdict first, then quantiles, sensitivities, failures."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from servoelastic.study.evaluate import StudySpec
from servoelastic.study.summary import StudySummary

#: Failed samples listed in the report (all are in samples.parquet).
LISTED_FAILURES = 20


def _kpa(value: float | None) -> str:
    return "above range" if value is None else f"{value * 1e-3:.4g}"


def _num(value: float | None) -> str:
    return "–" if value is None else f"{value:+.3f}"


def study_report(
    spec: StudySpec,
    summary: StudySummary,
    errors: Sequence[str],
    figures: Sequence[str] = (),
) -> str:
    """The report as Markdown text (``errors``: the ``error`` column, ``""`` when none)."""
    design = spec.design
    kind = "parameter map" if design.grid else "Monte Carlo"
    lines = [
        f"# Study of {spec.name}: {kind}, {summary.samples} samples",
        "",
    ]
    p, (low, high) = summary.probability, summary.probability_ci
    threshold = summary.threshold_dynamic_pressure
    if p is None:
        lines.append("**No sample could be analysed** (see the failures below).")
    else:
        lines.append(
            f"**Probability of an instability below {threshold * 1e-3:.4g} kPa: "
            f"{p:.4f}** (95 % Wilson interval {low:.4f} to {high:.4f}; {summary.unstable} "
            f"unstable of {summary.samples - summary.failed} analysed samples; "
            f"{summary.failed} failed)."
        )
    lines += ["", "## Varied keys", "", "| key | applies | distribution |", "|---|---|---|"]
    for parameter in design.parameters:
        shape = ", ".join(f"{k} = {v:.6g}" for k, v in parameter.shape)
        lines.append(
            f"| `{parameter.key}` | {parameter.applies} | {parameter.distribution}: {shape} |"
        )
    for axis in design.grid:
        lines.append(
            f"| `{axis.key}` | {axis.applies} | grid of {len(axis.values)} from "
            f"{min(axis.values):.6g} to {max(axis.values):.6g} |"
        )
    if not design.grid:
        lines += ["", f"Seed {design.seed}; sample i uses SeedSequence(seed, spawn_key=(i,))."]
    lines += [
        "",
        "## Critical dynamic pressures (kPa)",
        "",
        "Quantiles over the analysed samples; 'above range' means no onset in the sweep range.",
        "",
        "| quantity | q01 | q05 | q50 | q95 | q99 |",
        "|---|---|---|---|---|---|",
    ]
    for name, q in summary.quantiles.items():
        if name.endswith("min_gain_margin_db"):
            continue
        lines.append(f"| {name} | " + " | ".join(_kpa(q[k]) for k in q) + " |")
    lines += [
        "",
        "## Smallest gain margin at the operating dynamic pressure (dB)",
        "",
        "| quantity | q01 | q05 | q50 | q95 | q99 |",
        "|---|---|---|---|---|---|",
    ]
    for name, q in summary.quantiles.items():
        if name.endswith("min_gain_margin_db"):
            row = " | ".join("–" if q[k] is None else f"{q[k]:.3f}" for k in q)
            lines.append(f"| {name} | {row} |")
    keys = list(design.keys)
    lines += [
        "",
        "## Sensitivities (Spearman rank correlation)",
        "",
        "| quantity | " + " | ".join(f"`{k}`" for k in keys) + " |",
        "|---|" + "---|" * len(keys),
    ]
    for name, rho in summary.sensitivities.items():
        lines.append(f"| {name} | " + " | ".join(_num(rho[k]) for k in keys) + " |")
    failed = [(i, e) for i, e in enumerate(errors) if e]
    lines += ["", f"## Failed samples ({len(failed)})", ""]
    if not failed:
        lines.append("None.")
    for index, reason in failed[:LISTED_FAILURES]:
        lines.append(f"- sample {index}: {reason}")
    if len(failed) > LISTED_FAILURES:
        lines.append(f"- ... and {len(failed) - LISTED_FAILURES} more (samples.parquet, `error`)")
    if figures:
        lines += ["", "## Figures", ""]
        lines += [f"![{name}](plots/{name})" for name in figures]
    return "\n".join(lines) + "\n"


def grid_shape(spec: StudySpec) -> tuple[int, ...]:
    """The grid's shape (empty for Monte Carlo)."""
    return tuple(len(a.values) for a in spec.design.grid)


def as_grid(spec: StudySpec, values: np.ndarray) -> np.ndarray:
    """Per-sample ``values`` reshaped to the grid (C order, last key fastest)."""
    return np.asarray(values).reshape(grid_shape(spec))


__all__ = ["as_grid", "grid_shape", "study_report"]

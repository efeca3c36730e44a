"""The report's margin tables of one channel (``results.json`` ``channels.<ch>.margins``):
smallest margins per dynamic pressure, clearance rows, structural modes in the loop."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from servoelastic.report.blocks import Block, Heading, Paragraph, Table, kpa, num


def margin_blocks(margins: Mapping[str, Any]) -> list[Block]:
    """Tables of a channel's margin study (``results.json`` ``channels.<ch>.margins``):
    the smallest margins per dynamic pressure, then the clearance rows (pass/fail)."""
    qbars: Sequence[float] = margins.get("dynamic_pressure_pa", ())
    if not qbars:
        return [Paragraph("No margin data.")]
    points: Sequence[Mapping[str, Any]] = margins.get("points", ())
    rows = []
    for k, qbar in enumerate(qbars):
        point = points[k] if k < len(points) else {}
        gm = [g for g in point.get("gain_margins", ()) if g.get("db") is not None]
        pm = [p for p in point.get("phase_margins", ()) if p.get("deg") is not None]
        worst_gm = min(gm, key=lambda g: abs(g["db"]), default=None)
        worst_pm = min(pm, key=lambda p: abs(p["deg"]), default=None)
        stable = margins.get("closed_loop_stable", [None] * len(qbars))[k]
        rows.append(
            (
                kpa(qbar),
                "–" if worst_gm is None else _crossing(worst_gm["db"], worst_gm),
                "–" if worst_pm is None else _crossing(worst_pm["deg"], worst_pm),
                "–" if stable is None else ("yes" if stable else "no"),
            )
        )
    blocks: list[Block] = [
        Table(
            (
                "dynamic pressure (kPa)",
                "smallest gain margin (dB)",
                "smallest phase margin (deg)",
                "closed loop stable",
            ),
            tuple(rows),
        )
    ]
    clearance: Sequence[Mapping[str, Any]] = margins.get("clearance", ())
    if clearance:
        blocks.append(
            Table(
                (
                    "condition",
                    "dynamic pressure (kPa)",
                    "requirement",
                    "required GM / PM (dB / deg)",
                    "achieved GM / PM (dB / deg)",
                    "stable",
                    "result",
                ),
                tuple(
                    (
                        str(r.get("condition")),
                        kpa(r.get("dynamic_pressure_pa")),
                        str(r.get("requirement")),
                        f"{num(r.get('required_gain_margin_db'), 3)} / "
                        f"{num(r.get('required_phase_margin_deg'), 3)}",
                        f"{num(r.get('achieved_gain_margin_db'), 3)} / "
                        f"{num(r.get('achieved_phase_margin_deg'), 3)}",
                        "yes" if r.get("closed_loop_stable") else "no",
                        "pass" if r.get("passed") else "FAIL",
                    )
                    for r in clearance
                ),
            )
        )
    return blocks


#: Dynamic pressures shown in the structural-mode table without ``[requirements]``.
MODE_TABLE_POINTS = 4


def structural_mode_blocks(name: str, margins: Mapping[str, Any]) -> list[Block]:
    """The table "structural modes in the loop" of one channel: for each bending or
    torsion mode, whether the loop gain- or phase-stabilises it and the open-loop peak
    ``|L|`` (dB) across its resonance, at the operating and limit dynamic pressures
    (``margins.conditions``) or, without ``[requirements]``, at a few of the study's
    dynamic pressures."""
    columns = _mode_columns(margins)
    branches: list[str] = []
    for _, point in columns:
        for mode in point.get("modes", ()):
            if mode["branch"] not in branches:
                branches.append(mode["branch"])
    blocks: list[Block] = [Heading(4, f"{name}: structural modes in the loop")]
    if not branches:
        return [*blocks, Paragraph("No structural mode in the loop.")]
    rows = []
    for branch in branches:
        cells = [branch]
        for _, point in columns:
            mode = next((m for m in point.get("modes", ()) if m["branch"] == branch), None)
            cells.append("–" if mode is None else _mode_cell(mode))
        rows.append(tuple(cells))
    blocks += [
        Paragraph(
            "A mode whose open-loop peak stays below 0 dB is gain-stabilised (it cannot "
            "cross over, whatever its phase); above 0 dB it is phase-stabilised and its "
            "stability rests on the phase at its crossover (the phase margins above). "
            "Cells: stabilisation, peak |L| (dB) at the mode's frequency (Hz)."
        ),
        Table(("mode", *(label for label, _ in columns)), tuple(rows)),
    ]
    return blocks


def _mode_columns(margins: Mapping[str, Any]) -> list[tuple[str, Mapping[str, Any]]]:
    conditions: Sequence[Mapping[str, Any]] = margins.get("conditions", ())
    if conditions:
        return [(f"{c['condition']}, {kpa(c['dynamic_pressure'])} kPa", c) for c in conditions]
    # no requirements: a few points spread over the study, qbar = 0 left out (no
    # aerodynamics, no loop gain on the modes)
    points = [p for p in margins.get("points", ()) if p.get("dynamic_pressure", 0.0) > 0.0]
    if len(points) > MODE_TABLE_POINTS:
        step = (len(points) - 1) / (MODE_TABLE_POINTS - 1)
        points = [points[round(k * step)] for k in range(MODE_TABLE_POINTS)]
    return [(f"{kpa(p['dynamic_pressure'])} kPa", p) for p in points]


def _mode_cell(mode: Mapping[str, Any]) -> str:
    kind = str(mode.get("stabilisation", "")).removesuffix("-stabilised")
    peak = mode.get("peak_db")
    peak_text = "–" if peak is None else f"{peak:+.3g} dB"
    return f"{kind}, {peak_text} at {num(mode.get('frequency_hz'), 3)} Hz"


def _crossing(value: float, crossing: Mapping[str, Any]) -> str:
    where = f"{num(crossing.get('frequency_hz'), 3)} Hz"
    branch = crossing.get("branch")
    return f"{value:.3g} at {where}" + (f" ({branch})" if branch else "")


__all__ = ["MODE_TABLE_POINTS", "margin_blocks", "structural_mode_blocks"]

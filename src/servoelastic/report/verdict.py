"""The report's first section: does the vehicle pass (``results.json["verdict"]``)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from servoelastic.report.blocks import Block, Bullets, Heading, Paragraph, Table, kpa, num


def verdict_blocks(results: Mapping[str, Any]) -> list[Block]:
    """The verdict section: overall pass/fail, a per-channel table of the lowest onsets as
    ratios to the limit dynamic pressure against the required ratio, the failing margin
    rows, and the aerodynamic-validity warnings."""
    verdict = results.get("verdict")
    if not verdict:
        return []
    channels: Mapping[str, Mapping[str, Any]] = verdict["channels"]
    fins: list[Mapping[str, Any]] = verdict.get("fins") or []
    blocks: list[Block] = [Heading(2, "Verdict")]
    if verdict["pass"] is None:
        blocks.append(
            Paragraph(
                "NOT JUDGED: the case has no [requirements] (operating and limit dynamic "
                "pressures), so there is nothing to clear against. The lowest onsets:"
            )
        )
    else:
        failed = [name for name, item in channels.items() if not item["pass"]]
        failed += [f"fin set {f['name']!r}" for f in fins if f["pass"] is False]
        if (verdict.get("loads") or {}).get("pass") is False:
            failed.append("the loads")
        blocks.append(
            Paragraph(
                "PASS: every channel meets the requirements."
                if verdict["pass"]
                else f"FAIL: {', '.join(failed)} "
                f"{'does' if len(failed) == 1 else 'do'} not meet the requirements."
            )
        )
    blocks += fin_verdict_blocks(fins)
    blocks += loads_verdict_blocks(verdict.get("loads"))
    first = next(iter(channels.values()), None)
    if first is not None and first["limit_dynamic_pressure"] is not None:
        blocks.append(
            Paragraph(
                f"Limit dynamic pressure {kpa(first['limit_dynamic_pressure'])} kPa; "
                f"free-flight flutter and divergence must lie above "
                f"{num(first['required_ratio_to_limit'], 6)} x limit "
                f"({kpa(first['required_ratio_to_limit'] * first['limit_dynamic_pressure'])}"
                " kPa), and every loop-margin row must pass."
            )
        )
    rows = []
    for name, item in channels.items():
        if item.get("mirrored_from"):
            label = f"{name} (= {item['mirrored_from']})"
        else:
            label = name
        rows.append(
            (
                label,
                _onset(item, "flutter"),
                num(item["flutter_ratio_to_limit"], 3),
                _onset(item, "divergence"),
                num(item["divergence_ratio_to_limit"], 3),
                num(item["required_ratio_to_limit"], 6),
                str(len(item["failing_margin_rows"])),
                {True: "pass", False: "FAIL", None: "not judged"}[item["pass"]],
            )
        )
    blocks.append(
        Table(
            (
                "channel",
                "lowest flutter (kPa)",
                "flutter / limit",
                "lowest divergence (kPa)",
                "divergence / limit",
                "required / limit",
                "failing margin rows",
                "result",
            ),
            tuple(rows),
        )
    )
    reasons = [
        f"{name}: {reason}"
        for name, item in channels.items()
        if not item.get("mirrored_from")
        for reason in item["reasons"]
    ]
    reasons += [reason for item in fins for reason in item["reasons"]]
    reasons += (verdict.get("loads") or {}).get("reasons", [])
    if reasons:
        blocks += [Paragraph("Why:"), Bullets(tuple(reasons))]
    mirrored = [name for name, item in channels.items() if item.get("mirrored_from")]
    if mirrored and reasons:
        blocks.append(
            Paragraph(
                f"{', '.join(mirrored)}: as {channels[mirrored[0]]['mirrored_from']} "
                "(same model by symmetry)."
            )
        )
    if verdict["warnings"]:
        blocks += [
            Paragraph(
                "Aerodynamic-validity warnings (a method used outside its range; the "
                "numbers above rest on it):"
            ),
            Bullets(tuple(verdict["warnings"])),
        ]
    else:
        blocks.append(Paragraph("No aerodynamic-validity warnings."))
    return blocks


#: How many reasons the one-line verdict quotes before pointing at the report.
VERDICT_LINE_REASONS = 2


def verdict_line(results: Mapping[str, Any]) -> str:
    """The run's verdict in one line, as ``servoelastic run`` ends: ``verdict: PASS``,
    ``verdict: FAIL: <channel>: <reason>; ...`` (the first :data:`VERDICT_LINE_REASONS`
    reasons, worded as in the report's "Why:" list, and the loads' first reason when they
    fail, then how many more) or ``verdict: no
    requirements given``."""
    verdict = results.get("verdict")
    if not verdict or verdict["pass"] is None:
        return "verdict: no requirements given"
    if verdict["pass"]:
        return "verdict: PASS"
    channels: Mapping[str, Mapping[str, Any]] = verdict["channels"]
    # a mirrored channel repeats its source's reasons (same model): quoted once, as in
    # the report
    reasons = [
        f"{name}: {reason}"
        for name, item in channels.items()
        if not item.get("mirrored_from")
        for reason in item["reasons"]
    ]
    reasons += [reason for item in verdict.get("fins") or [] for reason in item["reasons"]]
    reasons += (verdict.get("loads") or {}).get("reasons", [])
    if not reasons:  # a failing channel always has a reason; kept total all the same
        failed = [name for name, item in channels.items() if item["pass"] is False]
        return f"verdict: FAIL: {', '.join(failed)} (see report.md)"
    quoted = reasons[:VERDICT_LINE_REASONS]
    loads = (verdict.get("loads") or {}).get("reasons", [])
    if loads and loads[0] not in quoted:  # the loads' worst station is always quoted
        quoted.append(loads[0])
    shown = "; ".join(quoted)
    more = len(reasons) - len(quoted)
    return f"verdict: FAIL: {shown}" + (f" (and {more} more in report.md)" if more > 0 else "")


def loads_verdict_blocks(loads: Mapping[str, Any] | None) -> list[Block]:
    """One paragraph on the response's and the wind's loads: the least margin of safety with
    the factor of safety and its result, or why they are not judged (empty without a
    response or wind loads)."""
    if not loads:
        return []
    text = []
    worst = loads["minimum_margin_of_safety"]
    if worst is not None:  # judged: the response's own result (the wind's is its own)
        result = "pass" if worst["value"] >= 0.0 else "FAIL"
        text.append(
            f"Loads: the least margin of safety over the gusts and commands is "
            f"{num(worst['value'], 3)} at {num(worst['station'])} m ({worst['event']}, t = "
            f"{num(worst['time'])} s): capacity {num(worst['bending_capacity'])} N m / "
            f"({num(loads['factor_of_safety'])} x {num(worst['peak_bending_moment'])} N m) "
            f"- 1, negative fails: {result}."
        )
    text += _wind_verdict_text(loads.get("wind"), loads["factor_of_safety"])
    turbulence = loads["turbulence"]
    if turbulence is not None:
        most = turbulence["maximum_exceedance_rate"]
        text.append(
            f"Turbulence: {num(most['value'])} exceedances of "
            f"{num(turbulence['bending_moment_level'])} N m per second at "
            f"{num(most['station'])} m, at most {num(turbulence['required_exceedance_rate'])} "
            f"allowed: {'pass' if turbulence['pass'] else 'FAIL'}."
        )
    text += [f"Loads: {note}." for note in loads["notes"]]
    return [Paragraph(" ".join(text))] if text else []


def _wind_verdict_text(wind: Mapping[str, Any] | None, factor: float) -> list[str]:
    """The wind's least margin along the trajectory and, with gusts on top, at max q alpha
    (nothing without a wind or a capacity: the notes say so)."""
    if not wind or wind["minimum_margin_of_safety"] is None:
        return []
    result = {True: "pass", False: "FAIL", None: "not judged"}
    worst = wind["minimum_margin_of_safety"]
    j = wind["stations"].index(worst["station"])
    q_alpha = wind["q_alpha_of_peak"][j] * 180.0 / math.pi / 1e3
    text = [
        f"Wind: the least margin of safety along the trajectory is {num(worst['value'], 3)} "
        f"at {num(worst['station'])} m (t = {num(worst['time'])} s, Mach "
        f"{num(wind['mach_of_peak'][j], 3)}, q alpha {num(q_alpha, 3)} kPa deg): capacity "
        f"{num(worst['bending_capacity'])} N m / ({num(factor)} x "
        f"{num(worst['peak_bending_moment'])} N m) - 1, negative fails: "
        f"{result[wind['pass']]}."
    ]
    gust = wind["gust"]
    if gust is not None and gust["minimum_margin_of_safety"] is not None:
        least = gust["minimum_margin_of_safety"]
        text.append(
            f"{least['event'].capitalize()} at max q alpha (t = {num(least['time'])} s): "
            f"the least margin of safety is {num(least['value'], 3)} at "
            f"{num(least['station'])} m: capacity {num(least['bending_capacity'])} N m / "
            f"({num(factor)} x {num(least['peak_bending_moment'])} N m) - 1: "
            f"{result[gust['pass']]}."
        )
    return text


def fin_verdict_blocks(fins: list[Mapping[str, Any]]) -> list[Block]:
    """One row per flexible fin set: its isolated onsets at the flight condition over the
    limit, its smallest margin along the trajectory and its result (empty without one)."""
    if not fins:
        return []
    rows = tuple(
        (
            str(item["name"]),
            "not analysed"
            if not item["analysed"]
            else _fin_onset(item["flutter_dynamic_pressure"], item["flutter_branch"]),
            num(item["flutter_ratio_to_limit"], 3),
            "not analysed"
            if not item["analysed"]
            else _fin_onset(item["divergence_dynamic_pressure"], item["divergence_branch"]),
            num(item["trajectory_min_margin"], 3),
            num(item["required_ratio_to_limit"], 6),
            {True: "pass", False: "FAIL", None: "not judged"}[item["pass"]],
        )
        for item in fins
    )
    return [
        Paragraph(
            "Flexible fin sets, each on its own at the flight condition (docs/fins.md): "
            "isolated flutter and divergence against the same required ratio, and the "
            "margin qbar_crit/qbar along the trajectory against the same factor:"
        ),
        Table(
            (
                "fin set",
                "isolated flutter (kPa)",
                "flutter / limit",
                "isolated divergence (kPa)",
                "smallest trajectory margin",
                "required",
                "result",
            ),
            rows,
        ),
    ]


def _fin_onset(qbar: float | None, branch: str | None) -> str:
    return "none in the sweep" if qbar is None else f"{kpa(qbar)} ({branch})"


def _onset(item: Mapping[str, Any], kind: str) -> str:
    qbar = item[f"{kind}_dynamic_pressure"]
    if qbar is None:
        return f"none up to {kpa(item['sweep_stop'])}"
    return f"{kpa(qbar)} ({item[f'{kind}_branch']})"


__all__ = ["VERDICT_LINE_REASONS", "fin_verdict_blocks", "verdict_blocks", "verdict_line"]

"""The report's "Response and loads" section, from ``results.json["response"]`` only: the
inputs, the peaks with their times, the bending-moment envelope along the body and the
margins against the allowable moment (docs/loads.md, "Time responses")."""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any

from servoelastic.plot.response import ENVELOPE_PLOT, HISTORY_PLOT, PSD_PLOT
from servoelastic.report.blocks import Block, Bullets, Heading, Image, Paragraph, Table, num

#: Peaks shown: key, label, unit, scale from SI.
PEAK_ROWS = (
    ("bending_moment", "bending moment", "N m", 1.0),
    ("shear_force", "shear force", "N", 1.0),
    ("alpha", "angle of attack", "deg", 180.0 / math.pi),
    ("q", "pitch rate (rigid)", "deg/s", 180.0 / math.pi),
    ("beta", "sideslip", "deg", 180.0 / math.pi),
    ("r", "yaw rate (rigid)", "deg/s", 180.0 / math.pi),
    ("p", "roll rate (rigid)", "deg/s", 180.0 / math.pi),
    ("sensed_rate", "gyro output", "deg/s", 180.0 / math.pi),
    ("deflection", "actuator deflection", "deg", 180.0 / math.pi),
    ("deflection_rate", "actuator rate", "deg/s", 180.0 / math.pi),
    ("normal_acceleration", "normal acceleration (CG)", "m/s^2", 1.0),
    ("pitch_acceleration", "pitch acceleration", "rad/s^2", 1.0),
    ("lateral_acceleration", "lateral acceleration (CG)", "m/s^2", 1.0),
    ("yaw_acceleration", "yaw acceleration", "rad/s^2", 1.0),
    ("roll_acceleration", "roll acceleration", "rad/s^2", 1.0),
)


def _inputs(inputs: Mapping[str, Any]) -> tuple[str, ...]:
    items = []
    for g in inputs["gusts"]:
        shape = f"H = {num(g['gradient_length'])} m" if g["kind"] == "one-minus-cosine" else ""
        front = "penetrating the body" if g["penetration"] else "uniform over the body"
        items.append(
            f"gust {g['kind']}, {num(g['velocity'])} m/s {shape}, from {num(g['start'])} s, {front}"
        )
    for c in inputs["commands"]:
        width = f", width {num(c['width'])} s" if c["kind"] == "doublet" else ""
        items.append(
            f"{c['kind']} of the {c['channel']} loop reference, {num(c['amplitude'])} rad/s, "
            f"from {num(c['start'])} s{width}"
        )
    return tuple(items)


def response_blocks(results: Mapping[str, Any], plots: Iterable[str] = ()) -> list[Block]:
    """The "Response and loads" section (empty when ``results["response"]`` is null)."""
    response = results.get("response")
    if not response:
        return []
    available = set(plots)
    blocks: list[Block] = [Heading(2, "Response and loads")]
    if "time" in response:
        blocks += _time_blocks(response, available)
    if "turbulence" in response:
        blocks += turbulence_blocks(response["turbulence"], available)
    if "wind" in response:
        from servoelastic.report.wind_content import wind_blocks

        blocks += wind_blocks(response["wind"], available)
    return blocks


def turbulence_blocks(doc: Mapping[str, Any], available: set[str]) -> list[Block]:
    """Turbulence: rms values and zero crossings, the moment's rms and exceedance rates."""
    front = "penetrating the body" if doc["penetration"] else "uniform over the body"
    blocks: list[Block] = [
        Heading(3, "Turbulence"),
        Paragraph(
            f"{doc['model']} turbulence (MIL-HDBK-1797), {num(doc['intensity'])} m/s rms, "
            f"L = {num(doc['scale_length'])} m, {front}, at "
            f"{num(doc['dynamic_pressure'] / 1e3)} kPa: rms values from the PSDs of the "
            "closed loop's frequency response; exceedance rates by Rice's formula "
            '(docs/loads.md, "Turbulence").'
        ),
    ]
    rows = []
    for key, label, unit, scale in PEAK_ROWS[2:]:
        out = doc["outputs"].get(key)
        if out is not None:
            rows.append((label, num(scale * out["rms"], 5), unit, num(out["zero_crossing_rate"])))
    blocks.append(Table(("quantity", "rms", "unit", "zero crossings (1/s)"), tuple(rows)))
    loads = doc["loads"]
    headers = ["station (m)", "rms M (N m)", "rms V (N)", "zero crossings (1/s)"]
    capacity = loads["bending_capacity"]
    if capacity is not None:
        headers += ["allowable (N m)", "exceedances of the allowable (1/s)"]
    table = []
    for j, s in enumerate(loads["stations"]):
        row = [num(s), num(loads["bending_moment_rms"][j], 5), num(loads["shear_force_rms"][j], 5)]
        row += [num(loads["bending_moment_zero_crossing_rate"][j])]
        if capacity is not None:
            row += [num(capacity[j], 5), num(loads["capacity_exceedance_rate"][j], 3)]
        table.append(tuple(row))
    blocks.append(Table(tuple(headers), tuple(table)))
    if PSD_PLOT in available:
        blocks.append(Image(PSD_PLOT, "Power spectral densities in turbulence."))
    return blocks


def _time_blocks(response: Mapping[str, Any], available: set[str]) -> list[Block]:
    inputs, loads, peaks = response["inputs"], response["loads"], response["peaks"]
    step = "automatic" if inputs["automatic_time_step"] else "given"
    blocks: list[Block] = [
        Paragraph(
            f"The closed {inputs['channel']} loop ({inputs['bending_modes']} bending modes) at "
            f"{num(inputs['dynamic_pressure'] / 1e3)} kPa and {num(inputs['speed'])} m/s, "
            "responding to the inputs below together (each from its start), integrated "
            f"exactly with a {num(inputs['time_step'])} s time step ({step}) over "
            f"{num(inputs['duration'])} s; shear and bending moment along the body by force "
            "summation with the rigid and elastic inertia loads (docs/loads.md). The loop "
            "reference enters at the actuator command, u = gain (e + z)."
        ),
        Bullets(_inputs(inputs)),
    ]
    rows = []
    for key, label, unit, scale in PEAK_ROWS:
        p = peaks.get(key)
        if p is None:
            continue
        where = num(p["station"]) if "station" in p else ""
        rows.append((label, num(scale * p["value"], 5), unit, num(p["time"]), where))
    blocks.append(Table(("peak", "value", "unit", "time (s)", "station (m)"), tuple(rows)))
    env = loads["bending_moment_envelope"]
    capacity = loads["bending_capacity"]
    headers = ["station (m)", "max M (N m)", "at (s)", "min M (N m)", "at (s)"]
    if capacity is not None:
        headers += ["allowable (N m)", "margin of safety"]
    from servoelastic.response.static import ZERO_LOAD

    scale = max(max(map(abs, env["maximum"])), max(map(abs, env["minimum"])))

    def shown(value: float) -> str:  # the rounding of a zero (a free end) as 0
        return "0" if abs(value) <= ZERO_LOAD * scale else num(value, 5)

    table_rows = []
    for j, s in enumerate(loads["stations"]):
        row = [num(s), shown(env["maximum"][j]), num(env["time_of_maximum"][j])]
        row += [shown(env["minimum"][j]), num(env["time_of_minimum"][j])]
        if capacity is not None:
            row += [num(capacity[j], 5), num(loads["margin_of_safety"][j], 3)]
        table_rows.append(tuple(row))
    blocks.append(Table(tuple(headers), tuple(table_rows)))
    worst = loads["minimum_margin_of_safety"]
    if worst is not None:
        verdict = "fails" if worst["value"] < 0.0 else "holds"
        blocks.append(
            Paragraph(
                f"Minimum margin of safety {num(worst['value'], 3)} at {num(worst['station'])} "
                f"m, {num(worst['time'])} s (allowable / max |M| - 1): the structure {verdict}."
            )
        )
    for file, caption in (
        (HISTORY_PLOT, "Inputs, angle of attack, rates, actuator and the moment at the peak "
         "station over time."),
        (ENVELOPE_PLOT, "Bending moment envelope along the body, with the allowable moment."),
    ):  # fmt: skip
        if file in available:
            blocks.append(Image(file, caption))
    return blocks


__all__ = ["ENVELOPE_PLOT", "HISTORY_PLOT", "response_blocks", "turbulence_blocks"]

"""The report's "Wind (q-alpha) loads" subsection, from ``results.json["response"]["wind"]``
only: the condition of largest ``q alpha_w``, the peak moment, the envelope along the body
with the margins, and the figure (docs/loads.md, "Wind along the trajectory")."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from servoelastic.plot.wind import WIND_PLOT
from servoelastic.report.blocks import Block, Heading, Image, Paragraph, Table, num


def wind_blocks(doc: Mapping[str, Any], available: set[str]) -> list[Block]:
    """The subsection: a paragraph of what was computed, the max-q-alpha table, the
    envelope table (with the gusts on top and the margins where given), the figure."""
    kind = "rigid body" if doc["rigid"] else f"flexible, {doc['bending_modes']} bending modes"
    top = doc["max_q_alpha"]
    blocks: list[Block] = [
        Heading(3, "Wind (q-alpha) loads"),
        Paragraph(
            f"The wind profile flown along the trajectory ({len(doc['time'])} points): at each "
            "time the wind at that altitude gives "
            + (
                "alpha_w = atan(w / V), all of it normal to the body axis (a vertical flight "
                "path is assumed)"
                if doc["flight_path"] == "vertical"
                else "alpha_w = atan2(w sin gamma, V + w cos gamma) on the trajectory's flight "
                "path angle gamma = asin((dh/dt) / V)"
            )
            + "; the quasi-static loads at that time's "
            f"dynamic pressure and Mach number with inertia relief ({kind}), "
            + (
                "the pitch surfaces at the deflection that balances the pitch moment (trim)"
                if doc["trim"]
                else "fins undeflected (no trim: the vehicle held at alpha_w, with its pitch "
                "acceleration)"
            )
            + "; docs/loads.md."
        ),
    ]
    peak = doc["peak_bending_moment"]
    rows = [
        ("max |q alpha_w|", num(top["value"] * 180.0 / math.pi / 1e3, 5), "kPa deg",
         num(top["time"]), ""),
        ("alpha_w there", num(math.degrees(top["angle_of_attack"]), 4), "deg",
         num(top["time"]), ""),
        ("dynamic pressure there", num(top["dynamic_pressure"] / 1e3, 5), "kPa",
         num(top["time"]), ""),
        ("peak |bending moment|", num(abs(peak["value"]), 5), "N m", num(peak["time"]),
         num(peak["station"])),
    ]  # fmt: skip
    if doc["trim"]:
        k = doc["time"].index(top["time"])
        rows.insert(3, ("trim deflection there", num(math.degrees(doc["deflection"][k]), 4),
                        "deg", num(top["time"]), ""))  # fmt: skip
    blocks.append(Table(("quantity", "value", "unit", "time (s)", "station (m)"), tuple(rows)))
    gust = doc["gust"]
    capacity = doc["bending_capacity"]
    headers = ["station (m)", "peak M (N m)", "at (s)"]
    if gust is not None:
        headers.append(f"with gusts at {num(gust['time'])} s (N m)")
    if capacity is not None:
        headers += ["allowable (N m)", "margin of safety"]
        if gust is not None:
            headers.append("margin with gusts")
    from servoelastic.response.static import ZERO_LOAD

    scale = max(abs(v) for v in doc["bending_moment_peak"])

    def shown(value: float) -> str:  # the rounding of a zero (a free end) as 0
        return "0" if abs(value) <= ZERO_LOAD * scale else num(value, 5)

    def margin(value: float | None) -> str:
        return "-" if value is None else num(value, 3)

    table = []
    for j, s in enumerate(doc["stations"]):
        row = [
            num(s),
            shown(doc["bending_moment_peak"][j]),
            num(doc["bending_moment_peak_time"][j]),
        ]
        if gust is not None:
            row.append(shown(gust["bending_moment_peak"][j]))
        if capacity is not None:
            row += [num(capacity[j], 5), margin(doc["margin_of_safety"][j])]
            if gust is not None:
                row.append(margin(gust["margin_of_safety"][j]))
        table.append(tuple(row))
    blocks.append(Table(tuple(headers), tuple(table)))
    for label, worst in (
        ("wind", doc["minimum_margin_of_safety"]),
        ("wind and gusts", None if gust is None else gust["minimum_margin_of_safety"]),
    ):
        if worst is not None:
            verdict = "fails" if worst["value"] < 0.0 else "holds"
            blocks.append(
                Paragraph(
                    f"Minimum margin of safety ({label}) {num(worst['value'], 3)} at "
                    f"{num(worst['station'])} m (allowable / max |M| - 1): the structure "
                    f"{verdict}."
                )
            )
    if WIND_PLOT in available:
        blocks.append(Image(WIND_PLOT, "q alpha_w over the flight and the moment envelope."))
    return blocks


__all__ = ["wind_blocks"]

"""Human output of ``servoelastic response``'s wind part: the largest ``q alpha_w`` and the
q-alpha loads envelope along the body with the margins (docs/loads.md, "Wind along the
trajectory")."""

from __future__ import annotations

import math
from typing import Any

from servoelastic.cli.common import console, print_warnings


def print_wind(name: str, doc: dict[str, Any]) -> None:
    """The condition of largest ``|q alpha_w|``, then per station the peak moment over the
    flight and its time, with the gusts on top and the margins where computed."""
    from rich.table import Table

    from servoelastic.response.static import ZERO_LOAD

    kind = "rigid body" if doc["rigid"] else f"flexible, {doc['bending_modes']} bending modes"
    top = doc["max_q_alpha"]
    k = doc["time"].index(top["time"])
    fins = (
        f"trimmed, {math.degrees(doc['deflection'][k]):.4g} deg there"
        if doc["trim"]
        else "fins undeflected"
    )
    console.print(
        f"{name}: wind along the trajectory ({len(doc['time'])} points, {kind}, "
        f"{doc['flight_path']} flight path): max |q "
        f"alpha_w| {top['value'] * 180.0 / math.pi / 1e3:.5g} kPa deg at {top['time']:.4g} s "
        f"(alpha_w {math.degrees(top['angle_of_attack']):.4g} deg, qbar "
        f"{top['dynamic_pressure'] / 1e3:.5g} kPa; {fins})"
    )
    gust = doc["gust"]
    capacity = doc["bending_capacity"]
    table = Table(
        title="q-alpha loads: peak bending moment over the flight (loads ahead of the cut)"
    )
    headers = ["station (m)", "peak M (N m)", "at (s)"]
    if gust is not None:
        headers.append(f"with gusts at {gust['time']:.4g} s (N m)")
    if capacity is not None:
        headers += ["capacity (N m)", "margin of safety"]
        if gust is not None:
            headers.append("margin with gusts")
    for header in headers:
        table.add_column(header, justify="right")
    scale = max(abs(v) for v in doc["bending_moment_peak"])

    def shown(value: float) -> str:  # the rounding of a zero (a free end) as 0
        return "0" if abs(value) <= ZERO_LOAD * scale else f"{value:.5g}"

    def margin(value: float | None) -> str:
        return "-" if value is None else f"{value:.3g}"

    for j, s in enumerate(doc["stations"]):
        row = [f"{s:.4g}", shown(doc["bending_moment_peak"][j])]
        row.append(f"{doc['bending_moment_peak_time'][j]:.4g}")
        if gust is not None:
            row.append(shown(gust["bending_moment_peak"][j]))
        if capacity is not None:
            row += [f"{capacity[j]:.5g}", margin(doc["margin_of_safety"][j])]
            if gust is not None:
                row.append(margin(gust["margin_of_safety"][j]))
        table.add_row(*row)
    console.print(table)
    peak = doc["peak_bending_moment"]
    console.print(
        f"peak |bending moment| {abs(peak['value']):.6g} N m at {peak['station']:.4g} m, "
        f"{peak['time']:.4g} s"
    )
    for label, worst in (
        ("wind", doc["minimum_margin_of_safety"]),
        ("wind and gusts", None if gust is None else gust["minimum_margin_of_safety"]),
    ):
        if worst is not None:
            verdict = "fails" if worst["value"] < 0.0 else "holds"
            console.print(
                f"minimum margin of safety ({label}) {worst['value']:.3g} at "
                f"{worst['station']:.4g} m (capacity / max |M| - 1): the structure {verdict}"
            )
    print_warnings(doc["warnings"])


__all__ = ["print_wind"]

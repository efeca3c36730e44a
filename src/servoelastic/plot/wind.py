"""The wind (q-alpha) loads figure: ``q alpha_w`` and the wind's angle of attack over the
flight, and the envelope of the bending moment along the body with the allowable moment.

Built without ``pyplot`` (no GUI backend, no global figure state); the caller saves it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from servoelastic.response.wind import WindLoads

#: File name of the wind loads figure (``servoelastic response --plot DIR`` and ``run``).
WIND_PLOT = "wind_loads.png"


def wind_figure(wind: WindLoads, title: str = "") -> Figure:
    """Top: ``q alpha_w`` (kPa deg) and ``alpha_w`` (deg) versus time (s); bottom: the peak
    over time of ``|M|`` at each station (N m), with the gusts on top where computed and
    the allowable moment where given."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8.0, 6.4))
    if title:
        fig.suptitle(title)
    top, bottom = fig.subplots(2, 1, squeeze=True)
    top.plot(wind.time, wind.q_alpha * np.degrees(1.0) / 1e3, "-o", markersize=2.5)
    top.set_xlabel("time (s)")
    top.set_ylabel("q alpha_w (kPa deg)")
    top.grid(True, linewidth=0.3)
    k = wind.max_q_alpha_index
    top.axvline(wind.time[k], color="0.5", linewidth=0.6)
    twin = top.twinx()
    twin.plot(wind.time, np.degrees(wind.angle_of_attack), "--", color="C1", linewidth=0.9)
    twin.set_ylabel("alpha_w (deg), dashed", color="C1")
    s = wind.stations
    peak = np.abs(wind.bending_moment_peak)
    bottom.plot(s, peak, "-o", markersize=2.5, label="wind: max over time of |M|")
    bottom.plot(
        s, np.abs(wind.bending_moment[k]), "-", linewidth=0.9, label=f"wind at {wind.time[k]:g} s"
    )
    if wind.gust is not None:
        bottom.plot(s, wind.gust.peak, "-s", markersize=2.5, label="wind + gusts there")
    if wind.bending_capacity is not None:
        bottom.plot(s, wind.bending_capacity, "k--", linewidth=1.0, label="allowable")
    bottom.set_xlabel("station aft of the nose tip (m)")
    bottom.set_ylabel("|bending moment| (N m)")
    bottom.grid(True, linewidth=0.3)
    bottom.legend(fontsize=8)
    fig.tight_layout()
    return fig


__all__ = ["WIND_PLOT", "wind_figure"]

"""Envelope figure: critical dynamic pressure and altitude versus Mach, per channel (and per
flexible fin set, ``fin-<name>``: its isolated matched crossings, docs/fins.md).

Built without ``pyplot``; the caller saves the returned figure.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from servoelastic.flight.envelope import Envelope
    from servoelastic.vehicle import Requirements

KPA = 1e-3  # Pa -> kPa
KM = 1e-3  # m -> km

#: Altitudes (km) of the constant-altitude lines ``qbar = 0.7 p(h) M^2``.
ALTITUDE_LINES_KM = (0.0, 10.0, 20.0, 30.0, 40.0)

_STYLE = {"flutter": ("C3", "o"), "divergence": ("C0", "s")}


def envelope_figure(envelope: Envelope, requirements: Requirements | None = None) -> Figure:
    """One row per channel: the onsets' dynamic pressure (kPa, left) against Mach, with
    lines of constant altitude and the operating and limit dynamic pressures; the onsets'
    altitude (km, right; crossings below sea level drawn at 0 as open markers)."""
    from matplotlib.figure import Figure

    from servoelastic.atmosphere import matched_dynamic_pressure

    groups = [p.crossings() for p in envelope.points]
    names = list(dict.fromkeys(name for g in groups for name in g))
    rows = max(len(names), 1)
    # fixed margins (inches), not the constrained layout engine: it costs a second draw
    # and a layout pass per saved figure (docs/performance.md)
    total, top, bottom, gap = 3.4 * rows, 0.3, 0.55, 0.75
    fig = Figure(figsize=(10.0, total))
    fig.subplots_adjust(
        left=0.8 / 10.0,
        right=1.0 - 0.12 / 10.0,
        top=1.0 - top / total,
        bottom=bottom / total,
        wspace=0.95 / ((10.0 - 0.92 - 0.95) / 2),
        hspace=gap / ((total - top - bottom - (rows - 1) * gap) / rows),
    )
    mach = np.array([p.mach for p in envelope.points])
    dense = np.linspace(float(mach.min()), float(mach.max()), 100) if mach.size else mach
    q_max = max(
        (c.dynamic_pressure for g in groups for cs in g.values() for c in cs),
        default=1.0,
    )
    for row, name in enumerate(names):
        q_ax = fig.add_subplot(rows, 2, 2 * row + 1)
        h_ax = fig.add_subplot(rows, 2, 2 * row + 2)
        top = 1.15 * q_max * KPA
        for h_km in ALTITUDE_LINES_KM:
            q = matched_dynamic_pressure(h_km / KM, dense, envelope.temperature_offset) * KPA
            q_ax.plot(dense, q, color="0.75", lw=0.8, zorder=1)
            shown = np.flatnonzero(q < 0.95 * top)
            if shown.size:  # label each line where it leaves the axes (or at the right end)
                k = int(shown[-1])
                q_ax.annotate(f"{h_km:g} km", (dense[k], q[k]), fontsize=7, color="0.45")
        if requirements is not None:
            for value, label, style in (
                (requirements.operating_dynamic_pressure, "operating", "--"),
                (requirements.limit_dynamic_pressure, "limit", ":"),
            ):
                q_ax.axhline(value * KPA, color="0.3", ls=style, lw=0.9, label=label)
        for kind, (color, marker) in _STYLE.items():
            for onset in (True, False):
                pts = [
                    (p.mach, c)
                    for p, g in zip(envelope.points, groups, strict=True)
                    for c in g.get(name, ())
                    if c.kind == kind and c.onset == onset
                ]
                if not pts:
                    continue
                label = f"{kind} {'onset' if onset else 'recovery'}"
                face = color if onset else "none"
                # marker-only lines, not scatter collections: the same markers, and a
                # Line2D is cheaper to build and draw than a PathCollection
                marks: dict[str, Any] = {
                    "linestyle": "none",
                    "marker": marker,
                    "color": color,
                    "markerfacecolor": face,
                    "markersize": 6.0,  # scatter's default size (36 pt^2)
                    "zorder": 3,
                }
                q_ax.plot(
                    [mp for mp, _ in pts],
                    [c.dynamic_pressure * KPA for _, c in pts],
                    label=label,
                    **marks,
                )
                inside = [(mp, c) for mp, c in pts if c.point.altitude is not None]
                below = [mp for mp, c in pts if c.point.below_sea_level]
                if inside:
                    h_ax.plot(
                        [mp for mp, _ in inside],
                        [(c.point.altitude or 0.0) * KM for _, c in inside],
                        label=label,
                        **marks,
                    )
                if below:
                    h_ax.plot(
                        below,
                        [0.0] * len(below),
                        label=f"{kind} below sea level",
                        **{**marks, "marker": "v", "markerfacecolor": color},
                    )
        q_ax.set_ylim(0.0, top)
        q_ax.set_xlabel("Mach number")
        q_ax.set_ylabel("critical dynamic pressure (kPa)")
        q_ax.set_title(f"{name}: matched-point crossings", fontsize=10)
        q_ax.legend(fontsize=7, loc="best", framealpha=0.6)
        h_ax.set_xlabel("Mach number")
        h_ax.set_ylabel("altitude (km)")
        h_ax.set_title(f"{name}: altitude of the crossings", fontsize=10)
        h_ax.axhline(0.0, color="0.4", lw=0.8)
        h_ax.set_xlim(q_ax.get_xlim())
        if h_ax.get_legend_handles_labels()[0]:
            h_ax.legend(fontsize=7, loc="best", framealpha=0.6)
    return fig


__all__ = ["envelope_figure"]

"""Time-response figures: the inputs and outputs over time, and the bending-moment envelope
along the body with the allowable moment.

Built without ``pyplot`` (no GUI backend, no global figure state); the caller saves it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from servoelastic.analysis.response import ResponseAnalysis, TurbulenceAnalysis

#: File names of the response figures (``servoelastic response --plot DIR`` and ``run``).
HISTORY_PLOT = "response_time_histories.png"
ENVELOPE_PLOT = "response_moment_envelope.png"
PSD_PLOT = "response_turbulence_psd.png"


def time_history_figure(analysis: ResponseAnalysis, title: str = "") -> Figure:
    """Inputs, angle of attack, gyro output, actuator deflection and rate, normal
    acceleration and the bending moment at the peak's station, over time (s)."""
    from matplotlib.figure import Figure

    events = analysis.events
    r = events.response
    t = r.time
    j = int(np.argmax(np.abs(r.bending_moment).max(axis=0)))
    panels: list[tuple[str, list[tuple[np.ndarray, str]]]] = [
        (
            "input",
            [(events.gust_velocity, "gust at nose (m/s)"), (events.reference, "reference (rad/s)")],
        ),
    ]
    roll = analysis.channel == "roll"
    names = r.state_names
    if roll:  # p is the rate itself: no incidence, no bending
        rates = [(np.degrees(r.states[:, 0]), "p (rigid)")]
    else:
        angle = "angle of attack" if analysis.channel == "pitch" else "sideslip"
        panels.append((f"{angle} (deg)", [(np.degrees(r.states[:, 0]), names[0])]))
        rates = [(np.degrees(r.states[:, 1]), f"{names[1]} (rigid)")]
    if r.sensed_rate is not None:
        panels.append(("rate (deg/s)", [*rates, (np.degrees(r.sensed_rate), "gyro")]))
    if r.deflection is not None and r.deflection_rate is not None:
        panels.append(("deflection (deg)", [(np.degrees(r.deflection), "delta")]))
        panels.append(("deflection rate (deg/s)", [(np.degrees(r.deflection_rate), "delta'")]))
    if not roll:
        accel = "normal" if analysis.channel == "pitch" else "lateral"
        panels.append((f"{accel} accel. (m/s^2)", [(r.normal_acceleration, "at CG")]))
        panels.append(
            (
                "bending moment (N m)",
                [(r.bending_moment[:, j], f"at {r.stations[j]:.4g} m (peak station)")],
            )
        )
    fig = Figure(figsize=(8.0, 1.7 * len(panels) + 0.6))
    if title:
        fig.suptitle(title)
    axes = fig.subplots(len(panels), 1, sharex=True, squeeze=False)[:, 0]
    for ax, (label, lines) in zip(axes, panels, strict=True):
        for values, name in lines:
            ax.plot(t, values, linewidth=0.9, label=name)
        ax.set_ylabel(label, fontsize=8)
        ax.grid(True, linewidth=0.3)
        ax.legend(fontsize=7, loc="upper right")
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    return fig


def moment_envelope_figure(analysis: ResponseAnalysis, title: str = "") -> Figure:
    """The largest and smallest bending moment over time at each station (N m), with
    ``+-`` the allowable moment when the case gives ``bending_capacity``."""
    from matplotlib.figure import Figure

    r = analysis.events.response
    env = analysis.moment_envelope
    fig = Figure(figsize=(8.0, 4.0))
    ax = fig.add_subplot(1, 1, 1)
    ax.plot(r.stations, env.maximum, "-o", markersize=2.5, label="max over time")
    ax.plot(r.stations, env.minimum, "-o", markersize=2.5, label="min over time")
    ax.fill_between(r.stations, env.minimum, env.maximum, alpha=0.15)
    if analysis.bending_capacity is not None:
        cap = analysis.bending_capacity
        ax.plot(r.stations, cap, "k--", linewidth=1.0, label="allowable")
        ax.plot(r.stations, -cap, "k--", linewidth=1.0)
    ax.axhline(0.0, color="0.5", linewidth=0.5)
    ax.set_xlabel("station aft of the nose tip (m)")
    ax.set_ylabel("bending moment (N m, nose up)")
    ax.grid(True, linewidth=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title or "bending moment envelope", fontsize=10)
    fig.tight_layout()
    return fig


def psd_figure(analysis: TurbulenceAnalysis, title: str = "") -> Figure:
    """Log-log PSDs versus frequency (Hz): the gust velocity, the gyro output and the
    deflection, and the bending moment at the station of largest rms."""
    from matplotlib.figure import Figure

    r = analysis.response
    f = r.omega / (2.0 * np.pi)
    to_hz = 2.0 * np.pi  # a PSD per rad/s times 2 pi is per Hz
    moment = r.series("bending_moment")
    j = int(moment[np.argmax(r.rms[moment])])
    panels = [("gust velocity ((m/s)^2/Hz)", r.gust_psd)]
    for name, unit in (("sensed_rate", "(rad/s)^2/Hz"), ("deflection", "rad^2/Hz")):
        if name in r.output_names:
            panels.append((f"{name} ({unit})", r.psd[:, r.output_names.index(name)]))
    station = r.stations[j - int(moment[0])]
    panels.append((f"bending moment at {station:.4g} m ((N m)^2/Hz)", r.psd[:, j]))
    fig = Figure(figsize=(8.0, 2.0 * len(panels) + 0.6))
    if title:
        fig.suptitle(title)
    axes = fig.subplots(len(panels), 1, sharex=True, squeeze=False)[:, 0]
    for ax, (label, values) in zip(axes, panels, strict=True):
        positive = np.where(values > 0.0, values * to_hz, np.nan)
        ax.loglog(f, positive, linewidth=0.9)
        ax.set_ylabel(label, fontsize=7)
        ax.grid(True, which="both", linewidth=0.3)
    axes[-1].set_xlabel("frequency (Hz)")
    fig.tight_layout()
    return fig


__all__ = [
    "ENVELOPE_PLOT",
    "HISTORY_PLOT",
    "PSD_PLOT",
    "moment_envelope_figure",
    "psd_figure",
    "time_history_figure",
]

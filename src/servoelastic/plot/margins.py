"""Loop-margin figures: Bode, Nichols and Nyquist of one broken loop, and margins versus
dynamic pressure for the run report.

Each function takes result objects from :mod:`servoelastic.margins` and returns a
:class:`matplotlib.figure.Figure` built without ``pyplot``; the caller saves it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from servoelastic.margins.study import LoopAnalysis, MarginStudy
    from servoelastic.vehicle import Requirements

KPA = 1e-3  # Pa -> kPa


def _figure(rows: int = 1, height: float = 4.0, width: float = 7.5) -> tuple[Figure, list[Axes]]:
    from matplotlib.figure import Figure

    # fixed margins (inches) rather than the constrained layout engine, which costs a
    # second draw and a layout pass per saved figure (docs/performance.md)
    total, top, bottom, gap = height * rows, 0.3, 0.55, 0.35
    axes_height = (total - top - bottom - (rows - 1) * gap) / rows
    fig = Figure(figsize=(width, total))
    fig.subplots_adjust(
        left=0.85 / width,
        right=1.0 - 0.12 / width,
        top=1.0 - top / total,
        bottom=bottom / total,
        hspace=gap / axes_height,
    )
    axes = [fig.add_subplot(rows, 1, i + 1) for i in range(rows)]
    return fig, axes


def _title(analysis: LoopAnalysis, what: str) -> str:
    verdict = "stable" if analysis.closed_loop_stable else "UNSTABLE"
    return (
        f"{analysis.channel or 'loop'} {what} at {analysis.dynamic_pressure * KPA:g} kPa "
        f"(closed loop {verdict})"
    )


def bode_figure(analysis: LoopAnalysis) -> Figure:
    """Magnitude (dB) and phase (deg) of ``L(j omega)`` against frequency (Hz), crossings
    marked and labelled with their branch."""
    fig, (mag_ax, ph_ax) = _figure(rows=2, height=3.2)
    response = analysis.margins.response
    f = response.frequency_hz
    mag_ax.semilogx(f, response.magnitude_db, color="C0")
    mag_ax.axhline(0.0, color="0.4", lw=0.8)
    ph_ax.semilogx(f, response.phase_deg, color="C0")
    lo, hi = np.nanmin(response.phase_deg), np.nanmax(response.phase_deg)
    for k in range(int(np.floor((lo + 180) / 360)), int(np.ceil((hi + 180) / 360)) + 1):
        ph_ax.axhline(-180.0 + 360.0 * k, color="0.4", lw=0.8)
    # every gain margin drawn, the three smallest labelled (more would overprint)
    labelled = sorted(analysis.margins.gain_margins, key=lambda g: abs(g.db))[:3]
    for g in analysis.margins.gain_margins:
        mag_ax.plot([g.frequency_hz] * 2, [0.0, -g.db], color="C3", lw=1.5)
        if g in labelled:
            mag_ax.annotate(
                f"GM {g.db:+.1f} dB ({g.branch})",
                (g.frequency_hz, -g.db),
                xytext=(4, -10),
                textcoords="offset points",
                fontsize=7,
                color="C3",
            )
    for p in analysis.margins.phase_margins:
        ph_ax.axvline(p.frequency_hz, color="C2", lw=0.8, ls=":")
        mag_ax.axvline(p.frequency_hz, color="C2", lw=0.8, ls=":")
        ph_ax.annotate(
            f"PM {p.deg:+.0f}° ({p.branch})",
            (p.frequency_hz, lo),
            rotation=90,
            fontsize=7,
            color="C2",
        )
    mag_ax.set_ylabel("|L| (dB)")
    ph_ax.set_ylabel("phase of L (deg)")
    ph_ax.set_xlabel("frequency (Hz)")
    mag_ax.set_title(_title(analysis, "loop (broken at the actuator command)"))
    for ax in (mag_ax, ph_ax):
        ax.grid(True, which="both", lw=0.3)
    return fig


def nichols_figure(analysis: LoopAnalysis) -> Figure:
    """Magnitude (dB) against phase (deg) of ``L(j omega)``, the critical points marked."""
    fig, (ax,) = _figure(height=5.0, width=6.5)
    response = analysis.margins.response
    phase = response.phase_deg
    ax.plot(phase, response.magnitude_db, color="C0")
    lo, hi = np.nanmin(phase), np.nanmax(phase)
    for k in range(int(np.floor((lo + 180) / 360)), int(np.ceil((hi + 180) / 360)) + 1):
        ax.plot([-180.0 + 360.0 * k], [0.0], "r+", ms=12, mew=2)
    ax.axhline(0.0, color="0.4", lw=0.8)
    ax.set_xlabel("phase of L (deg)")
    ax.set_ylabel("|L| (dB)")
    ax.set_title(_title(analysis, "Nichols"))
    ax.grid(True, lw=0.3)
    return fig


def nyquist_figure(analysis: LoopAnalysis, radius: float = 3.0) -> Figure:
    """``L(j omega)`` for ``omega > 0`` (solid) and its mirror (dashed) in the complex plane,
    clipped to ``|L| <= radius`` (points beyond are drawn on the circle), ``-1`` marked."""
    fig, (ax,) = _figure(height=5.5, width=6.0)
    L = analysis.margins.response.response
    scale = np.where(np.abs(L) > radius, radius / np.maximum(np.abs(L), 1e-300), 1.0)
    clipped = L * scale
    ax.plot(clipped.real, clipped.imag, color="C0", lw=1.0)
    ax.plot(clipped.real, -clipped.imag, color="C0", lw=0.8, ls="--")
    ax.plot([-1.0], [0.0], "r+", ms=12, mew=2)
    theta = np.linspace(0, 2 * np.pi, 200)
    ax.plot(np.cos(theta), np.sin(theta), color="0.6", lw=0.5)
    ny = analysis.nyquist
    ax.set_title(
        f"{_title(analysis, 'Nyquist')}\nN = {ny.encirclements} clockwise, "
        f"P = {ny.open_loop_unstable_poles}, Z = N + P = {ny.closed_loop_unstable_poles}",
        fontsize=9,
    )
    ax.set_xlabel("Re L")
    ax.set_ylabel("Im L")
    ax.set_aspect("equal")
    ax.grid(True, lw=0.3)
    return fig


def nearest_margins(
    study: MarginStudy, kind: str, low_frequency_hz: float = 0.06
) -> tuple[np.ndarray, np.ndarray]:
    """Per dynamic pressure, the signed gain margin (dB) and phase margin (deg) of ``kind``
    (``"rigid"`` or ``"aeroelastic"`` crossings) nearest zero; NaN where there is none.

    The sign is kept: a downward gain margin (the gain may only fall) and a phase margin
    of lead are negative, so the figure shows them below zero, not folded up as ``|GM|``.
    """
    from servoelastic.margins.clearance import requirement_classes

    def nearest(values: list[float]) -> float:
        return min(values, key=abs) if values else np.nan

    gm = [
        nearest(
            [
                g.db
                for g in a.margins.gain_margins
                if kind in requirement_classes(g, low_frequency_hz)
            ]
        )
        for a in study.analyses
    ]
    pm = [
        nearest(
            [
                p.deg
                for p in a.margins.phase_margins
                if kind in requirement_classes(p, low_frequency_hz)
            ]
        )
        for a in study.analyses
    ]
    return np.array(gm, dtype=float), np.array(pm, dtype=float)


def unstable_spans(q: np.ndarray, stable: np.ndarray) -> list[tuple[float, float]]:
    """The shaded ``(left, right)`` intervals of the closed-loop unstable points: each point
    reaches halfway to its neighbours (to the end of the grid at either end), and a run of
    consecutive unstable points is one interval (one patch, not one per point)."""
    spans: list[tuple[float, float]] = []
    last = q.size - 1
    for i in (int(j) for j in np.flatnonzero(~np.asarray(stable, dtype=bool))):
        left = 0.5 * (q[max(i - 1, 0)] + q[i])
        right = 0.5 * (q[i] + q[min(i + 1, last)])
        if spans and i > 0 and not stable[i - 1]:
            spans[-1] = (spans[-1][0], float(right))
        else:
            spans.append((float(left), float(right)))
    return spans


def margin_study_figure(study: MarginStudy, requirements: Requirements | None = None) -> Figure:
    """Signed gain margin (dB) and phase margin (deg) nearest zero versus dynamic pressure
    (kPa), rigid and structural crossings apart (:func:`nearest_margins`); closed-loop
    unstable points shaded, and the operating and limit dynamic pressures and the required
    margins (+ and -, the requirement bounds ``|GM|`` and ``|PM|``) drawn when given."""
    fig, (gm_ax, pm_ax) = _figure(rows=2, height=3.0)
    pm_ax.sharex(gm_ax)
    q = np.asarray(study.dynamic_pressures) * KPA
    low = 0.06 if requirements is None else requirements.low_frequency_hz
    for kind, style in (("rigid", "o-"), ("aeroelastic", "s--")):
        gm, pm = nearest_margins(study, kind, low)
        gm_ax.plot(q, gm, style, ms=3, label=f"{kind} crossings")
        pm_ax.plot(q, pm, style, ms=3, label=f"{kind} crossings")
        if kind == "aeroelastic":
            peaks = [
                min((-m.peak_db for m in a.margins.modes if m.kind == "gain"), default=np.nan)
                for a in study.analyses
            ]
            gm_ax.plot(q, peaks, "^:", ms=3, color="C2", label="gain-stabilised mode peak")
    for ax, name in ((gm_ax, "phase"), (pm_ax, "gain")):
        if not any(np.isfinite(line.get_ydata()).any() for line in ax.get_lines()):
            ax.text(
                0.5,
                0.5,
                f"no {name} crossover in the range",
                transform=ax.transAxes,
                ha="center",
                va="center",
                color="0.4",
            )
    spans = unstable_spans(q, study.closed_loop_stable())
    for ax in (gm_ax, pm_ax):
        ax.axhline(0.0, color="0.2", lw=0.8)
        for left, right in spans:
            ax.axvspan(left, right, color="C3", alpha=0.15, lw=0)
        if requirements is not None:
            ax.axvline(requirements.operating_dynamic_pressure * KPA, color="0.3", lw=0.8)
            ax.axvline(requirements.limit_dynamic_pressure * KPA, color="0.3", lw=0.8, ls="--")
        ax.grid(True, lw=0.3)
    if requirements is not None:
        rigid, aeroelastic = requirements.operating_rigid, requirements.operating_aeroelastic
        for ax, attr in ((gm_ax, "gain_margin_db"), (pm_ax, "phase_margin_deg")):
            for color, name, need in (
                ("C0", "rigid", getattr(rigid, attr)),
                ("C1", "aeroelastic", getattr(aeroelastic, attr)),
            ):
                ax.axhline(need, color=color, lw=0.8, ls=":", label=f"required, {name} (+/-)")
                ax.axhline(-need, color=color, lw=0.8, ls=":")
    for ax in (gm_ax, pm_ax):
        ax.legend(fontsize=7)
    gm_ax.set_ylabel("gain margin nearest 0 (dB)")
    pm_ax.set_ylabel("phase margin nearest 0 (deg)")
    pm_ax.set_xlabel("dynamic pressure (kPa)")
    gm_ax.set_title(
        f"{study.channel} loop margins, signed (shaded: closed loop unstable; vertical "
        "lines: operating and limit qbar)",
        fontsize=9,
    )
    return fig


__all__ = [
    "bode_figure",
    "margin_study_figure",
    "nearest_margins",
    "nichols_figure",
    "nyquist_figure",
    "unstable_spans",
]

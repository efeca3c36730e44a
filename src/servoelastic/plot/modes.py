"""Mode-shape figure: bending shapes and torsion twists versus station, titled in Hz.

Built without ``pyplot`` (no GUI backend, no global figure state); the caller saves it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from servoelastic.structure.modes import ModalResult

#: Points per curve; the shapes are smooth cubics between nodes.
SAMPLES = 400


def mode_shapes_figure(result: ModalResult, title: str = "") -> Figure:
    """Bending mode shapes (top) and torsion twist shapes (bottom, if any) versus station.

    Parameters
    ----------
    result : ModalResult
    title : str
        Figure title (e.g. the case name).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    rows = 2 if result.n_torsion else 1
    # fixed margins (inches), not the constrained layout engine: it costs a second draw
    # and a layout pass per saved figure (docs/performance.md)
    total, top, bottom, gap = 3.6 * rows, 0.3 + (0.35 if title else 0.0), 0.55, 0.55
    fig = Figure(figsize=(7.5, total))
    fig.subplots_adjust(
        left=0.85 / 7.5,
        right=1.0 - 0.12 / 7.5,
        top=1.0 - top / total,
        bottom=bottom / total,
        hspace=gap / ((total - top - bottom - (rows - 1) * gap) / rows),
    )
    s = np.linspace(result.first_station, result.last_station, SAMPLES)
    ax = fig.add_subplot(rows, 1, 1)
    if result.n_bending:
        shapes = result.bending_shape(s)
        for i, f in enumerate(result.bending_frequency):
            ax.plot(s, shapes[i], label=f"bending {i + 1}: {f / (2 * np.pi):.4g} Hz")
        ax.legend(fontsize="small", loc="best")
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.axvline(result.cg_station, color="0.4", lw=0.8, ls="--")
    ax.set_ylabel("bending shape phi (positive down)")
    ax.set_title("free-free bending modes (max |phi| = 1; dashed: CG)")
    if rows == 2:
        ax2 = fig.add_subplot(rows, 1, 2, sharex=ax)
        twists = result.torsion_twist(s)
        for i, f in enumerate(result.torsion_frequency):
            ax2.plot(s, twists[i], label=f"torsion {i + 1}: {f / (2 * np.pi):.4g} Hz")
        ax2.axhline(0.0, color="0.6", lw=0.6)
        ax2.legend(fontsize="small", loc="best")
        ax2.set_ylabel("twist shape theta")
        ax2.set_title("free-free torsion modes (max |theta| = 1)")
        ax2.set_xlabel("station (m aft of nose tip)")
    else:
        ax.set_xlabel("station (m aft of nose tip)")
    if title:
        fig.suptitle(title)
    return fig

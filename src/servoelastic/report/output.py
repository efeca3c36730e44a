"""Everything ``servoelastic run`` writes, into one directory, atomically.

Order inside the staging directory: root tables, plots, then ``results.json`` (which lists
the files) and the reports made from it. Nothing reaches the target unless all succeed
(:mod:`servoelastic.report.writer`).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from servoelastic.pipeline import RunResult
from servoelastic.report.results import CaseSource, results_dict
from servoelastic.report.writer import write_atomically

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: Dots per inch of the PNG figures.
DPI = 120


def write_run(result: RunResult, target: Path, source: CaseSource) -> dict[str, Any]:
    """Write a run's output directory and return the ``results.json`` dict.

    Parameters
    ----------
    result : RunResult
        The pipeline's result.
    target : Path
        Output directory; created, or replaced when it is a previous output directory.
    source : CaseSource
        Case file and overrides, recorded in ``results.json``.

    Raises
    ------
    CaseError
        If ``target`` exists and is not replaceable (see ``writer.check_target``).
    """
    written: dict[str, Any] = {}

    def fill(directory: Path) -> None:
        written.update(write_files(result, directory, source))

    write_atomically(target, fill)
    return written


def write_files(result: RunResult, directory: Path, source: CaseSource) -> dict[str, Any]:
    """Write every output file into an existing ``directory`` (not atomic by itself)."""
    from servoelastic.cli.common import to_json
    from servoelastic.report.content import report_blocks
    from servoelastic.report.csv import write_roots_csv, write_roots_npz
    from servoelastic.report.html import render_html
    from servoelastic.report.markdown import render_markdown

    files = ["roots.csv"]
    write_roots_csv(directory / "roots.csv", result)
    if result.vehicle.analysis.save_roots == "all" and write_roots_npz(
        directory / "roots_all.npz", result
    ):
        files.append("roots_all.npz")
    if result.envelope is not None:
        from servoelastic.report.envelope_csv import write_envelope_csv

        write_envelope_csv(directory / "envelope.csv", result.envelope)
        files.append("envelope.csv")
    plots = write_plots(result, directory)
    files += plots
    files += write_trajectory_files(result, directory)
    plots = [f for f in files if f.endswith(".png")]
    files += ["results.json", "report.md", "report.html"]
    results = results_dict(result, source, files)
    # through JSON text and back: the report reads exactly what results.json holds
    text = to_json(results)
    (directory / "results.json").write_text(text + "\n", encoding="utf-8")
    data: dict[str, Any] = json.loads(text)
    blocks = report_blocks(data, plots)
    (directory / "report.md").write_text(render_markdown(blocks), encoding="utf-8")
    title = f"servoelastic report: {result.vehicle.name}"
    figures = {name: (directory / name).read_bytes() for name in plots}  # embedded
    (directory / "report.html").write_text(render_html(blocks, title, figures), encoding="utf-8")
    return data


def write_plots(result: RunResult, directory: Path) -> list[str]:
    """Save the PNG figures of a run; returns their file names."""
    from servoelastic.plot import stability as plots
    from servoelastic.plot.margins import margin_study_figure
    from servoelastic.plot.modes import mode_shapes_figure

    names: list[str] = []

    def save(figure: Figure, file: str) -> None:
        figure.savefig(directory / file, dpi=DPI)
        names.append(file)

    for name, run in result.channels.items():
        st = run.stability
        save(
            plots.frequency_damping_figure(st.sweep, st.instabilities),
            f"frequency_damping_{name}.png",
        )
        save(plots.root_locus_figure(st.sweep), f"root_locus_{name}.png")
        if st.gain_study is not None:
            nominal = None if run.model.loop is None else run.model.loop.gain
            save(
                plots.gain_study_figure(st.gain_study, nominal_gain=nominal),
                f"gain_study_{name}.png",
            )
        if st.mode_convergence is not None and st.mode_convergence.rows:
            save(plots.mode_convergence_figure(st.mode_convergence), f"mode_convergence_{name}.png")
        if run.margins is not None:
            figure = margin_study_figure(run.margins, result.vehicle.requirements)
            save(figure, f"margins_{name}.png")
    save(mode_shapes_figure(result.modes, title=result.vehicle.name), "mode_shapes.png")
    if result.envelope is not None:
        from servoelastic.plot.envelope import envelope_figure

        save(envelope_figure(result.envelope, result.vehicle.requirements), "envelope.png")
    return names


def write_trajectory_files(result: RunResult, directory: Path) -> list[str]:
    """``trajectory.csv`` and the trajectory plots (nothing without a trajectory)."""
    if result.trajectory is None:
        return []
    from servoelastic.plot.trajectory import critical_pressure_figure, damping_history_figure
    from servoelastic.report.trajectory import (
        DAMPING_PLOT,
        PRESSURE_PLOT,
        write_trajectory_csv,
    )

    data = result.trajectory.to_dict()
    write_trajectory_csv(directory / "trajectory.csv", data)
    critical_pressure_figure(data).savefig(directory / PRESSURE_PLOT, dpi=DPI)
    damping_history_figure(data).savefig(directory / DAMPING_PLOT, dpi=DPI)
    if data.get("spin") is None:
        return ["trajectory.csv", PRESSURE_PLOT, DAMPING_PLOT]
    from servoelastic.plot.trajectory import roll_resonance_figure
    from servoelastic.report.trajectory import RESONANCE_PLOT

    roll_resonance_figure(data).savefig(directory / RESONANCE_PLOT, dpi=DPI)
    return ["trajectory.csv", PRESSURE_PLOT, DAMPING_PLOT, RESONANCE_PLOT]


__all__ = ["DPI", "write_files", "write_plots", "write_run", "write_trajectory_files"]

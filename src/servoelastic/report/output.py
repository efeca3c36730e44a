"""Everything ``servoelastic run`` writes, into one directory, atomically.

Order inside the staging directory: root tables, plots, then ``results.json`` (which lists
the files) and the reports made from it. Nothing reaches the target unless all succeed
(:mod:`servoelastic.report.writer`).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from servoelastic.job.pipeline import RunResult
from servoelastic.plot.render import DPI
from servoelastic.report.results import CaseSource, results_dict
from servoelastic.report.writer import write_atomically

if TYPE_CHECKING:
    from servoelastic.flight.envelope import Envelope
    from servoelastic.plot.render import FigureJob, FigurePool


def write_run(
    result: RunResult,
    target: Path,
    source: CaseSource,
    plots: bool = True,
    plot_pool: FigurePool | None = None,
) -> dict[str, Any]:
    """Write a run's output directory and return the ``results.json`` dict.

    Parameters
    ----------
    result : RunResult
        The pipeline's result.
    target : Path
        Output directory; created, or replaced when it is a previous output directory.
    source : CaseSource
        Case file and overrides, recorded in ``results.json``.
    plots : bool
        ``False``: no PNG figures (``servoelastic run --no-plots``); the report says so.
    plot_pool : FigurePool, optional
        Figure worker processes started earlier (``servoelastic run --plot-workers`` starts
        them before the analysis); without, the figures are drawn as
        :data:`servoelastic.plot.render.WORKERS` says, in this process.

    Raises
    ------
    CaseError
        If ``target`` exists and is not replaceable (see ``writer.check_target``).
    """
    written: dict[str, Any] = {}

    def fill(directory: Path) -> None:
        written.update(write_files(result, directory, source, plots, plot_pool))

    write_atomically(target, fill)
    return written


def write_files(
    result: RunResult,
    directory: Path,
    source: CaseSource,
    plots: bool = True,
    plot_pool: FigurePool | None = None,
) -> dict[str, Any]:
    """Write every output file into an existing ``directory`` (not atomic by itself);
    ``plots=False`` writes no PNG figures; ``plot_pool`` as in :func:`write_run`."""
    from servoelastic.report.content import report_blocks
    from servoelastic.report.csv import write_roots_csv, write_roots_npz
    from servoelastic.report.html import render_html
    from servoelastic.report.json_text import to_json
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
    files += write_trajectory_files(result, directory)
    if result.response is not None:
        from servoelastic.report.response_json import write_response_csvs

        files += [p.name for p in write_response_csvs(directory, result.response)]
    if result.turbulence is not None:
        from servoelastic.report.turbulence_json import TURBULENCE_CSV, write_turbulence_csv

        write_turbulence_csv(directory / TURBULENCE_CSV, result.turbulence)
        files.append(TURBULENCE_CSV)
    if result.wind is not None:
        from servoelastic.report.wind_json import WIND_CSV, write_wind_csv

        write_wind_csv(directory / WIND_CSV, result.wind)
        files.append(WIND_CSV)
    figures = write_plots(result, directory, plot_pool) if plots else []
    files += figures
    files += ["results.json", "report.md", "report.html"]
    results = results_dict(result, source, files)
    # through JSON text and back: the report reads exactly what results.json holds
    text = to_json(results)
    (directory / "results.json").write_text(text + "\n", encoding="utf-8")
    data: dict[str, Any] = json.loads(text)
    blocks = report_blocks(data, figures, figures_written=plots)
    (directory / "report.md").write_text(render_markdown(blocks), encoding="utf-8")
    title = f"servoelastic report: {result.vehicle.name}"
    embedded = {name: (directory / name).read_bytes() for name in figures}
    (directory / "report.html").write_text(render_html(blocks, title, embedded), encoding="utf-8")
    return data


def write_plots(result: RunResult, directory: Path, pool: FigurePool | None = None) -> list[str]:
    """Save the PNG figures of a run (:func:`figure_jobs`) and return their file names:
    drawn on ``pool`` when given, else as :data:`~servoelastic.plot.render.WORKERS` says (in
    this process; :func:`servoelastic.plot.render.render_all`)."""
    from servoelastic.plot.render import render_all

    return render_all(figure_jobs(result), directory, pool=pool)


def figure_jobs(result: RunResult) -> list[FigureJob]:
    """The figures of a run, one job each; none for a mirrored channel (its report section
    points at its source's figures, which would be the same), nor its rows of the envelope
    figure."""
    from servoelastic.plot.render import FigureJob

    stability = "servoelastic.plot.stability:"
    studies = "servoelastic.plot.studies:"
    jobs: list[FigureJob] = []
    for name, run in result.channels.items():
        if run.mirrored_from is not None:
            continue
        st = run.stability
        jobs.append(
            FigureJob(
                f"frequency_damping_{name}.png",
                stability + "frequency_damping_figure",
                (st.sweep, st.instabilities),
            )
        )
        jobs.append(
            FigureJob(f"root_locus_{name}.png", stability + "root_locus_figure", (st.sweep,))
        )
        if st.gain_study is not None:
            nominal = None if run.model.loop is None else run.model.loop.gain
            jobs.append(
                FigureJob(
                    f"gain_study_{name}.png",
                    studies + "gain_study_figure",
                    (st.gain_study,),
                    {"nominal_gain": nominal},
                )
            )
        if st.mode_convergence is not None and st.mode_convergence.rows:
            jobs.append(
                FigureJob(
                    f"mode_convergence_{name}.png",
                    studies + "mode_convergence_figure",
                    (st.mode_convergence,),
                )
            )
        if run.margins is not None:
            jobs.append(
                FigureJob(
                    f"margins_{name}.png",
                    "servoelastic.plot.margins:margin_study_figure",
                    (run.margins, result.vehicle.requirements),
                )
            )
    jobs.append(
        FigureJob(
            "mode_shapes.png",
            "servoelastic.plot.modes:mode_shapes_figure",
            (result.modes,),
            {"title": result.vehicle.name},
        )
    )
    jobs += fin_figure_jobs(result)
    if result.response is not None:
        from servoelastic.plot.response import ENVELOPE_PLOT, HISTORY_PLOT

        plots, name = "servoelastic.plot.response:", result.vehicle.name
        jobs.append(
            FigureJob(
                HISTORY_PLOT, plots + "time_history_figure", (result.response, f"{name}: pitch")
            )
        )
        jobs.append(
            FigureJob(
                ENVELOPE_PLOT,
                plots + "moment_envelope_figure",
                (result.response, f"{name}: bending moment envelope"),
            )
        )
    if result.turbulence is not None:
        from servoelastic.plot.response import PSD_PLOT

        title = f"{result.vehicle.name}: turbulence"
        jobs.append(
            FigureJob(PSD_PLOT, "servoelastic.plot.response:psd_figure", (result.turbulence, title))
        )
    if result.wind is not None:
        from servoelastic.plot.wind import WIND_PLOT

        title = f"{result.vehicle.name}: wind (q-alpha) loads"
        jobs.append(
            FigureJob(WIND_PLOT, "servoelastic.plot.wind:wind_figure", (result.wind, title))
        )
    if result.envelope is not None:
        jobs.append(
            FigureJob(
                "envelope.png",
                "servoelastic.plot.envelope:envelope_figure",
                (_unmirrored(result), result.vehicle.requirements),
            )
        )
    if result.trajectory is not None:
        from servoelastic.report.trajectory import DAMPING_PLOT, PRESSURE_PLOT

        data = result.trajectory.to_dict()  # plain data
        trajectory = "servoelastic.plot.trajectory:"
        jobs.append(FigureJob(PRESSURE_PLOT, trajectory + "critical_pressure_figure", (data,)))
        jobs.append(FigureJob(DAMPING_PLOT, trajectory + "damping_history_figure", (data,)))
        if data.get("spin") is not None:  # a spinning flight: roll rate against pitch frequency
            from servoelastic.report.trajectory import RESONANCE_PLOT

            jobs.append(FigureJob(RESONANCE_PLOT, trajectory + "roll_resonance_figure", (data,)))
    return jobs


def fin_figure_jobs(result: RunResult) -> list[FigureJob]:
    """Each analysed fin set's roots versus dynamic pressure, and with a trajectory the fin
    margin in time beside TN 4197 (none when every fin is rigid)."""
    from servoelastic.plot.render import FigureJob
    from servoelastic.report.fins_content import FIN_ROOTS_PLOT, TRAJECTORY_FINS_PLOT

    plots = "servoelastic.plot.fin_flutter:"
    jobs = [
        FigureJob(
            FIN_ROOTS_PLOT.format(name=a.fin_set.name), plots + "fin_roots_figure", (a.flutter,)
        )
        for a in result.fins
        if a.flutter.sweep is not None
    ]
    if result.trajectory is not None and result.trajectory.fins:
        requirements = result.vehicle.requirements
        factor = (
            None
            if requirements is None
            else requirements.stability_factor_on_limit_dynamic_pressure
        )
        data = result.trajectory.to_dict()
        jobs.append(
            FigureJob(TRAJECTORY_FINS_PLOT, plots + "trajectory_fins_figure", (data, factor))
        )
    return jobs


def _unmirrored(result: RunResult) -> Envelope:
    """The envelope without the rows of a mirrored channel whose crossings are its
    source's at every Mach (the same objects: :func:`servoelastic.flight.envelope` reuses them)."""
    from dataclasses import replace
    from types import MappingProxyType

    envelope = result.envelope
    assert envelope is not None
    sources = {n: run.mirrored_from for n, run in result.channels.items() if run.mirrored_from}
    copies = {
        name
        for name, source in sources.items()
        if all(
            name in p.channels and p.channels.get(source) is p.channels[name]
            for p in envelope.points
        )
    }
    if not copies:
        return envelope
    points = tuple(
        replace(
            p, channels=MappingProxyType({k: v for k, v in p.channels.items() if k not in copies})
        )
        for p in envelope.points
    )
    return replace(envelope, points=points)


def write_trajectory_files(result: RunResult, directory: Path) -> list[str]:
    """``trajectory.csv`` (nothing without a trajectory; its plots are in :func:`figure_jobs`)."""
    if result.trajectory is None:
        return []
    from servoelastic.report.trajectory import write_trajectory_csv

    write_trajectory_csv(directory / "trajectory.csv", result.trajectory.to_dict())
    return ["trajectory.csv"]


__all__ = [
    "DPI",
    "figure_jobs",
    "fin_figure_jobs",
    "write_files",
    "write_plots",
    "write_run",
    "write_trajectory_files",
]

"""Run the whole analysis of a case and write results, plots and a report.

Without CASE the bundled example runs. Output goes to DIR (default
./servoelastic-out/<case name>): results.json, roots.csv, PNG plots, report.md and
report.html, written atomically (a failed run leaves no partial results).
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

import typer
from rich.markup import escape

from servoelastic.cli.common import (
    SET_HELP,
    case_argument,
    console,
    err_console,
    holding,
    load_vehicle,
    output_errors,
    overrides_option,
    user_errors,
)
from servoelastic.job.pipeline import Progress

if TYPE_CHECKING:
    from servoelastic.plot.render import FigurePool


def command(
    case: Path | None = case_argument(),
    out: Path | None = typer.Option(
        None,
        "--out",
        help="Output directory (default ./servoelastic-out/<case name>).",
        show_default=False,
        metavar="DIR",
    ),
    overrides: list[str] = overrides_option(SET_HELP, show_default=False, metavar="KEY=VALUE"),
    quiet: bool = typer.Option(
        False,
        "--quiet",
        help="No progress bar and no summary table: only the verdict line.",
    ),
    strict: bool = typer.Option(
        False,
        "--strict",
        help="Exit with status 1 when the verdict is FAIL (for CI); the outputs are "
        "written all the same.",
    ),
    no_plots: bool = typer.Option(
        False,
        "--no-plots",
        help="Write no PNG figures (batch work); the report says so and keeps every table.",
    ),
    plot_workers: str = typer.Option(
        "1",
        "--plot-workers",
        help="Processes that draw the figures: 1 in this process (the least CPU); 2 or "
        "more draw them in parallel, a shorter wall time on a multi-core machine for some "
        "more CPU (each worker starts its own matplotlib).",
        metavar="N",
    ),
    example: str | None = typer.Option(
        None,
        "--example",
        help="Run a bundled case instead of CASE: example, boost (with a trajectory).",
        show_default=False,
        metavar="NAME",
    ),
) -> None:
    """Run the whole analysis of a case and write results, plots and a report.

    Without CASE the bundled example runs. Output goes to DIR (default
    ./servoelastic-out/<case name>): results.json, roots.csv, PNG plots (not with
    --no-plots), report.md and report.html, written atomically (a failed run leaves no
    partial results).
    """
    from servoelastic.job.pipeline import check_runnable, run_pipeline
    from servoelastic.report.output import write_run
    from servoelastic.report.results import CaseSource
    from servoelastic.report.writer import check_target

    case = _bundled(case, example)
    workers = _plot_workers(plot_workers)
    vehicle = load_vehicle(case, overrides)
    target = out if out is not None else Path("servoelastic-out") / safe_name(vehicle.name)
    with user_errors():
        check_runnable(vehicle)
        check_target(target, "--out")
    with holding(target, "--out"), user_errors(), _figure_pool(1 if no_plots else workers) as pool:
        with _progress(quiet) as progress:
            result = run_pipeline(vehicle, progress)
        for message in result.warnings:  # recorded by the pipeline, shown once each
            err_console.print(f"[bold yellow]warning:[/] {escape(message)}", soft_wrap=True)
        if not no_plots:  # only drawn here: no docstring tables (plot/mpl_import.py)
            from servoelastic.plot.mpl_import import import_for_drawing

            import_for_drawing()
        with (
            err_console.status(
                "writing results and report" if no_plots else "writing results, plots and report",
                spinner="dots",
                refresh_per_second=REFRESH_PER_SECOND,
            )
            if not quiet
            else _nothing(),
            output_errors(target, "--out"),
        ):
            results = write_run(
                result,
                target,
                CaseSource(None if case is None else str(case), tuple(overrides)),
                plots=not no_plots,
                plot_pool=pool,
            )
    if not quiet:
        print_summary(results)
        _print_trajectory(results)
        console.print(f"results in {target}/ (report.md, report.html, results.json)")
    _print_verdict(results, strict)


@contextmanager
def _figure_pool(workers: int) -> Iterator[FigurePool | None]:
    """Figure workers started now, so that their start-up overlaps the analysis (``None``
    for one worker or one usable CPU: the figures are drawn in-process)."""
    from servoelastic.plot.render import FigurePool, usable_cpus

    count = min(workers, usable_cpus())
    if count <= 1:
        yield None
        return
    with FigurePool(count) as pool:
        yield pool


#: The most figure worker processes ``--plot-workers`` accepts.
MAX_PLOT_WORKERS = 64


def _plot_workers(text: str) -> int:
    """``--plot-workers`` as a whole number from 1 to :data:`MAX_PLOT_WORKERS`."""
    from servoelastic.cli.common import fail

    try:
        value = int(text.strip())
    except ValueError:
        value = 0
    if not 1 <= value <= MAX_PLOT_WORKERS:
        fail(
            f"--plot-workers = {text!r}: give a whole number of processes from 1 (the "
            f"default, in this process) to {MAX_PLOT_WORKERS}"
        )
    return value


def _bundled(case: Path | None, example: str | None) -> Path | None:
    """The bundled case ``example`` names (``--example boost``), or ``case``."""
    if example is None:
        return case
    from servoelastic.case.load import bundled_case_path
    from servoelastic.cli.common import fail

    if case is not None:
        fail(f"--example = {example!r}: give either CASE.toml or --example, not both")
    path = bundled_case_path(f"{example}.toml")
    if not re.fullmatch(r"[a-z0-9_]+", example) or not path.is_file():
        fail(f"--example = {example!r}: no such bundled case (bundled: example, boost)")
    return path


#: Longest default folder name: far below the usual 255-byte limit, with room for the
#: staging copy's ``.<name>.partial-XXXXXXXX``.
SAFE_NAME_LENGTH = 100


def safe_name(name: str) -> str:
    """A case name usable as one directory name (other characters become ``_``, cut to
    :data:`SAFE_NAME_LENGTH` characters)."""
    cleaned = re.sub(r"[^A-Za-z0-9._-]+", "_", name).strip("._")
    return cleaned[:SAFE_NAME_LENGTH].rstrip("._") or "case"


@contextmanager
def _nothing() -> Iterator[None]:
    yield


#: Redraws per second of the progress bar and the spinner: rich's default (10 and 12.5)
#: redraws from a thread in the main process, and every redraw is CPU the analysis
#: competes with; 4 still moves visibly.
REFRESH_PER_SECOND = 4.0


@contextmanager
def _progress(quiet: bool) -> Iterator[Progress | None]:
    if quiet:
        yield None
        return
    from rich.progress import BarColumn, MofNCompleteColumn, TextColumn, TimeElapsedColumn
    from rich.progress import Progress as Bar

    tasks: dict[str, Any] = {}
    with Bar(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=err_console,
        transient=True,
        refresh_per_second=REFRESH_PER_SECOND,
    ) as bar:

        def report(task: str, done: int, total: int) -> None:
            if task not in tasks:
                tasks[task] = bar.add_task(task, total=total)
            bar.update(tasks[task], completed=done, total=total)

        yield report


def print_summary(results: dict[str, Any]) -> None:
    """The terminal summary: every instability per channel, then per channel the
    free-flight and restrained divergence and the gain study's lowest flutter onset."""
    from rich.table import Table

    from servoelastic.report.content import kpa, num

    crossings = Table(title=f"{results['case']['name']}: instabilities", title_justify="left")
    for header in ("channel", "kind", "crossing", "qbar (kPa)", "frequency (Hz)", "branch"):
        crossings.add_column(header, justify="right" if "(" in header else "left")
    limits = Table(title="critical dynamic pressures", title_justify="left")
    for header in (
        "channel",
        "loop gain",
        "restrained divergence (kPa)",
        "gain study: lowest flutter (kPa)",
        "at gain",
        "frequency (Hz)",
    ):
        limits.add_column(header, justify="left" if header == "channel" else "right")
    for name, channel in results["channels"].items():
        label = (
            name if not channel.get("mirrored_from") else f"{name} (= {channel['mirrored_from']})"
        )
        items = channel["instabilities"]
        if not items:
            crossings.add_row(label, "none in range", "", "", "", "", end_section=True)
        for k, item in enumerate(items):
            crossings.add_row(
                label if k == 0 else "",
                item["kind"],
                "onset" if item["onset"] else "recovery",
                kpa(item["dynamic_pressure"]),
                num(item["frequency_hz"]),
                item["branch"],
                end_section=k == len(items) - 1,
            )
        study = channel.get("gain_study")
        flutter = [p for p in study or () if p["flutter_dynamic_pressure"] is not None]
        lowest = min(flutter, key=lambda p: p["flutter_dynamic_pressure"], default=None)
        limits.add_row(
            label,
            "no loop" if not channel["has_loop"] else num(channel["gain"]),
            kpa(channel["restrained_divergence_dynamic_pressure"]),
            "not run" if study is None else kpa(lowest and lowest["flutter_dynamic_pressure"]),
            "" if lowest is None else num(lowest["gain"]),
            "" if lowest is None else num(lowest["flutter_frequency_hz"]),
        )
    console.print(crossings)
    console.print(limits)
    for note in results.get("notes", ()):
        console.print(f"note: {note}")


#: Exit status of ``run --strict`` when the verdict is FAIL (docs/results.md, "Exit status").
EXIT_VERDICT_FAIL = 1


def _print_verdict(results: dict[str, Any], strict: bool) -> None:
    """The last line ``run`` prints: the verdict (:func:`servoelastic.report.verdict.
    verdict_line`); with ``strict``, a FAIL exits with :data:`EXIT_VERDICT_FAIL` (the
    outputs are already written)."""
    from servoelastic.report.verdict import verdict_line

    console.print(verdict_line(results), markup=False, soft_wrap=True)
    if strict and results["verdict"]["pass"] is False:
        raise SystemExit(EXIT_VERDICT_FAIL)


def _print_trajectory(results: dict[str, Any]) -> None:
    from servoelastic.report.trajectory import trajectory_verdict

    sentence = trajectory_verdict(results)
    if sentence is not None:
        console.print(sentence)

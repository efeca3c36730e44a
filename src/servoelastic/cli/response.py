"""Time responses of the closed pitch loop to the case's [[response.gust]] and
[[response.command]] (together, each from its start), exactly integrated, with the shear and
bending moment along the body over time by force summation: peaks with their times, the
bending-moment envelope and the margins against [structure] bending_capacity. --json prints
the document on stdout; --out DIR writes the CSV time histories; --plot DIR the figures.
Without CASE the bundled example is used."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import typer

from servoelastic.cli.common import (
    PRESSURE_HELP,
    aero_warnings,
    case_argument,
    check_output,
    console,
    dynamic_pressure_option,
    fail,
    load_vehicle,
    output_errors,
    overrides_option,
    print_json,
    print_warnings,
    user_errors,
)
from servoelastic.report.response_content import PEAK_ROWS  # the report's rows, also shown here

if TYPE_CHECKING:
    from servoelastic.analysis.response import ResponseAnalysis, TurbulenceAnalysis
    from servoelastic.response.wind import WindLoads


def command(
    case: Path | None = case_argument(),
    dynamic_pressure: str | None = typer.Option(
        None,
        "--dynamic-pressure",
        "-q",
        help=PRESSURE_HELP + " Default: [response] dynamic_pressure, else the operating one.",
        metavar="QBAR",
    ),
    json_output: bool = typer.Option(False, "--json", help="Print JSON on stdout only."),
    plot: Path | None = typer.Option(
        None,
        "--plot",
        help="Write the time histories and the bending-moment envelope (PNG) into this "
        "directory (created if missing).",
        metavar="DIR",
    ),
    out: Path | None = typer.Option(
        None,
        "--out",
        help="Write the CSV time histories, loads and envelope into this directory (created "
        "if missing; other files in it stay).",
        metavar="DIR",
    ),
    overrides: list[str] = overrides_option(),
) -> None:
    """Time responses of the closed pitch loop (the yaw or roll loop for commands on
    those) to the case's [[response.gust]] and [[response.command]], with the shear and
    bending moment along the body over time: peaks, the bending-moment envelope and the
    margins against [structure] bending_capacity. Without CASE the bundled example is used."""
    qbar = None if dynamic_pressure is None else dynamic_pressure_option(dynamic_pressure)
    if qbar == 0.0:
        fail(f"--dynamic-pressure = {dynamic_pressure!r}: must be > 0 Pa for a gust response")
    for target, option in ((plot, "--plot"), (out, "--out")):
        if target is not None:
            check_output(target, option, "directory")
    vehicle = load_vehicle(case, overrides)
    from servoelastic.analysis.response import analyse_response, analyse_turbulence

    spec = vehicle.response
    timed = spec is not None and bool(spec.gusts or spec.commands)
    windy = spec is not None and spec.wind is not None
    if not timed and not windy and (spec is None or spec.turbulence is None):
        fail(
            "response: the case has no [[response.gust]], [[response.command]], "
            "[response.turbulence] or [response.wind] to respond to (docs/loads.md)"
        )
    with user_errors(), aero_warnings() as warned:
        analysis = analyse_response(vehicle, qbar) if timed else None
        turbulence = analyse_turbulence(vehicle, qbar)
        from servoelastic.job.pipeline import run_wind

        wind = run_wind(vehicle)
    if analysis is not None:
        print_warnings(analysis.warnings)
    from servoelastic.report.response_json import full_document

    document = full_document(analysis, turbulence, wind)
    if analysis is not None:
        document["outputs"]["warnings"] = list(dict.fromkeys([*warned, *analysis.warnings]))
    written: list[Path] = []
    if out is not None:
        written += _write(out, "--out", lambda d: _csvs(d, analysis, turbulence, wind))
    if plot is not None:
        written += _write(
            plot, "--plot", lambda d: _figures(d, analysis, turbulence, vehicle.name, wind)
        )
    if json_output:
        print_json(document)
        return
    if analysis is not None:
        print_response(vehicle.name, document)
    if turbulence is not None:
        print_turbulence(vehicle.name, document["turbulence"])
    if wind is not None:
        from servoelastic.cli.wind_output import print_wind

        print_wind(vehicle.name, document["wind"])
    for path in written:
        console.print(f"wrote {path}")


def _write(directory: Path, option: str, fill: Any) -> list[Path]:
    from servoelastic.report.writer import write_files_atomically

    with output_errors(directory, option):
        return write_files_atomically(directory, fill)


def _csvs(
    directory: Path,
    analysis: ResponseAnalysis | None,
    turbulence: TurbulenceAnalysis | None,
    wind: WindLoads | None,
) -> None:
    from servoelastic.report.response_json import write_response_csvs
    from servoelastic.report.turbulence_json import TURBULENCE_CSV, write_turbulence_csv

    if analysis is not None:
        write_response_csvs(directory, analysis)
    if turbulence is not None:
        write_turbulence_csv(directory / TURBULENCE_CSV, turbulence)
    if wind is not None:
        from servoelastic.report.wind_json import WIND_CSV, write_wind_csv

        write_wind_csv(directory / WIND_CSV, wind)


def _figures(
    directory: Path,
    analysis: ResponseAnalysis | None,
    turbulence: TurbulenceAnalysis | None,
    name: str,
    wind: WindLoads | None = None,
) -> None:
    from servoelastic.plot.response import (
        ENVELOPE_PLOT,
        HISTORY_PLOT,
        PSD_PLOT,
        moment_envelope_figure,
        psd_figure,
        time_history_figure,
    )

    if analysis is not None:
        q = analysis.events.dynamic_pressure / 1e3
        time_history_figure(
            analysis, f"{name}: {analysis.channel} response at {q:.6g} kPa"
        ).savefig(directory / HISTORY_PLOT, dpi=110)
        moment_envelope_figure(analysis, f"{name}: bending moment envelope at {q:.6g} kPa").savefig(
            directory / ENVELOPE_PLOT, dpi=110
        )
    if turbulence is not None:
        q = turbulence.dynamic_pressure / 1e3
        psd_figure(turbulence, f"{name}: turbulence at {q:.6g} kPa").savefig(
            directory / PSD_PLOT, dpi=110
        )
    if wind is not None:
        from servoelastic.plot.wind import WIND_PLOT, wind_figure

        wind_figure(wind, f"{name}: wind (q-alpha) loads").savefig(directory / WIND_PLOT, dpi=110)


def _peak_text(p: dict[str, Any], scale: float = 1.0) -> str:
    return f"{scale * p['value']:.5g}"


def print_response(name: str, doc: dict[str, Any]) -> None:
    """Human output: the condition and inputs, the peaks, then the envelope along the body."""
    from rich.table import Table

    inputs = doc["inputs"]
    auto = " (automatic)" if inputs["automatic_time_step"] else ""
    console.print(
        f"{name}: {inputs['channel']} response at qbar {inputs['dynamic_pressure'] / 1e3:.6g} kPa, "
        f"{inputs['speed']:.6g} m/s, {inputs['bending_modes']} bending modes, closed loop; "
        f"time step {inputs['time_step']:.4g} s{auto}, duration {inputs['duration']:.4g} s"
    )
    for g in inputs["gusts"]:
        shape = f"H {g['gradient_length']:g} m" if g["kind"] == "one-minus-cosine" else "step"
        front = "penetrating" if g["penetration"] else "uniform"
        console.print(
            f"  gust {g['kind']}: {g['velocity']:g} m/s, {shape}, at {g['start']:g} s, {front}"
        )
    for c in inputs["commands"]:
        width = f", width {c['width']:g} s" if c["kind"] == "doublet" else ""
        console.print(
            f"  command {c['kind']} on {c['channel']}: {c['amplitude']:g} rad/s at "
            f"{c['start']:g} s{width}"
        )
    peaks = Table(title="peaks (largest magnitude, signed)")
    for header in ("quantity", "peak", "unit", "time (s)", "station (m)"):
        peaks.add_column(header, justify="right")
    for key, label, unit, scale in PEAK_ROWS:
        p = doc["peaks"].get(key)
        if p is None:
            continue
        station = f"{p['station']:.4g}" if "station" in p else ""
        peaks.add_row(label, _peak_text(p, scale), unit, f"{p['time']:.4g}", station)
    console.print(peaks)
    loads = doc["loads"]
    env = loads["bending_moment_envelope"]
    table = Table(title="bending moment envelope over time (loads ahead of the cut)")
    headers = ["station (m)", "max M (N m)", "at (s)", "min M (N m)", "at (s)"]
    capacity = loads["bending_capacity"]
    if capacity is not None:
        headers += ["capacity (N m)", "margin of safety"]
    for header in headers:
        table.add_column(header, justify="right")
    from servoelastic.response.static import ZERO_LOAD

    scale = max(max(map(abs, env["maximum"])), max(map(abs, env["minimum"])))

    def shown(value: float) -> str:  # the rounding of a zero (a free end) as 0
        return "0" if abs(value) <= ZERO_LOAD * scale else f"{value:.5g}"

    for j, s in enumerate(loads["stations"]):
        row = [f"{s:.4g}", shown(env["maximum"][j]), f"{env['time_of_maximum'][j]:.4g}"]
        row += [shown(env["minimum"][j]), f"{env['time_of_minimum'][j]:.4g}"]
        if capacity is not None:
            margin = loads["margin_of_safety"][j]
            row += [f"{capacity[j]:.5g}", "-" if margin is None else f"{margin:.3g}"]
        table.add_row(*row)
    console.print(table)
    worst = loads["minimum_margin_of_safety"]
    if worst is not None:
        verdict = "fails" if worst["value"] < 0.0 else "holds"
        console.print(
            f"minimum margin of safety {worst['value']:.3g} at {worst['station']:.4g} m, "
            f"{worst['time']:.4g} s (capacity / max |M| - 1): the structure {verdict}"
        )


def print_turbulence(name: str, doc: dict[str, Any]) -> None:
    """Human output of the turbulence part: rms values, zero crossings, the moments' rms and
    exceedance rates along the body."""
    from rich.table import Table

    front = "penetrating the body" if doc["penetration"] else "uniform over the body"
    console.print(
        f"{name}: {doc['model']} turbulence, {doc['intensity']:g} m/s rms, L = "
        f"{doc['scale_length']:g} m, {front}, at qbar {doc['dynamic_pressure'] / 1e3:.6g} kPa "
        f"({doc['bending_modes']} bending modes, closed loop)"
    )
    table = Table(title="rms values and zero up-crossing rates (frequency domain)")
    for header in ("quantity", "rms", "unit", "zero crossings (1/s)"):
        table.add_column(header, justify="right")
    for key, label, unit, scale in PEAK_ROWS[2:]:
        out = doc["outputs"].get(key)
        if out is not None:
            table.add_row(
                label, f"{scale * out['rms']:.5g}", unit, f"{out['zero_crossing_rate']:.4g}"
            )
    console.print(table)
    loads = doc["loads"]
    table = Table(title="bending moment in turbulence along the body")
    headers = ["station (m)", "rms M (N m)", "rms V (N)", "zero crossings (1/s)"]
    if loads["bending_capacity"] is not None:
        headers += ["capacity (N m)", "exceedances of capacity (1/s)"]
    if loads["level_exceedance_rate"] is not None:
        headers += [f"exceedances of {loads['bending_moment_level']:g} N m (1/s)"]
    for header in headers:
        table.add_column(header, justify="right")
    for j, s in enumerate(loads["stations"]):
        row = [f"{s:.4g}", f"{loads['bending_moment_rms'][j]:.5g}"]
        row += [f"{loads['shear_force_rms'][j]:.5g}"]
        row += [f"{loads['bending_moment_zero_crossing_rate'][j]:.4g}"]
        if loads["bending_capacity"] is not None:
            row += [f"{loads['bending_capacity'][j]:.5g}"]
            row += [f"{loads['capacity_exceedance_rate'][j]:.3g}"]
        if loads["level_exceedance_rate"] is not None:
            row += [f"{loads['level_exceedance_rate'][j]:.3g}"]
        table.add_row(*row)
    console.print(table)


__all__ = ["command", "print_response", "print_turbulence"]

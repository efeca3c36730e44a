"""The report's content, once, as a list of blocks that Markdown and HTML both render.

:func:`report_blocks` reads only the ``results.json`` dict (and the names of the plots
written beside it), so the report says exactly what the results file says.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Heading:
    level: int
    text: str


@dataclass(frozen=True)
class Paragraph:
    text: str


@dataclass(frozen=True)
class Bullets:
    items: tuple[str, ...]


@dataclass(frozen=True)
class Table:
    headers: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]


@dataclass(frozen=True)
class Image:
    path: str  # relative to the report
    caption: str


Block = Heading | Paragraph | Bullets | Table | Image


def kpa(value: float | None) -> str:
    """A dynamic pressure in Pa shown in kPa (4 significant digits, whole kPa above
    10 MPa), or an en dash for none."""
    if value is None:
        return "–"
    return f"{value / 1e3:.0f}" if abs(value) >= 1e7 else f"{value / 1e3:.4g}"


def num(value: float | None, digits: int = 4) -> str:
    """A number with ``digits`` significant digits, or an en dash for none."""
    return "–" if value is None else f"{value:.{digits}g}"


def report_blocks(results: Mapping[str, Any], plots: Iterable[str] = ()) -> list[Block]:
    """The report of one run.

    Parameters
    ----------
    results : mapping
        The ``results.json`` dict (:func:`servoelastic.report.results.results_dict`).
    plots : iterable of str
        File names of the plots written beside the report; a figure is referenced only
        when its file exists.
    """
    from servoelastic.report.verdict import verdict_blocks  # it builds on this module's blocks

    available = set(plots)
    case = results["case"]
    blocks: list[Block] = [Heading(1, f"servoelastic report: {case['name']}")]
    if case.get("description"):
        blocks.append(Paragraph(str(case["description"])))
    source = "the bundled example" if case.get("file") is None else f"`{case['file']}`"
    blocks.append(Paragraph(f"Case: {source}; servoelastic {results['servoelastic_version']}."))
    if case.get("overrides"):
        blocks.append(Bullets(tuple(f"override `--set {text}`" for text in case["overrides"])))
    blocks += verdict_blocks(results)
    blocks += _case_summary(results)
    blocks += _summary(results)
    swept = results.get("gain_study_channel")
    for name, channel in results["channels"].items():
        blocks += _channel(name, channel, available, swept)
    from servoelastic.report.envelope_content import envelope_blocks

    blocks += envelope_blocks(results, available)
    blocks += trajectory_section(results, available)
    if "mode_shapes.png" in available:
        blocks += [
            Heading(2, "Mode shapes"),
            Image("mode_shapes.png", "Free-free elastic mode shapes (mean axes)."),
        ]
    if results.get("notes"):
        blocks += [Heading(2, "Notes"), Bullets(tuple(results["notes"]))]
    blocks += [
        Heading(2, "Files"),
        Paragraph("Written beside this report (units and columns: docs/results.md):"),
        Bullets(tuple(f"`{name}`" for name in results.get("files", ()))),
    ]
    return blocks


def trajectory_section(results: Mapping[str, Any], plots: Iterable[str] = ()) -> list[Block]:
    """The section on the analysis along the trajectory (empty without one); the content
    is in :mod:`servoelastic.report.trajectory` (also ``trajectory_verdict``, one sentence
    for a verdict section)."""
    from servoelastic.report.trajectory import trajectory_blocks

    return trajectory_blocks(results, plots)


#: Units of the structure and aerodynamics summaries' scalars, for the report's tables;
#: keys not listed are shown without a unit.
UNITS: dict[str, str] = {
    "mass": "kg",
    "cg_station": "m",
    "pitch_inertia": "kg m^2",
    "roll_inertia": "kg m^2",
    "length": "m",
    "first_station": "m",
    "last_station": "m",
    "reference_diameter": "m",
    "normal_force_slope": "m^2/rad",
    "M_alpha": "m^3/rad",
    "I_alpha": "m^4/rad",
    "center_of_pressure_station": "m",
    "static_margin_calibers": "calibres",
    "body_normal_force_slope": "m^2/rad",
    "body_center_of_pressure_station": "m",
    "roll_damping": "m^4/rad",
}


def _case_summary(results: Mapping[str, Any]) -> list[Block]:
    flight = results["flight"]
    analysis = results["analysis"]
    dp = analysis["dynamic_pressure"]
    rows: list[tuple[str, str]] = [
        ("Mach number", num(flight["mach"])),
        ("speed (m/s)", num(flight["speed"])),
        *_flight_altitude_rows(flight),
        (
            "dynamic pressure sweep (kPa)",
            f"{kpa(dp['start'])} to {kpa(dp['stop'])}, {dp['points']} points",
        ),
        ("bending modes", str(analysis["bending_modes"])),
        ("torsion modes", str(analysis["torsion_modes"])),
    ]
    for name, channel in results["channels"].items():
        gain = "no loop" if not channel["has_loop"] else num(channel["gain"])
        rows.append((f"{name} loop gain", gain))
    structure = results["structure"]
    vehicle = _scalar_rows(structure)
    for kind in ("bending", "torsion"):
        modes = structure.get(f"{kind}_modes") or []
        if modes:
            vehicle.append(
                (f"{kind} frequencies (Hz)", ", ".join(num(m["frequency_hz"]) for m in modes))
            )
    skip = {"mach", "cg_station"}  # already in the tables above
    aero = _scalar_rows(results["aerodynamics"], skip)
    from servoelastic.report.propulsion_content import propulsion_blocks  # builds on this

    return [
        Heading(2, "Case summary"),
        Table(("quantity", "value"), tuple(rows)),
        Heading(3, "Vehicle (free-free, mean axes)"),
        Table(("quantity", "value"), tuple(vehicle)),
        *propulsion_blocks(results),
        Heading(3, "Aerodynamics (per unit dynamic pressure, about the CG)"),
        Table(("quantity", "value"), tuple(aero)),
    ]


def _flight_altitude_rows(flight: Mapping[str, Any]) -> list[tuple[str, str]]:
    if flight.get("altitude") is None:
        return []
    rows = [
        ("altitude (m)", num(flight["altitude"])),
        ("flight dynamic pressure (kPa)", kpa(flight.get("dynamic_pressure"))),
    ]
    if flight.get("temperature_offset"):
        rows.append(("temperature offset (K)", num(flight["temperature_offset"])))
    return rows


def _scalar_rows(section: Mapping[str, Any], skip: set[str] | None = None) -> list[tuple[str, str]]:
    # the structure / aero summaries belong to their modules: show their scalars
    # generically so that new keys appear without a change here
    rows = []
    for key, value in section.items():
        if key in (skip or set()) or isinstance(value, bool) or value is None:
            continue
        unit = UNITS.get(key)
        label = key.replace("_", " ") + (f" ({unit})" if unit else "")
        if isinstance(value, int | float):
            rows.append((label, num(float(value))))
        elif isinstance(value, str):
            rows.append((label, value))
    return rows


def _summary(results: Mapping[str, Any]) -> list[Block]:
    rows: list[tuple[str, ...]] = []
    for name, channel in results["channels"].items():
        for item in channel["instabilities"]:
            rows.append(_instability_row(name, item))
        if not channel["instabilities"]:
            rows.append((name, "none in the range", "", "", "", ""))
    blocks: list[Block] = [
        Heading(2, "Instabilities"),
        Table(
            ("channel", "kind", "crossing", "dynamic pressure (kPa)", "frequency (Hz)", "branch"),
            tuple(rows),
        ),
    ]
    restrained = [
        (name, kpa(channel["restrained_divergence_dynamic_pressure"]))
        for name, channel in results["channels"].items()
    ]
    blocks += [
        Paragraph(
            "Restrained elastic divergence (elastic modes alone at fixed angle of attack, "
            'no rates; docs/theory.md, "The two divergences") is a different, usually higher, '
            "limit than the free-flight divergence above:"
        ),
        Table(("channel", "restrained divergence (kPa)"), tuple(restrained)),
    ]
    return blocks


def _instability_row(channel: str, item: Mapping[str, Any]) -> tuple[str, ...]:
    return (
        channel,
        str(item["kind"]),
        "onset" if item["onset"] else "recovery",
        kpa(item["dynamic_pressure"]),
        num(item["frequency_hz"]),
        str(item["branch"]),
    )


def _channel(
    name: str, channel: Mapping[str, Any], plots: set[str], swept: str | None = None
) -> list[Block]:
    blocks: list[Block] = [Heading(2, f"Channel: {name}")]
    source = channel.get("mirrored_from")
    if source:
        # a copy of the source's section and figures would say nothing new
        return [
            *blocks,
            Paragraph(
                f"{name.capitalize()} equals {source} by symmetry (non-spinning, "
                f"axisymmetric vehicle, same loop): same roots, crossings and margins; see "
                f"the {source} section. results.json keeps the {name} data "
                f"(mirrored_from = {source!r})."
            ),
        ]
    loop = f"loop gain {num(channel['gain'])}" if channel["has_loop"] else "no control loop"
    blocks.append(
        Paragraph(
            f"{loop}; {len(channel['branches'])} roots tracked; lowest flutter onset "
            f"{kpa(channel['flutter_dynamic_pressure'])} kPa "
            f"({num(channel['flutter_frequency_hz'])} Hz); lowest divergence onset "
            f"{kpa(channel['divergence_dynamic_pressure'])} kPa; restrained elastic "
            f"divergence {kpa(channel['restrained_divergence_dynamic_pressure'])} kPa."
        )
    )
    if channel.get("structural_zero_branches"):
        blocks.append(
            Paragraph(
                "Roots fixed at zero for every dynamic pressure (not instabilities; "
                'docs/theory.md, "Structural zero roots"): '
                + ", ".join(channel["structural_zero_branches"])
                + "."
            )
        )
    blocks += _figure(
        plots,
        f"frequency_damping_{name}.png",
        "Frequency and damping versus dynamic pressure (solid lines: onsets, dotted: recoveries).",
    )
    blocks += _figure(plots, f"root_locus_{name}.png", "Root locus as dynamic pressure rises.")
    blocks += _gain_study(name, channel, plots, swept)
    blocks += _convergence(name, channel, plots)
    blocks += _margins(name, channel, plots)
    return blocks


def _figure(plots: set[str], file: str, caption: str) -> list[Block]:
    return [Image(file, caption)] if file in plots else []


def _gain_study(
    name: str, channel: Mapping[str, Any], plots: set[str], swept: str | None
) -> list[Block]:
    study = channel.get("gain_study")
    blocks: list[Block] = [Heading(3, f"{name}: gain study")]
    if study is None:
        if not channel["has_loop"]:
            reason = "the channel has no loop"
        elif swept is not None:
            reason = f"analysis.gain_sweep varies the {swept} loop"
        else:
            reason = "no analysis.gain_sweep in the case"
        return [*blocks, Paragraph(f"Not run ({reason}).")]
    rows = tuple(
        (
            num(p["gain"]),
            kpa(p["flutter_dynamic_pressure"]),
            num(p["flutter_frequency_hz"]),
            kpa(p["divergence_dynamic_pressure"]),
        )
        for p in study
    )
    blocks.append(
        Table(
            ("gain", "flutter onset (kPa)", "flutter frequency (Hz)", "divergence onset (kPa)"),
            rows,
        )
    )
    return blocks + _figure(
        plots,
        f"gain_study_{name}.png",
        "Critical dynamic pressures and flutter frequency versus loop gain.",
    )


def _convergence(name: str, channel: Mapping[str, Any], plots: set[str]) -> list[Block]:
    rows_in = channel.get("mode_convergence")
    blocks: list[Block] = [Heading(3, f"{name}: mode convergence")]
    if not rows_in:
        return [*blocks, Paragraph("Not run (no elastic modes to vary).")]
    kind = "torsion" if name == "roll" else "bending"
    rows = tuple(
        (
            _mode_count(r, kind),
            kpa(r["divergence_dynamic_pressure"]),
            kpa(r["flutter_dynamic_pressure"]),
            num(r["flutter_frequency_hz"]),
            kpa(r.get("restrained_divergence_dynamic_pressure")),
        )
        for r in rows_in
    )
    blocks.append(
        Table(
            (
                f"{kind} modes",
                "divergence (kPa)",
                "flutter (kPa)",
                "flutter frequency (Hz)",
                "restrained divergence (kPa)",
            ),
            rows,
        )
    )
    return blocks + _figure(
        plots,
        f"mode_convergence_{name}.png",
        "Critical dynamic pressures versus the number of modes kept.",
    )


def _mode_count(row: Mapping[str, Any], kind: str) -> str:
    # results written before the torsion_modes key carry the roll count in bending_modes
    count = row.get(f"{kind}_modes")
    return str(row.get("bending_modes") if count is None else count)


def _margins(name: str, channel: Mapping[str, Any], plots: set[str]) -> list[Block]:
    margins = channel.get("margins")
    blocks: list[Block] = [Heading(3, f"{name}: loop margins")]
    if margins is None:
        return [*blocks, Paragraph("Not computed (the channel has no loop).")]
    blocks += margin_blocks(margins)
    blocks += structural_mode_blocks(name, margins)
    return blocks + _figure(
        plots, f"margins_{name}.png", "Gain and phase margins versus dynamic pressure."
    )


def margin_blocks(margins: Mapping[str, Any]) -> list[Block]:
    """Tables of a channel's margin study (``results.json`` ``channels.<ch>.margins``):
    the smallest margins per dynamic pressure, then the clearance rows (pass/fail)."""
    qbars: Sequence[float] = margins.get("dynamic_pressure_pa", ())
    if not qbars:
        return [Paragraph("No margin data.")]
    points: Sequence[Mapping[str, Any]] = margins.get("points", ())
    rows = []
    for k, qbar in enumerate(qbars):
        point = points[k] if k < len(points) else {}
        gm = [g for g in point.get("gain_margins", ()) if g.get("db") is not None]
        pm = [p for p in point.get("phase_margins", ()) if p.get("deg") is not None]
        worst_gm = min(gm, key=lambda g: abs(g["db"]), default=None)
        worst_pm = min(pm, key=lambda p: abs(p["deg"]), default=None)
        stable = margins.get("closed_loop_stable", [None] * len(qbars))[k]
        rows.append(
            (
                kpa(qbar),
                "–" if worst_gm is None else _crossing(worst_gm["db"], worst_gm),
                "–" if worst_pm is None else _crossing(worst_pm["deg"], worst_pm),
                "–" if stable is None else ("yes" if stable else "no"),
            )
        )
    blocks: list[Block] = [
        Table(
            (
                "dynamic pressure (kPa)",
                "smallest gain margin (dB)",
                "smallest phase margin (deg)",
                "closed loop stable",
            ),
            tuple(rows),
        )
    ]
    clearance: Sequence[Mapping[str, Any]] = margins.get("clearance", ())
    if clearance:
        blocks.append(
            Table(
                (
                    "condition",
                    "dynamic pressure (kPa)",
                    "requirement",
                    "required GM / PM (dB / deg)",
                    "achieved GM / PM (dB / deg)",
                    "stable",
                    "result",
                ),
                tuple(
                    (
                        str(r.get("condition")),
                        kpa(r.get("dynamic_pressure_pa")),
                        str(r.get("requirement")),
                        f"{num(r.get('required_gain_margin_db'), 3)} / "
                        f"{num(r.get('required_phase_margin_deg'), 3)}",
                        f"{num(r.get('achieved_gain_margin_db'), 3)} / "
                        f"{num(r.get('achieved_phase_margin_deg'), 3)}",
                        "yes" if r.get("closed_loop_stable") else "no",
                        "pass" if r.get("passed") else "FAIL",
                    )
                    for r in clearance
                ),
            )
        )
    return blocks


#: Dynamic pressures shown in the structural-mode table without ``[requirements]``.
MODE_TABLE_POINTS = 4


def structural_mode_blocks(name: str, margins: Mapping[str, Any]) -> list[Block]:
    """The table "structural modes in the loop" of one channel: for each bending or
    torsion mode, whether the loop gain- or phase-stabilises it and the open-loop peak
    ``|L|`` (dB) across its resonance, at the operating and limit dynamic pressures
    (``margins.conditions``) or, without ``[requirements]``, at a few of the study's
    dynamic pressures."""
    columns = _mode_columns(margins)
    branches: list[str] = []
    for _, point in columns:
        for mode in point.get("modes", ()):
            if mode["branch"] not in branches:
                branches.append(mode["branch"])
    blocks: list[Block] = [Heading(4, f"{name}: structural modes in the loop")]
    if not branches:
        return [*blocks, Paragraph("No structural mode in the loop.")]
    rows = []
    for branch in branches:
        cells = [branch]
        for _, point in columns:
            mode = next((m for m in point.get("modes", ()) if m["branch"] == branch), None)
            cells.append("–" if mode is None else _mode_cell(mode))
        rows.append(tuple(cells))
    blocks += [
        Paragraph(
            "A mode whose open-loop peak stays below 0 dB is gain-stabilised (it cannot "
            "cross over, whatever its phase); above 0 dB it is phase-stabilised and its "
            "stability rests on the phase at its crossover (the phase margins above). "
            "Cells: stabilisation, peak |L| (dB) at the mode's frequency (Hz)."
        ),
        Table(("mode", *(label for label, _ in columns)), tuple(rows)),
    ]
    return blocks


def _mode_columns(margins: Mapping[str, Any]) -> list[tuple[str, Mapping[str, Any]]]:
    conditions: Sequence[Mapping[str, Any]] = margins.get("conditions", ())
    if conditions:
        return [(f"{c['condition']}, {kpa(c['dynamic_pressure'])} kPa", c) for c in conditions]
    # no requirements: a few points spread over the study, qbar = 0 left out (no
    # aerodynamics, no loop gain on the modes)
    points = [p for p in margins.get("points", ()) if p.get("dynamic_pressure", 0.0) > 0.0]
    if len(points) > MODE_TABLE_POINTS:
        step = (len(points) - 1) / (MODE_TABLE_POINTS - 1)
        points = [points[round(k * step)] for k in range(MODE_TABLE_POINTS)]
    return [(f"{kpa(p['dynamic_pressure'])} kPa", p) for p in points]


def _mode_cell(mode: Mapping[str, Any]) -> str:
    kind = str(mode.get("stabilisation", "")).removesuffix("-stabilised")
    peak = mode.get("peak_db")
    peak_text = "–" if peak is None else f"{peak:+.3g} dB"
    return f"{kind}, {peak_text} at {num(mode.get('frequency_hz'), 3)} Hz"


def _crossing(value: float, crossing: Mapping[str, Any]) -> str:
    where = f"{num(crossing.get('frequency_hz'), 3)} Hz"
    branch = crossing.get("branch")
    return f"{value:.3g} at {where}" + (f" ({branch})" if branch else "")


__all__ = [
    "Block",
    "Bullets",
    "Heading",
    "Image",
    "Paragraph",
    "Table",
    "kpa",
    "margin_blocks",
    "num",
    "report_blocks",
    "structural_mode_blocks",
]

"""Benchmark: what naming margin rows by their closed-loop root costs in a margin study.

Prints (no assertions, not a test), per channel of the bundled example, over the margin
study ``servoelastic run`` makes (21 dynamic pressures over the case's grid):

- the crossings alone (``loop_margins``: frequency response and Brent refinement) and the
  Nyquist count, summed over the points;
- the naming (``crossing_roots.name_crossings``: one nominal sweep per dynamic pressure, a
  gain continuation per gain row and a phase continuation per phase row);
- the number of rows and the naming's share of the total.

Run: ``python benchmarks/bench_margin_names.py`` (``--repeats N``, best of N, default 2).
BLAS is limited to one thread, as in the library.

With ``--roll-rate P`` (rad/s) instead: the spinning example's coupled ``pitch_yaw``
channel, both loops (each broken with the other closed), over the run's margin points and
the limit point, on the run's naming grid: every gain row named by the study's rule
(``name_crossings``) and by its definition's sweep (``crossing_roots.gain_row_branch``),
printing the rows, how many the rule names by a whirl's sense without a sweep, how many of
those and of all differ from the definition, how many would if every row took its
continuation's name (no sibling rule), and the naming CPU of the rule, of the rule
before (every sibling row swept) and of the definition's sweeps alone.
"""

from __future__ import annotations

import argparse
import time

from threadpoolctl import threadpool_limits


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--roll-rate", type=float, default=None, help="rad/s: spinning case")
    args = parser.parse_args()
    if args.roll_rate is not None:
        spinning(args.roll_rate)
        return

    from servoelastic.case.load import load_case
    from servoelastic.cli.margins import build_loop_models
    from servoelastic.job.pipeline import margin_dynamic_pressures
    from servoelastic.margins.crossing_roots import name_crossings
    from servoelastic.margins.frequency_response import open_loop
    from servoelastic.margins.margins import loop_margins
    from servoelastic.margins.nyquist import nyquist

    vehicle = load_case(None)
    assert vehicle.analysis.dynamic_pressure is not None
    grid = vehicle.analysis.dynamic_pressure.values()
    qbars = margin_dynamic_pressures(grid)
    models = build_loop_models(vehicle)
    print(f"bundled example, {qbars.size} dynamic pressures, grid of {grid.size} points")
    print(f"{'channel':8s} {'rows':>5s} {'crossings (s)':>14s} {'naming (s)':>11s} {'share':>6s}")
    with threadpool_limits(1):
        for name in ("pitch", "roll"):
            model = models[name]
            best_cross = best_name = float("inf")
            rows = 0
            for _ in range(args.repeats):
                cross = naming = 0.0
                rows = 0
                for q in qbars:
                    t0 = time.perf_counter()
                    loop = open_loop(model, q)
                    margins = loop_margins(loop)
                    nyquist(loop)
                    t1 = time.perf_counter()
                    name_crossings(model, loop, margins, grid)
                    t2 = time.perf_counter()
                    cross += t1 - t0
                    naming += t2 - t1
                    rows += len(margins.gain_margins) + len(margins.phase_margins)
                best_cross, best_name = min(best_cross, cross), min(best_name, naming)
            share = best_name / (best_cross + best_name)
            print(f"{name:8s} {rows:5d} {best_cross:14.3f} {best_name:11.3f} {share:6.0%}")


def spinning(roll_rate: float) -> None:
    """The gain rows of both loops of the spinning example: the study's names against
    their definition's (see the module docstring)."""
    from servoelastic.aero.model import aerodynamics
    from servoelastic.analysis.channel import NAMING_POINTS, margin_dynamic_pressures
    from servoelastic.case.load import load_case
    from servoelastic.margins import crossing_roots as cr
    from servoelastic.margins.frequency_response import open_loop
    from servoelastic.margins.margins import loop_margins
    from servoelastic.margins.nominal_naming import NominalRoots
    from servoelastic.model.build import channel_models
    from servoelastic.model.pitch_yaw import build_pitch_yaw_model
    from servoelastic.stability.sweep import thinned_grid
    from servoelastic.structure.modes import free_free_modes

    vehicle = load_case(None, [f"flight.roll_rate={roll_rate!r}"])
    assert vehicle.analysis.dynamic_pressure is not None and vehicle.flight is not None
    assert vehicle.aerodynamics is not None and vehicle.requirements is not None
    grid = vehicle.analysis.dynamic_pressure.values()
    modes = free_free_modes(
        vehicle.structure, vehicle.analysis.bending_modes, vehicle.analysis.torsion_modes
    )
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    model = channel_models(vehicle, modes, aero)["pitch_yaw"]
    loops = {k: v for k, v in vehicle.control.items() if k in ("pitch", "yaw")}
    broken = model.state_names[-1].split("_", 1)[0]
    models = {
        name: model
        if name == broken
        else build_pitch_yaw_model(modes, aero, vehicle.flight, loops, broken=name)
        for name in loops
    }
    naming = thinned_grid(grid, NAMING_POINTS)
    qbars = [*margin_dynamic_pressures(grid), vehicle.requirements.limit_dynamic_pressure]
    rows = by_sense = differ = differ_by_sense = differ_continued = 0
    rule_cpu = definition_cpu = swept_cpu = 0.0
    with threadpool_limits(1):
        for loop_model in models.values():
            nominal = NominalRoots.on_grid(loop_model, naming)
            for q in qbars:
                loop = open_loop(loop_model, q)
                margins = loop_margins(loop, label=False)
                path, _ = cr.naming_path(naming, q)
                t0 = time.process_time()
                named = cr.name_crossings(loop_model, loop, margins, naming, nominal)
                t1 = time.process_time()
                defined = [
                    cr.gain_row_branch(loop_model, q, g.db, g.frequency, path)
                    for g in margins.gain_margins
                ]
                t2 = time.process_time()
                # the rule before: every sibling row by its definition's sweep
                sense_rule = cr._path_named
                cr._path_named = cr._siblings  # type: ignore[assignment]
                try:
                    cr.name_crossings(loop_model, loop, margins, naming, nominal)
                finally:
                    cr._path_named = sense_rule  # type: ignore[assignment]
                t3 = time.process_time()
                # every row by its continuation's name (no sibling rule)
                cr._path_named = lambda labels, name: False  # type: ignore[assignment]
                try:
                    continued = cr.name_crossings(loop_model, loop, margins, naming, nominal)
                finally:
                    cr._path_named = sense_rule  # type: ignore[assignment]
                differ_continued += sum(
                    g.branch != name
                    for g, name in zip(continued.gain_margins, defined, strict=True)
                )
                rule_cpu += t1 - t0
                definition_cpu += t2 - t1
                swept_cpu += t3 - t2
                for g, name in zip(named.gain_margins, defined, strict=True):
                    rows += 1
                    sense = cr._sense_named(g.branch)
                    by_sense += sense
                    differ += g.branch != name
                    differ_by_sense += sense and g.branch != name
    print(f"spinning example, roll rate {roll_rate:g} rad/s, loops {', '.join(models)}")
    print(f"gain rows {rows}, named by sense {by_sense}")
    print(f"differ from the definition: {differ} (named by sense: {differ_by_sense})")
    print(f"if every row took its continuation's name: {differ_continued} would differ")
    print(
        f"naming CPU (with the phase rows): the study's rule {rule_cpu:.2f} s, every "
        f"sibling row swept (the rule before) {swept_cpu:.2f} s; the gain rows' "
        f"definition sweeps alone {definition_cpu:.2f} s"
    )


if __name__ == "__main__":
    main()

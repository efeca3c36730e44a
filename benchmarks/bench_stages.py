"""Benchmark: CPU time of each stage of the analysis of the bundled example, in-process.

Prints (no assertions, not a test) the CPU time (s) of ``pipeline.run_pipeline`` on the
bundled example (or ``--example boost``) after one warm-up run, and inside it the
cumulative CPU time of each stage function below (a stage called inside another is counted
in both: the margin study contains its loops' margins, Nyquist counts and row names). The
stage functions are wrapped where they are looked up (their module and every
``servoelastic`` module that imported them by name), so the pipeline itself is unchanged.

With ``--modes K1 K2 ...`` the bundled example is run instead at each number of bending
modes (``analysis.bending_modes``), once each, and a table prints every stage's CPU time
against the pitch channel's state count, with each stage's growth: the log-log slope of
its time against the state count over the last three mode counts.

With ``--fin-plate`` the case is the bundled example with ``benchmarks/bench_fins.py``'s
3.2 mm, 8-mode plate on its tail fins, coupled (``--fin-plate N``: ``coupled_modes = N``;
``--fin-plate 0``: the plate uncoupled), for the coupled fins' stage costs (docs/fins.md).

Run: ``python benchmarks/bench_stages.py [--repeats N] [--example boost] [--fin-plate [N]]
[--set K=V ...]``
(``--set flight.roll_rate=20``: the spinning case; best of N,
default 3, of the total; the stages of that run), or
``python benchmarks/bench_stages.py --modes 2 4 8 16 30``.
"""

from __future__ import annotations

import argparse
import functools
import importlib
import sys
import time
from collections.abc import Callable
from typing import Any

STAGES = (
    ("servoelastic.structure.modes", "free_free_modes"),
    ("servoelastic.aero.model", "aerodynamics"),
    ("servoelastic.model.build", "channel_models"),
    ("servoelastic.stability.analysis", "analyse_channel"),
    ("servoelastic.stability.gain_study", "gain_study"),
    ("servoelastic.stability.convergence", "mode_convergence"),
    ("servoelastic.margins.study", "margin_study"),
    ("servoelastic.margins.margins", "loop_margins"),
    ("servoelastic.margins.nyquist", "nyquist"),
    ("servoelastic.margins.crossing_roots", "name_crossings"),
    ("servoelastic.flight.envelope", "envelope_analysis"),
    ("servoelastic.flight.envelope_fins", "fin_envelope_crossings"),
    ("servoelastic.analysis.fins", "analyse_fin_sets"),
    ("servoelastic.stability.sweep", "tracked_roots"),
    ("servoelastic.margins.continuation", "continued_roots"),
    ("servoelastic.margins.crossing_roots", "gain_row_branch"),
    ("servoelastic.flight.spin", "vehicle_spin_verdict"),
)


def wrap(module: str, name: str, totals: dict[str, float]) -> None:
    """Replace ``module.name`` (and every servoelastic module's reference to it) by a
    wrapper adding its CPU time to ``totals[name]``."""

    def timing(original: Callable[..., Any]) -> Callable[..., Any]:
        @functools.wraps(original)
        def timed(*args: Any, **kwargs: Any) -> Any:
            start = time.process_time()
            try:
                return original(*args, **kwargs)
            finally:
                totals[name] = totals.get(name, 0.0) + time.process_time() - start

        return timed

    replace_everywhere(module, name, timing)


def replace_everywhere(
    module: str, name: str, make: Callable[[Callable[..., Any]], Callable[..., Any]]
) -> None:
    """Replace ``module.name`` and every ``servoelastic`` module's reference to it by
    ``make(original)``."""
    original: Callable[..., Any] = getattr(importlib.import_module(module), name)
    wrapper = make(original)
    for loaded in list(sys.modules.values()):
        name_of = getattr(loaded, "__name__", "")
        if name_of.startswith("servoelastic") and getattr(loaded, name, None) is original:
            setattr(loaded, name, wrapper)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--example", default=None, help="a bundled case, e.g. boost")
    parser.add_argument("--modes", type=int, nargs="*", default=None, help="bending modes")
    parser.add_argument("--fin-plate", type=int, nargs="?", const=-1, default=None)
    parser.add_argument(
        "--set",
        dest="sets",
        action="append",
        default=[],
        help="a case override, e.g. flight.roll_rate=20 (the spinning case)",
    )
    args = parser.parse_args()

    from servoelastic.case.load import load_case
    from servoelastic.job.pipeline import run_pipeline

    totals: dict[str, float] = {}
    if args.modes:
        by_modes(sorted(args.modes), totals)
        return
    if args.fin_plate is not None:
        vehicle = _fin_plate(args.fin_plate)
    elif args.example is None:
        vehicle = load_case(None, args.sets)
    else:
        from servoelastic.case.load import bundled_case_path

        vehicle = load_case(bundled_case_path(f"{args.example}.toml"), args.sets)
    run_pipeline(vehicle)  # warm-up: imports, caches
    for module, name in STAGES:
        wrap(module, name, totals)
    best, stages = float("inf"), {}
    for _ in range(args.repeats):
        totals.clear()
        start = time.process_time()
        run_pipeline(vehicle)
        total = time.process_time() - start
        if total < best:
            best, stages = total, dict(totals)
    fin = {None: "", -1: ", fin plate coupled", 0: ", fin plate uncoupled"}.get(
        args.fin_plate, f", fin plate coupled_modes = {args.fin_plate}"
    )
    print(f"run_pipeline (bundled {args.example or 'example'}{fin}): {best:.3f} s CPU")
    for name, seconds in sorted(stages.items(), key=lambda item: -item[1]):
        print(f"  {name:<20} {seconds:.3f} s ({seconds / best:5.1%})")


def _fin_plate(count: int):
    from dataclasses import replace

    from bench_fins import bench_vehicle

    if count == 0:
        vehicle = bench_vehicle()
        aero = vehicle.aerodynamics
        assert aero is not None
        sets = tuple(
            replace(fs, plate=replace(fs.plate, coupled=False)) if fs.plate else fs
            for fs in aero.fin_sets
        )
        return replace(vehicle, aerodynamics=replace(aero, fin_sets=sets))
    return bench_vehicle(coupled_modes=None if count < 0 else count)


def by_modes(counts: list[int], totals: dict[str, float]) -> None:
    """Every stage's CPU time (s) at each bending-mode count, and its growth exponent."""
    import numpy as np

    from servoelastic.case.load import load_case
    from servoelastic.job.pipeline import run_pipeline

    run_pipeline(load_case(None, [f"analysis.bending_modes={counts[0]}"]))  # warm-up
    for module, name in STAGES:
        wrap(module, name, totals)
    names = ["run_pipeline", *(name for _, name in STAGES)]
    rows: list[tuple[int, dict[str, float]]] = []
    for k in counts:
        vehicle = load_case(None, [f"analysis.bending_modes={k}"])
        totals.clear()
        start = time.process_time()
        result = run_pipeline(vehicle)
        row = {"run_pipeline": time.process_time() - start, **totals}
        states = int(result.channels["pitch"].model.A0.shape[0])
        rows.append((states, row))
        print(f"  {k} bending modes: {states} states, {row['run_pipeline']:.2f} s", flush=True)
    print(f"{'stage':<20}" + "".join(f"{n:>9}" for n, _ in rows) + "   growth")
    for name in names:
        times = [row.get(name, 0.0) for _, row in rows]
        tail = [(n, t) for (n, _), t in zip(rows[-3:], times[-3:], strict=True) if t > 0.0]
        growth = ""
        if len(tail) >= 2:
            slope = np.polyfit(np.log([n for n, _ in tail]), np.log([t for _, t in tail]), 1)[0]
            growth = f"n^{slope:.1f}"
        print(f"{name:<20}" + "".join(f"{t:>9.3f}" for t in times) + f"   {growth}")


if __name__ == "__main__":
    main()

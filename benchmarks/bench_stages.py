"""Benchmark: CPU time of each stage of the analysis of the bundled example, in-process.

Prints (no assertions, not a test) the CPU time (s) of ``pipeline.run_pipeline`` on the
bundled example (or ``--example boost``) after one warm-up run, and inside it the
cumulative CPU time of each stage function below (a stage called inside another is counted
in both: the margin study contains its loops' margins, Nyquist counts and row names). The
stage functions are wrapped where they are looked up (their module and every
``servoelastic`` module that imported them by name), so the pipeline itself is unchanged.

Run: ``python benchmarks/bench_stages.py [--repeats N] [--example boost]`` (best of N,
default 3, of the total; the stages of that run).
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
    ("servoelastic.stability.analysis", "analyse_channel"),
    ("servoelastic.stability.gain_study", "gain_study"),
    ("servoelastic.margins.study", "margin_study"),
    ("servoelastic.margins.margins", "loop_margins"),
    ("servoelastic.margins.nyquist", "nyquist"),
    ("servoelastic.margins.crossing_roots", "name_crossings"),
    ("servoelastic.envelope", "envelope_analysis"),
    ("servoelastic.stability.sweep", "tracked_roots"),
)


def wrap(module: str, name: str, totals: dict[str, float]) -> None:
    """Replace ``module.name`` (and every servoelastic module's reference to it) by a
    wrapper adding its CPU time to ``totals[name]``."""
    original: Callable[..., Any] = getattr(importlib.import_module(module), name)

    @functools.wraps(original)
    def timed(*args: Any, **kwargs: Any) -> Any:
        start = time.process_time()
        try:
            return original(*args, **kwargs)
        finally:
            totals[name] = totals.get(name, 0.0) + time.process_time() - start

    for loaded in list(sys.modules.values()):
        name_of = getattr(loaded, "__name__", "")
        if name_of.startswith("servoelastic") and getattr(loaded, name, None) is original:
            setattr(loaded, name, timed)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--example", default=None, help="a bundled case, e.g. boost")
    args = parser.parse_args()

    from servoelastic.case.load import load_case
    from servoelastic.pipeline import run_pipeline

    if args.example is None:
        vehicle = load_case(None)
    else:
        from servoelastic.case.load import bundled_case_path

        vehicle = load_case(bundled_case_path(f"{args.example}.toml"))
    run_pipeline(vehicle)  # warm-up: imports, caches
    totals: dict[str, float] = {}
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
    print(f"run_pipeline (bundled {args.example or 'example'}): {best:.3f} s CPU")
    for name, seconds in sorted(stages.items(), key=lambda item: -item[1]):
        print(f"  {name:<20} {seconds:.3f} s ({seconds / best:5.1%})")


if __name__ == "__main__":
    main()

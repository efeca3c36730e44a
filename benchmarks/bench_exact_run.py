"""Benchmark: the exact path from the reduced pencil against the sweep path, on a run's pencils.

Prints (no assertions, not a test), for every pencil of a run of the bundled example
(``--fin-plate``: with ``bench_fins.py``'s coupled 8-mode fin plate; ``--set K=V``: case
overrides, e.g. ``flight.roll_rate=20``) that the gain study or mode convergence sends down
the sweep path (more than ``EXACT_MAX_STATES`` deflated states), BLAS on one thread: its
deflated state count, the CPU time (ms) of that sweep path
(``gain_study.swept_onsets``: eigenvalues, tracking, refinement) and of the exact lowest
onsets from the reduced bialternate pencil (``exact.lowest_onsets(..., reduced=True)``),
their ratio, the onsets of both (Pa; ``None``: none in range) and their largest relative
difference. The gain study's pencils are its gains' closed loops (each gain once).

Run: ``python benchmarks/bench_exact_run.py [--fin-plate] [--set K=V ...]``.
"""

from __future__ import annotations

import argparse
import importlib
import time

import numpy as np

from servoelastic.stability.blas import one_thread
from servoelastic.stability.exact import EXACT_MAX_STATES, lowest_onsets
from servoelastic.stability.structural import deflate_structural


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fin-plate", action="store_true")
    parser.add_argument("--set", dest="sets", action="append", default=[])
    args = parser.parse_args()

    from servoelastic.case.load import load_case
    from servoelastic.job.pipeline import run_pipeline

    if args.fin_plate:
        from bench_fins import bench_vehicle

        vehicle = bench_vehicle()
    else:
        vehicle = load_case(None, args.sets)
    convergence = importlib.import_module("servoelastic.stability.convergence")
    gain_module = importlib.import_module("servoelastic.stability.gain_study")
    pencils: list[tuple[str, object, np.ndarray]] = []
    original = convergence.swept_onsets

    def recording(deflation, q):
        pencils.append(("mode convergence", deflation, q))
        return original(deflation, q)

    convergence.swept_onsets = recording
    result = run_pipeline(vehicle)
    convergence.swept_onsets = original
    for run in result.channels.values():
        study, loop = run.stability.gain_study, run.model.loop
        if study is None or loop is None:
            continue
        for gain in study.gains:
            d = deflate_structural(loop.A0 + gain * (loop.B @ loop.C), loop.A1)
            if d.A0.shape[0] > EXACT_MAX_STATES:
                pencils.append((f"gain study {gain:g}", d, study.dynamic_pressure))
    print(
        f"{'pencil':<22} {'states':>6} {'swept ms':>9} {'reduced ms':>10} {'ratio':>6}"
        "  onsets (flutter, divergence) swept / reduced, max rel diff"
    )
    with one_thread():
        for what, d, q in pencils:
            start = time.process_time()
            swept = gain_module.swept_onsets(d, q)
            t_swept = time.process_time() - start
            start = time.process_time()
            exact = lowest_onsets(d, float(q[0]), float(q[-1]), reduced=True)
            t_exact = time.process_time() - start
            s = [None if c is None else c.dynamic_pressure for c in swept]
            e = [None if c is None else c.dynamic_pressure for c in exact]
            diff = max(
                (
                    abs(a - b) / max(abs(a), 1.0)
                    for a, b in zip(s, e, strict=True)
                    if a is not None and b is not None
                ),
                default=0.0,
            )
            print(
                f"{what:<22} {d.A0.shape[0]:>6} {t_swept * 1e3:>9.0f} {t_exact * 1e3:>10.0f}"
                f" {t_exact / t_swept:>6.2f}  {s} / {e}, {diff:.1e}"
            )


if __name__ == "__main__":
    main()

"""Benchmark: a channel's sweep and its margin study's naming eigenpairs, solved twice or once.

Prints (no assertions, not a test), for each swept channel with a loop of a run of the
bundled example (``--fin-plate``: with ``bench_fins.py``'s coupled 8-mode fin plate;
``--set K=V``: case overrides, e.g. ``flight.roll_rate=20``), BLAS on one thread, the CPU
time (s, best of ``--repeats``) of ``sweep_roots`` plus ``NominalRoots.on_grid`` on the
sweep grid (what the run did before) and of ``NominalRoots.on_grid`` plus
``NominalRoots.sweep`` (what ``analysis.channel.run_channel`` does now), and whether the two
sweeps are equal (roots bit for bit, names).

Run: ``python benchmarks/bench_nominal_sweep.py [--fin-plate] [--set K=V ...] [--repeats N]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from servoelastic.margins.nominal_naming import NominalRoots
from servoelastic.stability.blas import one_thread
from servoelastic.stability.sweep import sweep_roots


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fin-plate", action="store_true")
    parser.add_argument("--set", dest="sets", action="append", default=[])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()

    from servoelastic.case.load import load_case
    from servoelastic.job.pipeline import run_pipeline

    if args.fin_plate:
        from bench_fins import bench_vehicle

        vehicle = bench_vehicle()
    else:
        vehicle = load_case(None, args.sets)
    result = run_pipeline(vehicle)
    print(f"{'channel':<10} {'states':>6} {'points':>6} {'twice s':>8} {'once s':>7} equal")
    with one_thread():
        for name, run in result.channels.items():
            if run.mirrored_from is not None or run.model.loop is None:
                continue
            model, q = run.model, run.stability.sweep.dynamic_pressure
            twice = once = np.inf
            for _ in range(args.repeats):
                start = time.process_time()
                fresh = sweep_roots(model, q)
                NominalRoots.on_grid(model, q)
                twice = min(twice, time.process_time() - start)
                start = time.process_time()
                shared = NominalRoots.on_grid(model, q).sweep()
                once = min(once, time.process_time() - start)
            equal = fresh.branch_labels == shared.branch_labels and np.array_equal(
                fresh.roots, shared.roots
            )
            print(f"{name:<10} {model.n_states:>6} {q.size:>6} {twice:>8.3f} {once:>7.3f} {equal}")


if __name__ == "__main__":
    main()

"""Benchmark: the cost of setting BLAS to one thread, per call.

Prints (no assertions, not a test) the CPU time (ms) of entering and leaving
``threadpoolctl.threadpool_limits(1)`` (a new controller per call: it walks every loaded
shared library) and of :func:`servoelastic.stability.blas.one_thread` (one controller, made
once), in a process that has run the bundled example once (its libraries loaded, as in a
run), and how often a run of the bundled example (``--set K=V`` overrides, e.g.
``flight.roll_rate=20``; ``--fin-plate``: with ``bench_fins.py``'s coupled 8-mode fin plate)
enters :func:`one_thread`.

Run: ``python benchmarks/bench_blas_limit.py [--set K=V ...] [--fin-plate]``.
"""

from __future__ import annotations

import argparse
import time

from threadpoolctl import threadpool_limits

from bench_result import emit

CALLS = 200


def per_call_ms(make) -> float:
    start = time.process_time()
    for _ in range(CALLS):
        with make():
            pass
    return (time.process_time() - start) / CALLS * 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--set", dest="sets", action="append", default=[])
    parser.add_argument("--fin-plate", action="store_true", help="bench_fins.py's coupled plate")
    args = parser.parse_args()

    from servoelastic.case.load import load_case
    from servoelastic.job.pipeline import run_pipeline
    from servoelastic.stability import blas

    if args.fin_plate:
        from bench_fins import bench_vehicle

        vehicle = bench_vehicle()
    else:
        vehicle = load_case(None, args.sets)
    run_pipeline(vehicle)
    calls = 0
    original = blas.one_thread

    def counted():
        nonlocal calls
        calls += 1
        return original()

    blas.one_thread = counted  # every user calls it through the module
    run_pipeline(vehicle)
    blas.one_thread = original
    fresh = per_call_ms(lambda: threadpool_limits(1))
    kept = per_call_ms(blas.one_thread)
    print(f"threadpool_limits(1): {fresh:.3f} ms per call; one_thread(): {kept:.3f} ms per call")
    print(f"one_thread() calls in one run: {calls} ({calls * (fresh - kept):.0f} ms saved)")
    emit("blas_limit_call_ratio", kept / fresh, "x threadpool_limits(1)", None, "per call")


if __name__ == "__main__":
    main()

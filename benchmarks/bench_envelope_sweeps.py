"""Benchmark: the matched envelope's sweeps shared by speed and cut short, on and off.

Prints (no assertions, not a test), for the bundled example (``plain``), its spinning
variant (``spin``: ``flight.roll_rate = 20``, the coupled pitch-yaw channel of 32 states)
and ``benchmarks/bench_fins.py``'s coupled 8-mode fin plate (``fin``: pitch 32 states, roll
25), the CPU time of ``flight.envelope.envelope_analysis`` (the modes and fin analyses
computed once, outside, as ``run`` does; BLAS on one thread), in one process, alternately:

- ``shared``: as the library runs it (:mod:`servoelastic.flight.envelope_sweeps`: a sweep
  at a speed already swept over a longer range read off it, a fixed point's sweep first
  stopped a few points past the expected crossing, models built once per speed);
- ``alone``: every sweep solved over the range the fixed point asks for and every model
  built afresh (the library before those shortcuts, patched in here);

with the sweeps solved (and their grid points) and read off, the short sweeps that
settled and were refused, and whether the two envelopes are equal (``to_list()``, every
value exactly). ``--repeats N`` alternations (default 2), best of each; ``--cases``;
``--set K=V`` (repeatable) overrides ``plain`` and ``spin`` (``--cases spin --set
flight.roll_rate=5``: the roll rate 5 rad/s).

Run: ``python benchmarks/bench_envelope_sweeps.py [--cases plain spin fin] [--repeats N]
[--set K=V ...]``.
"""

from __future__ import annotations

import argparse
import os
import time
from collections import Counter
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from threadpoolctl import threadpool_limits

import servoelastic.flight.envelope_sweeps as sweeps_module


def vehicle_of(case: str, sets: list[str]) -> Any:
    """The case's vehicle: ``plain``, ``spin`` or ``fin`` (``sets``: overrides of the
    first two)."""
    from servoelastic.case.load import load_case

    if case == "plain":
        return load_case(None, sets)
    if case == "spin":
        return load_case(None, ["flight.roll_rate=20", *sets])
    from bench_fins import bench_vehicle

    return bench_vehicle(coupled_modes=None)


@contextmanager
def alone() -> Iterator[None]:
    """Every sweep solved over its own range, every model built afresh."""
    cls = sweeps_module.SpeedSweeps
    saved = (sweeps_module.prefix_sweep, sweeps_module.short_stop, cls.model)
    sweeps_module.prefix_sweep = lambda sweep, stop: None  # type: ignore[assignment]
    sweeps_module.short_stop = lambda grid, previous, expected: 10**9  # type: ignore[assignment]
    cls.model = lambda self, speed: self._build(speed)  # type: ignore[method-assign]
    try:
        yield
    finally:
        sweeps_module.prefix_sweep, sweeps_module.short_stop, cls.model = saved  # type: ignore[method-assign]


@contextmanager
def counted(stats: Counter[str]) -> Iterator[None]:
    """Count the sweeps solved (and their points) and read off, and the short sweeps."""
    cls = sweeps_module.SpeedSweeps
    sweep, settled = cls.sweep, sweeps_module._settled

    def counted_sweep(self: Any, model: Any, stop: int) -> Any:
        solved = self.solved
        out = sweep(self, model, stop)
        key = "solved" if self.solved > solved else "read off"
        stats[key] += 1
        stats[f"{key} points"] += stop
        return out

    def counted_settled(*args: Any) -> bool:
        ok = settled(*args)
        stats["short settled" if ok else "short refused"] += 1
        return ok

    cls.sweep = counted_sweep  # type: ignore[method-assign]
    sweeps_module._settled = counted_settled
    try:
        yield
    finally:
        cls.sweep, sweeps_module._settled = sweep, settled  # type: ignore[method-assign]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", nargs="+", default=["plain", "spin", "fin"])
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--set", dest="sets", action="append", default=[], help="K=V")
    args = parser.parse_args()

    from servoelastic.flight.envelope import envelope_analysis
    from servoelastic.job.pipeline import run_fins
    from servoelastic.structure.modes import free_free_modes

    print(f"load average {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f}")
    for case in args.cases:
        vehicle = vehicle_of(case, args.sets)
        analysis = vehicle.analysis
        with threadpool_limits(1):
            modes = free_free_modes(
                vehicle.structure, analysis.bending_modes, analysis.torsion_modes
            )
            fins = run_fins(vehicle)
            envelope_analysis(vehicle, modes, fins=fins)  # warm-up
            best = {"shared": float("inf"), "alone": float("inf")}
            results: dict[str, Any] = {}
            stats: dict[str, Counter[str]] = {"shared": Counter(), "alone": Counter()}
            for _ in range(args.repeats):
                for mode in ("alone", "shared"):
                    stats[mode].clear()
                    with counted(stats[mode]), alone() if mode == "alone" else _nothing():
                        start = time.process_time()
                        envelope = envelope_analysis(vehicle, modes, fins=fins)
                        best[mode] = min(best[mode], time.process_time() - start)
                    results[mode] = envelope.to_list()
        same = results["shared"] == results["alone"]
        print(
            f"{case}: envelope {best['alone']:.3f} s alone, {best['shared']:.3f} s shared "
            f"({best['shared'] / best['alone']:.2f}); envelopes equal: {same}"
        )
        for mode in ("alone", "shared"):
            print(f"  {mode:<7}" + ", ".join(f"{k} {v}" for k, v in sorted(stats[mode].items())))
    print(f"load average {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f}")


@contextmanager
def _nothing() -> Iterator[None]:
    yield


if __name__ == "__main__":
    main()

"""Benchmark: the garbage collector's share of ``servoelastic run``: as the command sets
the collector, with Python's settings, and with it paused while the command and the case
load.

Prints (no assertions, not a test), for ``--repeats`` rounds of child processes running
``servoelastic run --quiet`` on the bundled example (the modes in turn, their order
rotated each round):

- ``command``: the collections made (``gc.callbacks``; full ones apart), their CPU time and
  the process's, with the thresholds the command sets
  (:func:`servoelastic.cli.entry.fewer_full_collections`) and what is alive at exit frozen
  (:func:`servoelastic.cli.entry.freeze_at_exit`); then the CPU of the process's exit
  (the process's CPU from ``getrusage`` less what it had used when the command returned:
  the :mod:`atexit` handlers and the interpreter's final collections and teardown, which
  ``gc.callbacks`` does not see);
- ``default``: the same with Python's settings (those two calls made no-ops);
- ``paused``: Python's thresholds, the automatic collections off while the ``run``
  command's module is imported and the case is loaded, and everything alive then frozen
  (``gc.freeze``) before the pipeline starts, the collector back on (the experiment of
  docs/performance.md, "Sixth pass"; not what ``servoelastic run`` does).

Each mode's line is followed by where the full collections of its first run ran (the
innermost function of the package on the stack; those of ``plot.render._render_here`` are
its own, one after each figure) and their CPU.

Run: ``python benchmarks/bench_gc.py [--repeats N] [--plain]`` (``--plain``: the command's
and Python's thresholds only).
"""

from __future__ import annotations

import argparse
import json
import resource
import statistics
import subprocess
import sys
import tempfile

CHILD = """
import gc, json, runpy, sys, time
made, full, spent, start, where = [0], [0], [0.0], [0.0], []

def caller():
    # the innermost frame of the package that was running: "module:function"
    try:
        frame = sys._getframe(2)
    except ValueError:  # a collection with no Python caller
        return "?"
    while frame is not None:
        name = frame.f_globals.get("__name__", "")
        if name.startswith("servoelastic"):
            return f"{name}:{frame.f_code.co_name}"
        frame = frame.f_back
    return "?"

def timed(phase, info):
    if phase == "start":
        start[0] = time.process_time()
    else:
        made[0] += 1
        spent[0] += time.process_time() - start[0]
        if info["generation"] == 2:
            full[0] += 1
            where.append([caller(), time.process_time() - start[0]])

gc.callbacks.append(timed)
if sys.argv[1] in ("default", "paused"):
    try:
        import servoelastic.cli.entry as entry
    except ImportError:  # an older tree
        pass
    else:
        if hasattr(entry, "fewer_full_collections"):
            entry.fewer_full_collections = lambda: False
        if hasattr(entry, "freeze_at_exit"):
            entry.freeze_at_exit = lambda: None
if sys.argv[1] == "paused":
    gc.disable()
    import servoelastic.job.pipeline as pipeline

    real = pipeline.run_pipeline

    def frozen_first(*args, **kwargs):
        gc.freeze()
        gc.enable()
        return real(*args, **kwargs)

    pipeline.run_pipeline = frozen_first
sys.argv = ["servoelastic", "run", "--quiet", "--out", sys.argv[2]]
try:
    runpy.run_module("servoelastic", run_name="__main__")
except SystemExit:
    pass
gc.callbacks.remove(timed)
alive = len(gc.get_objects())
print(json.dumps([made[0], full[0], spent[0], time.process_time(), where, alive]), file=sys.stderr)
"""


Sample = tuple[int, int, float, float, list[list[object]], int, float]


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def sample(mode: str) -> Sample:
    """Collections, the full ones, their CPU (s) and the process's CPU (s) until the
    command returned, of one run in ``mode``; where each full collection ran (the innermost
    function of the package on the stack, and its CPU, s), the objects the collector tracks
    at the end, and the CPU (s) of the process's exit after that."""
    with tempfile.TemporaryDirectory() as tmp:
        before = _children_cpu()
        out = subprocess.run(
            [sys.executable, "-c", CHILD, mode, tmp + "/out"],
            capture_output=True,
            text=True,
            check=True,
        )
        whole = _children_cpu() - before
    made, full, spent, cpu, where, alive = json.loads(out.stderr.strip().splitlines()[-1])
    return int(made), int(full), float(spent), float(cpu), where, int(alive), whole - cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--plain", action="store_true", help="no paused mode")
    args = parser.parse_args()
    modes = ["command", "default"] if args.plain else ["command", "default", "paused"]
    runs: dict[str, list[Sample]] = {mode: [] for mode in modes}
    for i in range(args.repeats):
        for mode in modes[i % len(modes) :] + modes[: i % len(modes)]:
            runs[mode].append(sample(mode))
    for mode, values in runs.items():
        made = statistics.median(v[0] for v in values)
        full = statistics.median(v[1] for v in values)
        spent = statistics.median(v[2] for v in values)
        cpu = [v[3] for v in values]
        exits = [v[6] for v in values]
        print(
            f"{mode:8s}: {made:.0f} collections ({full:.0f} full), {spent:.3f} s CPU in them "
            f"(median); the run {statistics.median(cpu):.2f} s CPU median, "
            f"{' '.join(f'{c:.2f}' for c in cpu)}; {values[0][5]} objects tracked at the end; "
            f"exit {statistics.median(exits):.3f} s CPU median, "
            f"{' '.join(f'{e:.3f}' for e in exits)}"
        )
        by_caller: dict[str, list[float]] = {}
        for name, cpu_in in values[0][4]:  # in the order they ran
            by_caller.setdefault(str(name), []).append(float(cpu_in))  # type: ignore[arg-type]
        print(
            f"  full collections of its first run: {len(values[0][4])}; "
            + "; ".join(
                f"{name} {len(times)} ({sum(times):.3f} s)" for name, times in by_caller.items()
            )
        )


if __name__ == "__main__":
    main()

"""Benchmark: the garbage collector's share of ``servoelastic run``, and what pausing it
while the command and the case load would save.

Prints (no assertions, not a test), for ``--repeats`` alternating pairs of child processes
running ``servoelastic run --quiet`` on the bundled example:

- ``as it is``: the collections made (``gc.callbacks``), their CPU time and the process's;
- ``paused``: the same with the automatic collections off while the ``run`` command's
  module is imported and the case is loaded, and everything alive then frozen
  (``gc.freeze``) before the pipeline starts, the collector back on (the experiment of
  docs/performance.md, "Sixth pass"; not what ``servoelastic run`` does).

Run: ``python benchmarks/bench_gc.py [--repeats N]``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile

CHILD = """
import gc, json, runpy, sys, time
made, spent, start = [0], [0.0], [0.0]

def timed(phase, info):
    if phase == "start":
        start[0] = time.process_time()
    else:
        made[0] += 1
        spent[0] += time.process_time() - start[0]

gc.callbacks.append(timed)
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
print(json.dumps([made[0], spent[0], time.process_time()]), file=sys.stderr)
"""


def sample(mode: str) -> tuple[int, float, float]:
    """Collections, their CPU (s) and the process's CPU (s) of one run in ``mode``."""
    with tempfile.TemporaryDirectory() as tmp:
        out = subprocess.run(
            [sys.executable, "-c", CHILD, mode, tmp + "/out"],
            capture_output=True,
            text=True,
            check=True,
        )
    made, spent, cpu = json.loads(out.stderr.strip().splitlines()[-1])
    return int(made), float(spent), float(cpu)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    runs: dict[str, list[tuple[int, float, float]]] = {"as it is": [], "paused": []}
    for i in range(args.repeats):
        for mode in ("as it is", "paused") if i % 2 == 0 else ("paused", "as it is"):
            runs[mode].append(sample("paused" if mode == "paused" else "plain"))
    for mode, values in runs.items():
        made = statistics.median(v[0] for v in values)
        spent = statistics.median(v[1] for v in values)
        cpu = [v[2] for v in values]
        print(
            f"{mode:9s}: {made:.0f} collections, {spent:.3f} s CPU in them (median); "
            f"the run {statistics.median(cpu):.2f} s CPU median, "
            f"{' '.join(f'{c:.2f}' for c in cpu)}"
        )


if __name__ == "__main__":
    main()

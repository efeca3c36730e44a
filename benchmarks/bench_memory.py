"""Benchmark: peak memory (RSS) of ``servoelastic run`` on a large case.

Prints (no assertions, not a test) the peak resident set size of the main job,
``python -m servoelastic run --no-plots`` on the bundled example with 30 bending modes and a
6,401-point dynamic-pressure grid (issue 16: below 250 MB), read as ``ru_maxrss`` of
``RUSAGE_CHILDREN`` (the largest of the waited-for children: the main job here, since
``--no-plots`` starts no figure workers), with its CPU and wall time.

Run: ``python benchmarks/bench_memory.py [--modes N] [--points N]``.
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--modes", type=int, default=30)
    parser.add_argument("--points", type=int, default=6401)
    args = parser.parse_args()
    env = dict(os.environ)
    src = str(Path(__file__).resolve().parents[1] / "src")
    env["PYTHONPATH"] = src + os.pathsep + env.get("PYTHONPATH", "")
    with tempfile.TemporaryDirectory() as tmp:
        command = [
            sys.executable,
            "-m",
            "servoelastic",
            "run",
            "--quiet",
            "--no-plots",
            "--out",
            str(Path(tmp) / "out"),
            "--set",
            f"analysis.bending_modes={args.modes}",
            "--set",
            f"analysis.dynamic_pressure.points={args.points}",
        ]
        start = time.perf_counter()
        subprocess.run(command, check=True, env=env, stdout=subprocess.DEVNULL)
        wall = time.perf_counter() - start
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    peak_mb = usage.ru_maxrss / 1024  # Linux: kilobytes
    print(f"load average: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print(
        f"run --no-plots, {args.modes} bending modes, {args.points} points: peak RSS "
        f"{peak_mb:.0f} MB (target < 250 MB), CPU {usage.ru_utime + usage.ru_stime:.1f} s, "
        f"wall {wall:.1f} s"
    )


if __name__ == "__main__":
    main()

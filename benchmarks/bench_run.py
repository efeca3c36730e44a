"""Benchmark: CPU time of ``servoelastic run`` on the bundled example, against a reference workload.

Prints (no assertions, not a test):

- the CPU time (user + system, s) of ``python -m servoelastic run --out DIR`` run as a
  child process (``--no-plots`` too, when the command has it);
- the CPU time of a fixed reference workload measured in the same run: ``np.linalg.eigvals``
  on a seeded random (20 000, 18, 18) stack with BLAS limited to one thread;
- their ratio, the machine-independent figure: on a loaded or slower machine both grow
  together, so the ratio moves much less than either time.

Run: ``python benchmarks/bench_run.py [--repeats N]`` (best of N, default 2).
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

import numpy as np
from threadpoolctl import threadpool_limits

REFERENCE_STACK = (20_000, 18, 18)


def reference_cpu() -> float:
    """CPU time (s) of the fixed reference workload, BLAS on one thread."""
    rng = np.random.default_rng(0)
    stack = rng.standard_normal(REFERENCE_STACK)
    with threadpool_limits(1):
        start = time.process_time()
        np.linalg.eigvals(stack)
        return time.process_time() - start


def child_cpu(args: list[str]) -> float:
    """CPU time (s, user + system) of ``python -m servoelastic ARGS`` as a child process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    env = dict(os.environ)
    src = str(Path(__file__).resolve().parents[1] / "src")
    env["PYTHONPATH"] = src + os.pathsep + env.get("PYTHONPATH", "")
    subprocess.run(
        [sys.executable, "-m", "servoelastic", *args],
        check=True,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def has_no_plots() -> bool:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(Path(__file__).resolve().parents[1] / "src")
    out = subprocess.run(
        [sys.executable, "-m", "servoelastic", "run", "--help"],
        capture_output=True,
        text=True,
        env=env,
    )
    return "--no-plots" in out.stdout


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=2)
    repeats = parser.parse_args().repeats
    variants = [("run", [])]
    if has_no_plots():
        variants.append(("run --no-plots", ["--no-plots"]))
    ref = min(reference_cpu() for _ in range(repeats))
    print(f"reference workload (eigvals of a {REFERENCE_STACK} stack): {ref:.2f} s CPU")
    for name, extra in variants:
        best = np.inf
        for _ in range(repeats):
            with tempfile.TemporaryDirectory() as tmp:
                best = min(best, child_cpu(["run", "--out", str(Path(tmp) / "out"), *extra]))
        print(f"servoelastic {name}: {best:.2f} s CPU, ratio to reference {best / ref:.2f}")


if __name__ == "__main__":
    main()

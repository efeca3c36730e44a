"""Benchmark: CPU time of ``servoelastic run`` on the bundled example, against a reference workload.

Prints (no assertions, not a test):

- the CPU time (user + system, s) of ``python -m servoelastic run --out DIR`` run as a
  child process (``--no-plots`` and ``--plot-workers 2`` too, when the command has them),
  of the whole process tree:
  this script makes itself the "child subreaper" (Linux ``prctl``), so the figure workers
  and their ``forkserver``, which outlive or are not waited for by the main process, are
  reparented here and reaped, and their CPU lands in ``RUSAGE_CHILDREN`` too;
- the wall time of the same run;
- the CPU time of a fixed reference workload measured in the same run: ``np.linalg.eigvals``
  on a seeded random (20 000, 18, 18) stack with BLAS limited to one thread;
- their ratio, the machine-independent figure: on a loaded or slower machine both grow
  together, so the ratio moves much less than either time.

Run: ``python benchmarks/bench_run.py [--repeats N]`` (best of N, default 2; the CPU and wall
times are the best of N each, not necessarily of the same run).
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


def become_subreaper() -> bool:
    """Adopt orphaned descendants (Linux ``PR_SET_CHILD_SUBREAPER``); False elsewhere."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(36, 1, 0, 0, 0) == 0  # PR_SET_CHILD_SUBREAPER = 36
    except (OSError, AttributeError):
        return False


def reap_orphans() -> None:
    """Wait for every adopted descendant still running (so its CPU time is counted)."""
    while True:
        try:
            os.waitpid(-1, 0)
        except ChildProcessError:
            return


def child_cpu(args: list[str]) -> tuple[float, float]:
    """CPU time (s, user + system, whole process tree) and wall time (s) of
    ``python -m servoelastic ARGS`` as a child process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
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
    wall = time.perf_counter() - start
    reap_orphans()
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), wall


def run_options() -> str:
    """The help text of ``servoelastic run`` (which options this tree has)."""
    env = dict(os.environ)
    env["PYTHONPATH"] = str(Path(__file__).resolve().parents[1] / "src")
    out = subprocess.run(
        [sys.executable, "-m", "servoelastic", "run", "--help"],
        capture_output=True,
        text=True,
        env=env,
    )
    return out.stdout


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=2)
    repeats = parser.parse_args().repeats
    variants = [("run", [])]
    options = run_options()
    if "--no-plots" in options:
        variants.append(("run --no-plots", ["--no-plots"]))
    if "--plot-workers" in options:
        variants.append(("run --plot-workers 2", ["--plot-workers", "2"]))
    if not become_subreaper():
        print("note: not a subreaper; CPU of processes the run does not wait for is missed")
    ref = min(reference_cpu() for _ in range(repeats))
    print(f"reference workload (eigvals of a {REFERENCE_STACK} stack): {ref:.2f} s CPU")
    print(f"load average: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    for name, extra in variants:
        best, fastest = np.inf, np.inf
        for _ in range(repeats):
            with tempfile.TemporaryDirectory() as tmp:
                cpu, wall = child_cpu(["run", "--out", str(Path(tmp) / "out"), *extra])
            best, fastest = min(best, cpu), min(fastest, wall)
        print(
            f"servoelastic {name}: {best:.2f} s CPU (process tree), ratio to reference "
            f"{best / ref:.2f}; wall {fastest:.2f} s"
        )


if __name__ == "__main__":
    main()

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

With ``--spin`` (on by default; ``--no-spin`` skips it) also ``run --no-plots --set
flight.roll_rate=20`` (a spinning vehicle: the coupled pitch-yaw channel) against the plain
``run --no-plots``, in pairs run back to back (:func:`spin`): its CPU over the plain run's
(issue 28's goal: at most 2; the median of the pairs' ratios) and its wall time over its
own CPU (goal: at most 1.5; on a loaded machine the wall time grows with the load, so read
it with the load average and the voluntary context switches, the times the process waited
rather than was preempted).

Each figure with a goal is also printed as one ``BENCHMARK-RESULT`` line for ``run_all.py``.

Run: ``python benchmarks/bench_run.py [--repeats N]`` (best of N, default 2; the CPU and wall
times are the best of N each, not necessarily of the same run; the spinning case's pairs:
at least ``SPIN_PAIRS``).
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

from bench_result import emit

REFERENCE_STACK = (20_000, 18, 18)

#: The BLAS thread-count variables a child runs without (those of
#: ``servoelastic.cli.entry.BLAS_THREAD_VARIABLES``, written out so that this script does
#: not import the package it measures).
BLAS_VARIABLES = ("OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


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


def run_usage(options: list[str], blas_threads: int | None = None) -> tuple[float, float, int]:
    """:func:`child_usage` of ``servoelastic run --out DIR OPTIONS``, ``DIR`` in a fresh
    temporary directory removed afterwards."""
    with tempfile.TemporaryDirectory() as tmp:
        return child_usage(["run", "--out", str(Path(tmp) / "out"), *options], blas_threads)


def child_usage(
    args: list[str], blas_threads: int | None = None, module: str = "servoelastic"
) -> tuple[float, float, int]:
    """CPU time (s, user + system, whole process tree), wall time (s) and the voluntary
    context switches of the process tree (each a wait: for I/O, a lock, a child;
    preemption by other work is involuntary) of ``python -m servoelastic ARGS`` as a
    child process.

    ``blas_threads`` sets ``OPENBLAS_NUM_THREADS`` for the child; ``None`` leaves every
    BLAS thread variable unset (the command's own default). ``module`` is run with
    ``python -m``, or, when it has a space, as ``python -c``'s code."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    env = {k: v for k, v in os.environ.items() if k not in BLAS_VARIABLES}
    if blas_threads is not None:
        env["OPENBLAS_NUM_THREADS"] = str(blas_threads)
    src = str(Path(__file__).resolve().parents[1] / "src")
    env["PYTHONPATH"] = src + os.pathsep + env.get("PYTHONPATH", "")
    command = ["-c", module] if " " in module else ["-m", module, *args]
    subprocess.run(
        [sys.executable, *command],
        check=True,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    wall = time.perf_counter() - start
    reap_orphans()
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, wall, after.ru_nvcsw - before.ru_nvcsw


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
    parser.add_argument("--spin", action=argparse.BooleanOptionalAction, default=True)
    parser.add_argument(
        "--blas",
        action="store_true",
        help="only the BLAS threads' figure: numpy's and scipy's import and `run --no-plots` "
        "with OPENBLAS_NUM_THREADS at the CPU count against the command's default (one)",
    )
    parser.add_argument(
        "--bracketed",
        type=int,
        default=0,
        metavar="N",
        help="only N rounds of the reference, the run with figures and the reference again: "
        "each run's ratio to the mean of the two references around it (the spread of the "
        "ratio when the machine's speed drifts; not the goal's figure)",
    )
    parsed = parser.parse_args()
    if parsed.blas:
        blas(max(parsed.repeats, BLAS_PAIRS))
        return
    if parsed.bracketed:
        bracketed(parsed.bracketed)
        return
    repeats = parsed.repeats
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
    cpus = {}
    for name, extra in variants:
        best, fastest = np.inf, np.inf
        for _ in range(repeats):
            cpu, wall, _ = run_usage(extra)
            best, fastest = min(best, cpu), min(fastest, wall)
        cpus[name] = best
        print(
            f"servoelastic {name}: {best:.2f} s CPU (process tree), ratio to reference "
            f"{best / ref:.2f}; wall {fastest:.2f} s"
        )
    emit("run_cpu_ratio", cpus["run"] / ref, "x reference", 3.0, "run with figures, CPU")
    if "run --no-plots" in cpus:
        emit("run_no_plots_cpu_ratio", cpus["run --no-plots"] / ref, "x reference", None)
    if parsed.spin and "run --no-plots" in cpus:
        spin(repeats)


def bracketed(rounds: int) -> None:
    """The run with figures between two references, ``rounds`` times: each round's
    references (s CPU), the run's CPU (s) and its ratio to their mean, then the ratios'
    median and range. The goal's figure (``run_cpu_ratio``) stays the fastest run over
    the fastest reference; this shows how far one reading can move on this machine."""
    print(f"load average: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    ratios = []
    for i in range(rounds):
        before = reference_cpu()
        cpu = run_usage([])[0]
        after = reference_cpu()
        ratios.append(cpu / (0.5 * (before + after)))
        print(
            f"round {i + 1}: reference {before:.2f} s, run {cpu:.2f} s, reference {after:.2f} s;"
            f" ratio {ratios[-1]:.2f}"
        )
    print(
        f"run with figures over the references around it: median {np.median(ratios):.2f} x, "
        f"{min(ratios):.2f} to {max(ratios):.2f} x over {rounds} rounds; load average "
        f"{os.getloadavg()[0]:.2f}"
    )


#: Pairs of :func:`blas`, at least.
BLAS_PAIRS = 4


def blas(pairs: int) -> None:
    """What the command's one BLAS thread saves (:func:`servoelastic.cli.entry.
    one_blas_thread_by_default`): in pairs, back to back, the CPU of ``import numpy,
    scipy.linalg`` and of ``run --no-plots`` with ``OPENBLAS_NUM_THREADS`` at the CPU count
    (OpenBLAS's own default: a pool of that many threads, started at import) and with the
    variable unset (the command sets it to one; the bare import gets OpenBLAS's default,
    so it is run with one explicitly). The medians and each pair's difference."""
    threads = os.cpu_count() or 1
    print(f"load average: {' '.join(f'{x:.2f}' for x in os.getloadavg())}; {threads} CPUs")
    imports: tuple[list[float], list[float]] = ([], [])
    runs: tuple[list[float], list[float]] = ([], [])
    code = "import numpy, scipy.linalg"
    for _ in range(pairs):
        imports[0].append(child_usage([], threads, code)[0])
        imports[1].append(child_usage([], 1, code)[0])
        for many_or_one, count in ((runs[0], threads), (runs[1], None)):
            many_or_one.append(run_usage(["--no-plots"], count)[0])
    for what, (many, one) in (("import numpy, scipy.linalg", imports), ("run --no-plots", runs)):
        print(
            f"{what}: {threads} BLAS threads {np.median(many):.3f} s CPU, one "
            f"{np.median(one):.3f} s (medians of {pairs} pairs; the differences "
            f"{', '.join(f'{a - b:.3f}' for a, b in zip(many, one, strict=True))} s)"
        )


#: Pairs (the plain run, then the spinning one) of :func:`spin`, at least.
SPIN_PAIRS = 3


def spin(repeats: int) -> None:
    """A spinning case's CPU against the plain run's, and its wall time against its CPU.

    Measured in pairs, the plain ``run --no-plots`` and the spinning one back to back
    (``max(repeats, SPIN_PAIRS)`` pairs), so that the machine's speed, which drifts from
    minute to minute on a shared machine, is nearly the same for both runs of a pair: the
    figure is the median of the pairs' ratios (also printed: each pair's, and the fastest
    spinning run over the fastest plain one)."""
    plains, spins, ratios, walls, waits = [], [], [], [], 0
    for _ in range(max(repeats, SPIN_PAIRS)):
        plain = run_usage(["--no-plots"])[0]
        cpu, wall, waits = run_usage(["--no-plots", "--set", "flight.roll_rate=20"])
        plains.append(plain)
        spins.append(cpu)
        ratios.append(cpu / plain)
        walls.append(wall / cpu)
    ratio, wall_ratio = float(np.median(ratios)), float(np.median(walls))
    print(
        f"servoelastic run --no-plots --set flight.roll_rate=20: {min(spins):.2f} s CPU "
        f"(fastest), the plain run {min(plains):.2f} s; {ratio:.2f} x the plain run's, the "
        f"median of {len(ratios)} pairs ({', '.join(f'{r:.2f}' for r in ratios)}; fastest "
        f"over fastest {min(spins) / min(plains):.2f}) (goal <= 2); wall / CPU "
        f"{wall_ratio:.2f} (median; goal <= 1.5), {waits} voluntary context switches; load "
        f"average {os.getloadavg()[0]:.2f}"
    )
    emit("spin_cpu_over_plain", ratio, "x plain run", 2.0, "spinning case, CPU")
    emit("spin_wall_over_cpu", wall_ratio, "x its CPU", 1.5, "spinning case, wall time")


if __name__ == "__main__":
    main()

"""Benchmark: two source trees back to back, alternately (a change against its parent).

Prints (no assertions, not a test) the CPU time of N samples of each tree, taken
alternately (A B, B A, A B, ...) so that a load that drifts while they run falls on both,
with each tree's median and minimum and the ratios B / A. A sample is a fresh interpreter
with ``PYTHONPATH`` set to the tree's ``src``:

- ``figures``: the bundled example's figures as ``report.output.write_plots`` draws them,
  matplotlib's import included: the pipeline runs first (not timed), then
  ``plot.render.render_all`` of ``report.output.figure_jobs`` into a scratch directory;
- ``run``: ``python -m servoelastic run --out DIR [ARGS]`` (CPU of the child, as
  ``bench_run.py`` counts it without the subreaper; ``--no-plots`` draws no workers);
- ``import``: matplotlib's import as ``servoelastic run`` makes it before its figures
  (``plot.mpl_import.import_for_drawing``, or the plain import on a tree without it), after
  numpy's (which ``run`` has imported by then).

Make the parent's tree with ``git archive COMMIT src | tar -x -C DIR``.

Run: ``python benchmarks/bench_pair.py figures|import SRC_A SRC_B [--pairs N]`` or
``python benchmarks/bench_pair.py run SRC_A SRC_B [--pairs N] [--run-args="--no-plots"]``.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile

FIGURES = """
import sys, tempfile, time
from servoelastic.case.load import load_case
from servoelastic.job.pipeline import run_pipeline
from servoelastic.report.output import figure_jobs
jobs = figure_jobs(run_pipeline(load_case(None, [])))
start = time.process_time()
from servoelastic.plot.render import render_all
render_all(jobs, tempfile.mkdtemp())
print(time.process_time() - start)
"""

IMPORT = """
import time
import numpy
start = time.process_time()
try:
    from servoelastic.plot.mpl_import import import_for_drawing
except ImportError:  # an older tree
    import matplotlib.figure, matplotlib.backends.backend_agg, matplotlib.ticker, matplotlib.legend
else:
    import_for_drawing()
print(time.process_time() - start)
"""


def figures_cpu(src: str, snippet: str = FIGURES) -> float:
    """CPU (s) of matplotlib's import and every figure of the bundled run, tree ``src``
    (or of another ``snippet`` that prints its CPU last)."""
    out = subprocess.run(
        [sys.executable, "-c", snippet],
        env=dict(os.environ, PYTHONPATH=src),
        capture_output=True,
        text=True,
        check=True,
    )
    return float(out.stdout.split()[-1])


def run_cpu(src: str, extra: list[str]) -> float:
    """CPU (s, user + system) of ``servoelastic run`` on the bundled example, tree ``src``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(
            [sys.executable, "-m", "servoelastic", "run", "--out", tmp + "/out", *extra],
            env=dict(os.environ, PYTHONPATH=src),
            check=True,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("what", choices=["figures", "run", "import"])
    parser.add_argument("a", help="tree A's src directory (the parent)")
    parser.add_argument("b", help="tree B's src directory (the change)")
    parser.add_argument("--pairs", type=int, default=6)
    parser.add_argument("--run-args", default="", help='arguments of run, e.g. "--no-plots"')
    args = parser.parse_args()
    samples: dict[str, list[float]] = {args.a: [], args.b: []}
    loads = []
    extra = args.run_args.split()
    for i in range(args.pairs):
        for src in (args.a, args.b) if i % 2 == 0 else (args.b, args.a):
            if args.what == "run":
                cpu = run_cpu(src, extra)
            else:
                cpu = figures_cpu(src, FIGURES if args.what == "figures" else IMPORT)
            samples[src].append(cpu)
            loads.append(os.getloadavg()[0])
    print(f"{args.what}, {args.pairs} pairs, load average {min(loads):.1f}-{max(loads):.1f}")
    for name, src in (("A", args.a), ("B", args.b)):
        values = samples[src]
        print(
            f"{name} {src}: median {statistics.median(values):.3f} s, min {min(values):.3f} s;"
            f" {' '.join(f'{v:.2f}' for v in values)}"
        )
    a, b = samples[args.a], samples[args.b]
    print(
        f"B / A: median {statistics.median(b) / statistics.median(a):.3f},"
        f" min {min(b) / min(a):.3f}"
    )


if __name__ == "__main__":
    main()

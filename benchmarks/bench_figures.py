"""Benchmark: CPU time of each figure ``servoelastic run`` draws, and of matplotlib's import.

Prints (no assertions, not a test), for the bundled example (or ``--example boost``):

- the CPU time (s) of importing ``matplotlib.figure`` and the Agg backend in a fresh
  interpreter (a child process, so this process's own imports do not hide it), and of
  the pyplot import for comparison;
- per figure job of the run, the CPU time of its first render in this process (``cold``:
  what ``servoelastic run`` pays, the first figure also the font cache and the plot
  modules' imports), then (``servoelastic.report.output.figure_jobs``), best of
  ``--repeats``: building the figure (the plot function), drawing it (``canvas.draw``),
  writing the PNG (``draw``: the save less the PNG encoding; ``png``: the drawn canvas
  encoded once more with the options ``render`` uses, compression only), the
  PNG's size, and the number of artists (lines, collections, texts) it holds;
- the total over the figures, and the same total through :func:`plot.render.render`
  (the path ``servoelastic run`` takes: build and save in one call).

The pipeline runs once before the timings (not timed). The breakdown is of a warm process
(text layouts cached by matplotlib), so its sum is below the cold pass.

Run: ``python benchmarks/bench_figures.py [--repeats N] [--example boost]``.
"""

from __future__ import annotations

import argparse
import importlib
import io
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

IMPORT_SNIPPET = """
import time
start = time.process_time()
import {modules}
print(time.process_time() - start)
"""


def import_cpu(modules: str, env: dict[str, str]) -> float:
    """CPU time (s) of ``import MODULES`` in a fresh interpreter (after numpy)."""
    out = subprocess.run(
        [sys.executable, "-c", "import numpy\n" + IMPORT_SNIPPET.format(modules=modules)],
        capture_output=True,
        text=True,
        check=True,
        env=env,
    )
    return float(out.stdout.strip().splitlines()[-1])


def artist_count(figure: object) -> tuple[int, int, int]:
    """Lines, collections and texts over every axes of ``figure``."""
    axes = figure.axes  # type: ignore[attr-defined]
    lines = sum(len(ax.lines) for ax in axes)
    collections = sum(len(ax.collections) for ax in axes)
    texts = sum(len(ax.texts) for ax in axes)
    return lines, collections, texts


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--example", default=None, help="bundled example name (default: main)")
    args = parser.parse_args()
    env = dict(os.environ)
    src = str(Path(__file__).resolve().parents[1] / "src")
    env["PYTHONPATH"] = src + os.pathsep + env.get("PYTHONPATH", "")
    sys.path.insert(0, src)

    print(f"load average: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    agg = min(
        import_cpu("matplotlib.figure, matplotlib.backends.backend_agg", env)
        for _ in range(args.repeats)
    )
    pyplot = min(import_cpu("matplotlib.pyplot", env) for _ in range(args.repeats))
    print(f"import matplotlib.figure + backend_agg: {agg:.3f} s CPU (fresh interpreter)")
    print(f"import matplotlib.pyplot (for comparison): {pyplot:.3f} s CPU")

    from matplotlib import image, rc_context

    from servoelastic.case.load import load_case
    from servoelastic.pipeline import run_pipeline
    from servoelastic.plot import render as render_module
    from servoelastic.plot.render import render

    rc_params = dict(getattr(render_module, "RC_PARAMS", {}))
    png_options = {"format": "png", **getattr(render_module, "PNG_OPTIONS", {})}
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    def save(figure: object, path: Path) -> None:
        saver = getattr(render_module, "save", None)
        if saver is None:  # before the PNG options: savefig at the default compression
            FigureCanvasAgg(figure)  # kept after savefig, for the encoding below
            figure.savefig(path, dpi=render_module.DPI)  # type: ignore[attr-defined]
        else:
            saver(figure, path)

    from servoelastic.report.output import figure_jobs

    overrides: list[str] = []
    if args.example is None:
        vehicle = load_case(None, overrides)
    else:
        from servoelastic.case.load import bundled_case_path

        vehicle = load_case(bundled_case_path(args.example), overrides)
    jobs = figure_jobs(run_pipeline(vehicle))

    with tempfile.TemporaryDirectory() as tmp:
        cold: dict[str, float] = {}
        for job in jobs:  # first pass, as in a run: fonts, caches, the plot modules' imports
            start = time.process_time()
            render(job, tmp)
            cold[job.file] = time.process_time() - start
        print(f"first (cold) pass of the {len(jobs)} figures: {sum(cold.values()):.3f} s CPU\n")
        header = (
            f"{'figure':32s} {'cold':>7s} {'build':>7s} {'draw':>7s} {'png':>7s} {'total':>7s}"
            f" {'kB':>6s} {'lines':>5s} {'coll':>4s} {'text':>4s}"
        )
        print(header)
        print("-" * len(header))
        sums = [0.0, 0.0, 0.0]
        for job in jobs:
            module, name = job.builder.split(":")
            builder = getattr(importlib.import_module(module), name)
            best = [float("inf")] * 3
            path = Path(tmp) / job.file
            for _ in range(args.repeats):
                with rc_context(rc_params):  # as render() draws
                    t0 = time.process_time()
                    figure = builder(*job.args, **dict(job.kwargs))
                    t1 = time.process_time()
                    save(figure, path)  # one draw, then the PNG
                    t2 = time.process_time()
                # the PNG alone: the drawn canvas encoded again, as render() encodes it
                image.imsave(io.BytesIO(), figure.canvas.buffer_rgba(), **png_options)
                t3 = time.process_time()
                encode = t3 - t2
                best = [min(best[0], t1 - t0), min(best[1], t2 - t1 - encode), min(best[2], encode)]
            lines, collections, texts = artist_count(figure)
            size = path.stat().st_size / 1024
            sums = [s + b for s, b in zip(sums, best, strict=True)]
            print(
                f"{job.file:32s} {cold[job.file]:7.3f} "
                + " ".join(f"{b:7.3f}" for b in (*best, sum(best)))
                + f" {size:6.0f} {lines:5d} {collections:4d} {texts:4d}"
            )
        print("-" * len(header))
        print(
            f"{'sum':32s} {sum(cold.values()):7.3f} "
            + " ".join(f"{b:7.3f}" for b in (*sums, sum(sums)))
        )
        best_total = float("inf")
        for _ in range(args.repeats):
            start = time.process_time()
            for job in jobs:
                render(job, tmp)
            best_total = min(best_total, time.process_time() - start)
        print(f"\nall {len(jobs)} figures through plot.render.render: {best_total:.3f} s CPU")


if __name__ == "__main__":
    main()

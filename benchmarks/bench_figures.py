"""Benchmark: CPU time of each figure ``servoelastic run`` draws, and of matplotlib's import.

Prints (no assertions, not a test), for the bundled example (or ``--example boost``):

- the CPU time (s) of importing ``matplotlib.figure`` and the Agg backend in a fresh
  interpreter (a child process, so this process's own imports do not hide it), of the
  pyplot import for comparison, and of ``plot.mpl_import.import_for_drawing`` (the same
  modules without the artists' docstring tables, as ``servoelastic run`` imports them)
  where the tree has it;
- the CPU time of ``report.output.write_plots`` inside a real ``servoelastic run --quiet``
  of the bundled example (child process; matplotlib's import, every figure and the
  in-process ``render_all`` with its garbage-collector freeze), best of ``--repeats``;
  on trees whose ``run`` imports matplotlib first (``plot.mpl_import``), that import is
  added in;
- per figure job of the run (``servoelastic.report.output.figure_jobs``): the CPU time of
  its first render in this process (``cold``: what ``servoelastic run`` pays; the first
  figure also the font cache and the plot modules' imports), then, best of ``--repeats``,
  building the figure (``build``: the plot function), drawing it (``draw``: the save less
  the PNG encoding) and encoding the PNG (``png``: the drawn canvas encoded once more as
  ``render`` encodes it: ``plot.png.encode_png``, or Pillow on older trees), the PNG's size
  and its lines, collections and texts;
- the full garbage collections during the cold pass and their CPU time (with the objects
  alive before it frozen, as ``render_all`` does, on trees that do);
- the sums, and all the figures once more through :func:`plot.render.render` (build and
  save in one call, as a run does);
- on trees that keep them (``plot.draw_once.BOX_METHODS``), the legend boxes' extents
  matplotlib computes in one more pass with the boxes kept and with none kept, and the
  CPU of each pass;
- where the drawing goes: one more warm pass with matplotlib's text drawing and measuring
  (and the cached-text canvas's, ``plot.agg_text``, where the tree has it), tick update,
  creation and drawing, legend creation, drawing and its ``loc="best"`` search, axes
  creation and line drawing timed (:data:`PARTS`; the shares overlap).

Old trees (before ``plot.render.save``) are measured too: ``savefig`` at the default PNG
compression, so the script can compare a ``git archive`` of an earlier commit.

The pipeline runs once before the timings (not timed). The breakdown is of a warm process
(text layouts cached by matplotlib), so its sum is below the cold pass.

Run: ``python benchmarks/bench_figures.py [--repeats N] [--example boost]``.
"""

from __future__ import annotations

import argparse
import functools
import gc
import importlib
import io
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

RUN_SNIPPET = """
import runpy, sys, time
import servoelastic.report.output as output

real = output.write_plots
spent = [0.0]  # matplotlib's import where the command does it first (plot.mpl_import)

try:
    import servoelastic.plot.mpl_import as mpl_import
except ImportError:  # an older tree
    mpl_import = None
else:
    real_import = mpl_import.import_for_drawing

    def timed_import():
        start = time.process_time()
        try:
            return real_import()
        finally:
            spent[0] += time.process_time() - start

    mpl_import.import_for_drawing = timed_import


def timed(result, directory, *workers):
    start = time.process_time()
    names = real(result, directory, *workers)
    print(f"{time.process_time() - start + spent[0]:.3f}", file=sys.__stderr__)
    return names


output.write_plots = timed
sys.argv = ["servoelastic", "run", "--quiet", "--out", sys.argv[1]]
runpy.run_module("servoelastic", run_name="__main__")
"""

IMPORT_SNIPPET = """
import time
start = time.process_time()
import {modules}
print(time.process_time() - start)
"""

LEAN_IMPORT_SNIPPET = """
import time
start = time.process_time()
from servoelastic.plot.mpl_import import import_for_drawing
import_for_drawing()
print(time.process_time() - start)
"""


def import_cpu(modules: str, env: dict[str, str], snippet: str = IMPORT_SNIPPET) -> float:
    """CPU time (s) of ``import MODULES`` (or of ``snippet``) in a fresh interpreter
    (after numpy)."""
    out = subprocess.run(
        [sys.executable, "-c", "import numpy\n" + snippet.format(modules=modules)],
        capture_output=True,
        text=True,
        check=True,
        env=env,
    )
    return float(out.stdout.strip().splitlines()[-1])


def run_plots_cpu(env: dict[str, str]) -> float:
    """CPU time (s) of ``write_plots`` (matplotlib's import, every figure, ``render_all``)
    inside ``servoelastic run --quiet`` on the bundled example, in a child process."""
    with tempfile.TemporaryDirectory() as tmp:
        out = subprocess.run(
            [sys.executable, "-c", RUN_SNIPPET, str(Path(tmp) / "out")],
            capture_output=True,
            text=True,
            check=True,
            env=env,
        )
    return float(out.stderr.strip().splitlines()[-1])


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
    parser.add_argument(
        "--bounds",
        action="store_true",
        help="only the warm pass of every figure as drawn, without ticks, without ticks and "
        "legends, and with the axes off (what a lighter tick or legend path could save at most)",
    )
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
    if (Path(src) / "servoelastic" / "plot" / "mpl_import.py").exists():
        lean = min(import_cpu("", env, LEAN_IMPORT_SNIPPET) for _ in range(args.repeats))
        print(f"plot.mpl_import.import_for_drawing (no docstring tables): {lean:.3f} s CPU")
    if args.example is None:
        plots = min(run_plots_cpu(env) for _ in range(args.repeats))
        print(f"write_plots inside `servoelastic run` (import and all figures): {plots:.3f} s CPU")

    from matplotlib import image, rc_context

    from servoelastic.case.load import load_case
    from servoelastic.job.pipeline import run_pipeline
    from servoelastic.plot import render as render_module
    from servoelastic.plot.render import render

    rc_params = dict(getattr(render_module, "RC_PARAMS", {}))
    png_options = {"format": "png", **getattr(render_module, "PNG_OPTIONS", {})}
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    try:  # the figures' own PNG encoder, where the tree has it
        from servoelastic.plot.png import encode_png as encoder
    except ImportError:
        encoder = None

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

        vehicle = load_case(bundled_case_path(f"{args.example}.toml"), overrides)
    jobs = figure_jobs(run_pipeline(vehicle))
    if args.bounds:
        bounds(jobs, args.repeats)
        return

    with tempfile.TemporaryDirectory() as tmp:
        cold: dict[str, float] = {}
        collections = [0, 0.0]  # full collections and their CPU time (s)
        begun = [0.0]

        def watch(phase: str, info: dict[str, int]) -> None:
            if info["generation"] == 2 and phase == "start":
                begun[0] = time.process_time()
            elif info["generation"] == 2:
                collections[0] += 1
                collections[1] += time.process_time() - begun[0]

        # first pass, as in a run: fonts, caches, the plot modules' imports; frozen out of
        # the garbage collector as render_all does it, where it does (plot.render._render_here)
        frozen = hasattr(render_module, "_render_here")
        if frozen:
            gc.freeze()
        gc.callbacks.append(watch)
        for job in jobs:
            start = time.process_time()
            render(job, tmp)
            cold[job.file] = time.process_time() - start
        gc.callbacks.remove(watch)
        if frozen:
            gc.unfreeze()
        print(f"first (cold) pass of the {len(jobs)} figures: {sum(cold.values()):.3f} s CPU")
        print(
            f"  of which {collections[0]} full garbage collections: {collections[1]:.3f} s CPU"
            f" ({'objects alive before frozen' if frozen else 'no gc.freeze'})\n"
        )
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
                if encoder is None:  # before plot.png: Pillow through matplotlib
                    image.imsave(io.BytesIO(), figure.canvas.buffer_rgba(), **png_options)
                else:
                    encoder(figure.canvas.buffer_rgba(), render_module.DPI)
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
        font_heights(jobs, tmp, render)
        tick_copies(jobs, tmp, render)
        legend_boxes(jobs, tmp, render)
        parts(jobs, tmp, render)


def bounds(jobs: list[Any], repeats: int) -> None:
    """The CPU (s) of a warm pass of every figure (``plot.render._render_here``, best of
    ``repeats``) as drawn, then with every axis's ticks removed before the save (major and
    minor locators ``NullLocator``: no tick marks, labels or grid lines), then without the
    legends too, then with the axes off as well: what drawing the ticks, and the legends, by
    a lighter path could save at most (the figures then lack that content)."""
    import matplotlib.ticker as ticker

    from servoelastic.plot import render as render_module
    from servoelastic.plot.mpl_import import import_for_drawing

    import_for_drawing()
    save = render_module.save

    def no_ticks(figure: Any) -> None:
        for ax in figure.axes:
            for axis in (ax.xaxis, ax.yaxis):
                axis.set_major_locator(ticker.NullLocator())
                axis.set_minor_locator(ticker.NullLocator())

    def no_legends(figure: Any) -> None:
        for ax in figure.axes:
            if ax.get_legend() is not None:
                ax.get_legend().remove()
        for legend in list(figure.legends):
            legend.remove()

    def axes_off(figure: Any) -> None:
        for ax in figure.axes:
            ax.set_axis_off()

    variants = (
        ("as drawn", ()),
        ("without ticks", (no_ticks,)),
        ("without ticks and legends", (no_ticks, no_legends)),
        ("and the axes off", (no_ticks, no_legends, axes_off)),
    )
    with tempfile.TemporaryDirectory() as tmp:
        render_module._render_here(jobs, tmp)  # warm: fonts, caches, imports
        first = None
        for label, edits in variants:

            def edited(figure: Any, path: Any, edits: Any = edits) -> None:
                for edit in edits:
                    edit(figure)
                save(figure, path)

            render_module.save = edited
            try:
                best = float("inf")
                for _ in range(repeats):
                    start = time.process_time()
                    render_module._render_here(jobs, tmp)
                    best = min(best, time.process_time() - start)
            finally:
                render_module.save = save
            first = best if first is None else first
            print(f"{len(jobs)} figures {label:28s} {best:6.3f} s CPU ({best / first:.2f})")


def font_heights(jobs: list[Any], directory: str, render: Callable[..., str]) -> None:
    """On trees whose renderer caches the fonts' vertical metrics
    (``plot.agg_text.CachedTextRenderer._get_font_height_metrics``): its calls in one
    more pass of every figure, and the CPU of one call from the cache against one of
    ``agg_text.font_heights`` (matplotlib's own lookup, what each call cost before), so
    the CPU it saves a pass is their difference times the calls."""
    try:
        from servoelastic.plot import agg_text
    except ImportError:
        return
    method = getattr(agg_text.CachedTextRenderer, "_get_font_height_metrics", None)
    if method is None:
        return
    calls = [0]

    def counted(self: Any, prop: Any) -> Any:
        calls[0] += 1
        return method(self, prop)

    agg_text.CachedTextRenderer._get_font_height_metrics = counted  # type: ignore[method-assign]
    try:
        for job in jobs:
            render(job, directory)
    finally:
        agg_text.CachedTextRenderer._get_font_height_metrics = method  # type: ignore[method-assign]
    props = [key[0] for key in agg_text.FONT_HEIGHTS]
    if not props:
        return
    from servoelastic.plot.render import DPI

    renderer = agg_text.CachedTextRenderer(10, 10, DPI)
    start = time.process_time()
    for _ in range(20):
        for prop in props:
            agg_text.font_heights(prop, renderer.dpi)
    lookup = (time.process_time() - start) / (20 * len(props))
    for prop in props:
        method(renderer, prop)
    start = time.process_time()
    for _ in range(2000):
        for prop in props:
            method(renderer, prop)
    cached = (time.process_time() - start) / (2000 * len(props))
    print(
        f"font heights: {calls[0]} lookups a pass ({len(props)} fonts); matplotlib's own "
        f"{lookup * 1e6:.1f} us each, from the cache {cached * 1e6:.2f} us: "
        f"{calls[0] * (lookup - cached):.3f} s CPU saved a pass"
    )


def tick_copies(jobs: list[Any], directory: str, render: Callable[..., str]) -> None:
    """On trees that copy an axis's later ticks from its first (``plot.ticks.copy_tick``):
    the copies made in one more pass of every figure, and the CPU of one tick made as
    matplotlib makes it (``Axis._get_tick`` and ``Axis._copy_tick_props``) against one
    copy, so the CPU the copies save a pass is their difference times the copies."""
    try:
        from servoelastic.plot import ticks
    except ImportError:
        return
    copy_tick = getattr(ticks, "copy_tick", None)
    if copy_tick is None:
        return
    made = [0]

    def counted(tick: Any) -> Any:
        made[0] += 1
        return copy_tick(tick)

    ticks.copy_tick = counted
    try:
        for job in jobs:
            render(job, directory)
    finally:
        ticks.copy_tick = copy_tick
    from matplotlib.figure import Figure

    axis = Figure().add_subplot().xaxis
    first = axis.majorTicks[0]
    kind = type(axis)
    start = time.process_time()
    for _ in range(200):
        tick = kind._get_tick(axis, True)
        kind._copy_tick_props(axis, first, tick)
    by_matplotlib = (time.process_time() - start) / 200
    start = time.process_time()
    for _ in range(2000):
        copy_tick(first)
    copied = (time.process_time() - start) / 2000
    print(
        f"ticks: {made[0]} copied a pass; made by matplotlib {by_matplotlib * 1e3:.3f} ms "
        f"each, copied {copied * 1e3:.3f} ms: {made[0] * (by_matplotlib - copied):.3f} s CPU "
        "saved a pass"
    )


def legend_boxes(jobs: list[Any], directory: str, render: Callable[..., str]) -> None:
    """On trees that keep a legend's box extents for a draw (``plot.draw_once.BOX_METHODS``):
    the extents matplotlib computes in one more pass of every figure, with the boxes kept
    and with none kept (``BOX_METHODS`` emptied), and the CPU of each pass."""
    try:
        from servoelastic.plot import draw_once
    except ImportError:
        return
    kept = getattr(draw_once, "BOX_METHODS", None)
    if not kept:
        return
    import matplotlib.offsetbox as moffsetbox

    measured = [0]
    originals = []
    for name, method in kept.items():
        owner = getattr(moffsetbox, name)
        real = vars(owner)[method]

        def counted(self: Any, *args: Any, _real: Any = real, **kwargs: Any) -> Any:
            measured[0] += 1
            return _real(self, *args, **kwargs)

        originals.append((owner, method, real))
        setattr(owner, method, counted)
    found = {}
    try:
        for label, methods in (("kept", kept), ("not kept", {})):
            draw_once.BOX_METHODS = methods
            measured[0] = 0
            start = time.process_time()
            for job in jobs:
                render(job, directory)
            found[label] = (measured[0], time.process_time() - start)
    finally:
        draw_once.BOX_METHODS = kept
        for owner, method, real in originals:
            setattr(owner, method, real)
    print(
        f"legend boxes: {found['kept'][0]} extents computed a pass with the boxes kept, "
        f"{found['not kept'][0]} without; the pass {found['kept'][1]:.3f} s and "
        f"{found['not kept'][1]:.3f} s CPU"
    )


#: matplotlib functions whose CPU :func:`parts` reports (module, class, method, what).
PARTS = (
    ("matplotlib.backends.backend_agg", "RendererAgg", "draw_text", "Agg text drawing"),
    ("matplotlib.axis", "Axis", "_update_ticks", "tick update (locate, format, create)"),
    ("matplotlib.axis", "Axis", "_get_tick", "tick creation"),
    ("matplotlib.axis", "Tick", "draw", "tick drawing"),
    ("matplotlib.legend", "Legend", "draw", "legend drawing"),
    ("matplotlib.legend", "Legend", "_find_best_position", "legend loc='best' search"),
    (
        "matplotlib.backends.backend_agg",
        "RendererAgg",
        "get_text_width_height_descent",
        "Agg text measuring",
    ),
    ("servoelastic.plot.agg_text", "CachedTextRenderer", "draw_text", "cached-text drawing"),
    (
        "servoelastic.plot.agg_text",
        "CachedTextRenderer",
        "get_text_width_height_descent",
        "cached-text measuring",
    ),
    ("matplotlib.axes._base", "_AxesBase", "__init__", "axes creation"),
    ("matplotlib.legend", "Legend", "__init__", "legend creation"),
    ("matplotlib.lines", "Line2D", "draw", "line drawing"),
)


def parts(jobs: list[Any], directory: str, render: Callable[..., str]) -> None:
    """One more warm pass of every figure with :data:`PARTS` wrapped by CPU timers: the
    share of each (they overlap: a tick's drawing includes its label's text)."""
    spent: dict[str, float] = {}
    originals = []

    def timed(what: str, function: Callable[..., Any]) -> Callable[..., Any]:
        @functools.wraps(function)  # keeps matplotlib's markers (e.g. rasterization)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            start = time.process_time()
            try:
                return function(*args, **kwargs)
            finally:
                spent[what] = spent.get(what, 0.0) + time.process_time() - start

        return wrapper

    for module, owner, name, what in PARTS:
        try:
            cls = getattr(importlib.import_module(module), owner)
        except (ImportError, AttributeError):  # an older tree: not there
            continue
        if name in cls.__dict__:  # its own method (a subclass's is timed on its own line)
            originals.append((cls, name, cls.__dict__.get(name)))
            setattr(cls, name, timed(what, getattr(cls, name)))
    try:
        start = time.process_time()
        for job in jobs:
            render(job, directory)
        total = time.process_time() - start
    finally:
        for cls, name, original in originals:
            if original is None:
                delattr(cls, name)
            else:
                setattr(cls, name, original)
    print(f"\nwhere the drawing goes (one more warm pass, {total:.3f} s CPU; shares overlap):")
    for what, cpu in sorted(spent.items(), key=lambda item: -item[1]):
        print(f"  {what:40s} {cpu:7.3f} s {cpu / total:6.1%}")


if __name__ == "__main__":
    main()

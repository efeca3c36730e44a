"""Render figures to PNG files: one job per file, in-process or in worker processes.

A :class:`FigureJob` names the function that builds a figure (``"module:function"``) and
its arguments (frozen dataclasses, arrays, plain values: anything picklable), so a job is a
pure function of plain data that writes one PNG and can run in another process. The
workers come from a ``forkserver`` context: its server is a fresh interpreter that imports
matplotlib and the plot modules once (:data:`PRELOAD`); each worker is forked from it, so
neither the main job nor the workers pay matplotlib's import twice, and no worker is
forked from a process that has other threads running (the CLI's progress spinner).

Parallel rendering shortens the wall time, not the CPU time: the server's start-up costs
more CPU than matplotlib's import in the main process, so by default (:data:`WORKERS`) the
figures are drawn in-process; ``render_all(..., workers=2)`` uses a pool, and a
:class:`FigurePool` started at the beginning of a run (``servoelastic run --plot-workers``)
has its start-up overlap the analysis (docs/performance.md).
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: Dots per inch of the PNG figures: a 7.5 in figure is 900 px wide, about the report
#: page's 60 rem column, so it is shown at its own size. Drawing costs about the same at
#: 100 dpi (text layout, not rasterising, is most of it: ``benchmarks/bench_figures.py``).
DPI = 120

#: PNG encoding options of ``savefig`` (matplotlib copies the dict), for callers that save
#: a figure through matplotlib; :func:`save` encodes the pixels itself
#: (:func:`servoelastic.plot.png.encode_png`: unfiltered rows, zlib level 2), which takes
#: about a third of Pillow's time at zlib level 1 here, for the same pixels
#: (``benchmarks/bench_figures.py``).
PNG_OPTIONS: Mapping[str, Any] = MappingProxyType({"pil_kwargs": {"compress_level": 1}})

#: rcParams for the figures :func:`render` draws. ``axes.titley`` fixed at 1 (matplotlib's
#: own default position) turns off the title's automatic placement, which measures every
#: axes' tick labels once more per draw to lift a title above ticks on top; the figures
#: have none there.
RC_PARAMS: Mapping[str, Any] = MappingProxyType({"axes.titley": 1.0})

#: Worker processes for :func:`render_all` by default: one, i.e. in-process. Measured on
#: the bundled example (docs/performance.md) two workers shorten the wall time but cost
#: more CPU than they save: the forkserver's fresh interpreter imports numpy, matplotlib
#: and the plot modules again, and each worker warms its own font cache.
WORKERS = 1

#: Modules the forkserver imports once, before forking the workers.
PRELOAD = [
    "servoelastic.plot.render",
    "matplotlib.figure",
    "matplotlib.backends.backend_agg",
    "servoelastic.plot.stability",
    "servoelastic.plot.margins",
    "servoelastic.plot.modes",
]


@dataclass(frozen=True)
class FigureJob:
    """One PNG: ``builder(*args, **kwargs).savefig(directory / file, dpi=DPI)``.

    Attributes
    ----------
    file : str
        File name of the PNG (no directory).
    builder : str
        ``"package.module:function"``: a function returning a matplotlib ``Figure``.
    args : tuple
        Positional arguments of ``builder`` (picklable).
    kwargs : mapping
        Keyword arguments of ``builder`` (picklable).
    """

    file: str
    builder: str
    args: tuple[Any, ...] = ()
    kwargs: Mapping[str, Any] = field(default_factory=dict)


def render(job: FigureJob, directory: str | Path) -> str:
    """Build ``job``'s figure, save it as ``directory / job.file`` and return the file name."""
    from matplotlib import rc_context

    module, name = job.builder.split(":")
    with rc_context(dict(RC_PARAMS)):  # type: ignore[arg-type]  # keys: rcParams names
        figure = getattr(importlib.import_module(module), name)(*job.args, **dict(job.kwargs))
        save(figure, Path(directory) / job.file)
    return job.file


def save(figure: Figure, path: str | Path) -> None:
    """Write ``figure`` as a PNG at :data:`DPI`: drawn on an Agg canvas attached directly
    (no pyplot, no backend switch) whose plain text is drawn from cached bitmaps
    (:class:`servoelastic.plot.agg_text.CachedTextCanvas`), with no tick objects made for
    the ticks outside the view (:func:`servoelastic.plot.ticks.ticks_in_view`), each
    axis's ticks after its first copied from it (:func:`servoelastic.plot.ticks.copied_ticks`)
    and the work matplotlib repeats within a draw done once
    (:func:`servoelastic.plot.draw_once.repeated_work_once`), its pixels encoded by
    :func:`servoelastic.plot.png.encode_png` (the same pixels as ``savefig`` on that
    canvas, with its ``Software`` text and resolution)."""
    from matplotlib import __version__

    from servoelastic.plot.agg_text import CachedTextCanvas
    from servoelastic.plot.draw_once import repeated_work_once
    from servoelastic.plot.png import encode_png
    from servoelastic.plot.ticks import copied_ticks, ticks_in_view

    canvas = figure.canvas
    if not isinstance(canvas, CachedTextCanvas):
        canvas = CachedTextCanvas(figure)
    ticks_in_view(figure)
    copied_ticks(figure)
    figure.set_dpi(DPI)
    with repeated_work_once(figure):
        canvas.draw()
    software = f"Matplotlib version{__version__}, https://matplotlib.org/"
    Path(path).write_bytes(encode_png(canvas.buffer_rgba(), DPI, software))


def usable_cpus() -> int:
    """CPUs this process may run on (its affinity mask where the platform has one)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - macOS, Windows
        return os.cpu_count() or 1


def render_all(
    jobs: Sequence[FigureJob],
    directory: str | Path,
    workers: int | None = None,
    pool: FigurePool | None = None,
) -> list[str]:
    """Render every job into ``directory``; returns the file names in the order of ``jobs``.

    On ``pool`` when given (started earlier, :class:`FigurePool`); otherwise in-process when
    there is only one job, one usable CPU or ``workers <= 1`` (the default,
    :data:`WORKERS`), else in ``workers`` processes. All in-process again if the pool
    breaks. An interruption (Ctrl-C, SIGTERM) cancels the jobs not started and waits for
    the running ones, so no worker writes into a directory being removed.
    """
    if pool is None:
        workers = min(WORKERS if workers is None else workers, len(jobs), usable_cpus())
        if workers <= 1:
            return _render_here(jobs, directory)
        with FigurePool(workers) as own:
            return render_all(jobs, directory, pool=own)
    from concurrent.futures.process import BrokenProcessPool

    try:
        return pool.render(jobs, directory)
    except BrokenProcessPool:  # a worker could not start or died: draw them here instead
        pool.close(cancel=True)
        return _render_here(jobs, directory)
    except BaseException:
        pool.close(cancel=True)
        raise


class FigurePool:
    """Worker processes for the figures, started before the figures are ready.

    Made at the start of a run (``servoelastic run --plot-workers N``), the ``forkserver``'s
    fresh interpreter and its workers import numpy, matplotlib and the plot modules
    (:data:`PRELOAD`) while the analysis computes, on the other cores; when the figures are
    ready the workers only draw. A context manager: leaving it shuts the workers down,
    cancelling the jobs not started if it is left by an exception.

    Parameters
    ----------
    workers : int
        Worker processes (at least 2 to be useful; the caller caps it by the CPUs).
    """

    def __init__(self, workers: int) -> None:
        import multiprocessing
        import threading
        from concurrent.futures import ProcessPoolExecutor
        from multiprocessing.reduction import ForkingPickler

        # results hold read-only mappings (MappingProxyType), which pickle cannot copy;
        # multiprocessing's own pickler sends them as plain dicts re-wrapped on arrival
        ForkingPickler.register(MappingProxyType, _reduce_mapping_proxy)
        context = multiprocessing.get_context("forkserver")
        context.set_forkserver_preload(PRELOAD)
        self.workers = int(workers)
        self._pool = ProcessPoolExecutor(
            max_workers=self.workers, mp_context=context, initializer=_ready_worker
        )
        self._failed: BaseException | None = None

        def warm() -> None:
            # the first submit launches the workers, and each launch waits for the server
            # to have imported PRELOAD: done on this thread, the caller goes on meanwhile
            try:
                for _ in range(self.workers):
                    self._pool.submit(os.getpid)
            except BaseException as exc:  # render reports it as a broken pool
                self._failed = exc

        self._warming = threading.Thread(target=warm, name="figure-workers", daemon=True)
        self._warming.start()

    def render(self, jobs: Sequence[FigureJob], directory: str | Path) -> list[str]:
        """Render ``jobs`` on the workers; the file names in the order of ``jobs``."""
        self._warming.join()
        if self._failed is not None:  # the workers could not start: the caller draws here
            from concurrent.futures.process import BrokenProcessPool

            raise BrokenProcessPool("the figure workers did not start") from self._failed
        futures = [self._pool.submit(render, job, str(directory)) for job in jobs]
        return [future.result() for future in futures]

    def close(self, cancel: bool = False) -> None:
        """Shut the workers down (waiting for running jobs; ``cancel``: drop queued ones)."""
        self._warming.join()
        self._pool.shutdown(wait=True, cancel_futures=cancel)

    def __enter__(self) -> FigurePool:
        return self

    def __exit__(self, kind: object, value: object, traceback: object) -> None:
        self.close(cancel=kind is not None)


def _render_here(jobs: Sequence[FigureJob], directory: str | Path) -> list[str]:
    """Render the jobs in this process, the objects alive before them frozen out of the
    garbage collector meanwhile (``gc.freeze``): a figure leaves cyclic garbage that calls
    for full collections, and each would traverse the run's results and every imported
    module again (``benchmarks/bench_figures.py`` prints the collections' CPU). While a
    figure is built and drawn the automatic collections are off (its tens of thousands of
    new objects would set off young collections that find nothing to free: the figure is
    alive until it is saved); one collection after each figure frees its garbage, so the
    memory stays that of one figure, and what survives it (matplotlib's caches, the
    modules the first figure imports) is frozen in turn, so that the next collection
    traverses the next figure's objects only. The collector's state is restored
    afterwards, whatever happens."""
    import gc

    enabled = gc.isenabled()
    gc.freeze()
    gc.disable()
    try:
        names = []
        for job in jobs:
            names.append(render(job, directory))
            gc.collect()
            gc.freeze()  # what the figure left alive (caches, modules it imported) too
        return names
    finally:
        if enabled:
            gc.enable()
        gc.unfreeze()


def _reduce_mapping_proxy(
    proxy: MappingProxyType[Any, Any],
) -> tuple[Callable[[dict[Any, Any]], MappingProxyType[Any, Any]], tuple[dict[Any, Any]]]:
    return _mapping_proxy, (dict(proxy),)


def _mapping_proxy(items: dict[Any, Any]) -> MappingProxyType[Any, Any]:
    return MappingProxyType(items)


def _ready_worker() -> None:
    """A worker's start: Ctrl-C left to the main process (:func:`_quiet`), and one small
    figure drawn, so the font cache and the text layout are warm before the first job (the
    worker starts while the analysis computes)."""
    _quiet()
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=(1.0, 1.0), dpi=DPI)
    axes = figure.add_subplot()
    axes.plot([0.0, 1.0], [0.0, 1.0], label="warm")
    axes.legend()
    axes.set_xlabel("qbar (kPa)")
    FigureCanvasAgg(figure).draw()


def _quiet() -> None:
    # Ctrl-C reaches the whole process group: the main process handles it (cancels and
    # waits, see render_all); a worker leaves it alone rather than die with a traceback
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


__all__ = [
    "DPI",
    "PNG_OPTIONS",
    "PRELOAD",
    "RC_PARAMS",
    "WORKERS",
    "FigureJob",
    "FigurePool",
    "render",
    "render_all",
    "save",
    "usable_cpus",
]

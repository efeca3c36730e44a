"""The console-script entry point: signal handlers first, one BLAS thread, fewer full
garbage collections and none at exit, then the command table.

Kept apart from :mod:`servoelastic.cli.app` so nothing heavy (typer, rich, numpy) is
imported before the handlers are installed and the BLAS thread count is chosen.
"""

from __future__ import annotations

import atexit
import gc
import os
import sys
from collections.abc import MutableMapping

from servoelastic.report import signals

#: The variables OpenBLAS reads for its thread count (in its order of precedence), and
#: MKL's. Where the user has set any of them, the command leaves the choice to them.
BLAS_THREAD_VARIABLES = (
    "OPENBLAS_NUM_THREADS",
    "GOTO_NUM_THREADS",
    "OMP_NUM_THREADS",
    "MKL_NUM_THREADS",
)


def one_blas_thread_by_default(environ: MutableMapping[str, str] = os.environ) -> bool:
    """Set ``OPENBLAS_NUM_THREADS=1`` unless a BLAS thread count is already chosen.

    Every stage of the analysis runs its BLAS on one thread already
    (:mod:`servoelastic.stability.blas`, ``threadpoolctl``): its problems are many small
    dense ones, and on two cores a second BLAS thread made eigenvalue work several times
    slower (docs/performance.md). But numpy and scipy each load their own OpenBLAS, whose
    pool starts its threads at import and lets them spin: about 0.2 s of CPU at import and
    0.2-0.35 s over a bundled ``run --no-plots`` that buy nothing (``python
    benchmarks/bench_run.py --blas``). OpenBLAS reads it only when it loads, so it is set
    before numpy is imported; the figure and study worker processes inherit it.

    Parameters
    ----------
    environ : mutable mapping, optional
        The environment to edit (the process's, by default).

    Returns
    -------
    bool
        True where it set the variable, False where one of
        :data:`BLAS_THREAD_VARIABLES` was already set.
    """
    if any(name in environ for name in BLAS_THREAD_VARIABLES):
        return False
    environ["OPENBLAS_NUM_THREADS"] = "1"
    return True


#: Generation-1 collections between two automatic full collections in the command's
#: process (Python's default is 10; see :func:`fewer_full_collections`).
FULL_COLLECTION_EVERY = 100


def fewer_full_collections() -> bool:
    """Make the collector's automatic full collections ten times rarer, for this process.

    A command imports numpy, scipy, the case schema and matplotlib: over a hundred
    thousand objects that stay alive until it exits (about 114,000 tracked at the end of
    the bundled run). Every automatic full collection traverses them all and frees almost
    nothing. With Python's thresholds (a full collection after 10 generation-1
    collections, once the long-lived objects have grown by a quarter) the bundled
    ``servoelastic run`` made two, one during the package's imports and one during
    matplotlib's, of 0.03-0.09 s each (two runs of ``python benchmarks/bench_gc.py``: 0.21
    and 0.27 s in all its collections, 0.11 and 0.14 s with this). Young objects are
    collected as before (generations 0 and 1 keep their thresholds), the figures still
    collect after each one (:mod:`servoelastic.plot.render`), and a long study still
    makes a full collection every :data:`FULL_COLLECTION_EVERY` generation-1 collections.
    ``import servoelastic`` in a user's own Python changes nothing.

    Returns
    -------
    bool
        True where it raised the threshold, False where it was already at least
        :data:`FULL_COLLECTION_EVERY` (or automatic collection is off: threshold 0).
    """
    young, middle, full = gc.get_threshold()
    if young == 0 or full >= FULL_COLLECTION_EVERY:
        return False
    gc.set_threshold(young, middle, FULL_COLLECTION_EVERY)
    return True


def freeze_at_exit() -> None:
    """Freeze what is alive when the command's process exits out of the garbage collector.

    When Python exits it clears the modules and runs full collections over what is left:
    for the bundled ``servoelastic run``, the 114,000 objects that numpy, scipy, the case
    schema, matplotlib and the results leave (``python benchmarks/bench_gc.py`` prints the
    count), whose cycles it traverses and tears down one by one, only for the operating
    system to take the process's memory back at once a moment later. That was 0.16-0.23 s
    of CPU after the run had written its outputs, against 0.03 s with this
    (``bench_gc.py``'s "exit"). ``gc.freeze``, registered with :mod:`atexit` (so it runs
    after the command, after the handlers registered later, multiprocessing's among them,
    and before the interpreter's final collections), moves them to the collector's
    permanent generation, which those collections skip. Nothing is left unwritten: the
    outputs are closed before the command returns, standard output and error are flushed
    as usual, and Python does not promise to finalise the objects alive at exit in any
    case. Registered once however often it is called; ``import servoelastic`` in a user's
    own Python registers nothing.
    """
    atexit.unregister(gc.freeze)
    atexit.register(gc.freeze)


def main() -> None:
    """Run the ``servoelastic`` command; a SIGINT/SIGTERM at any moment exits 130/143."""
    signals.install()
    one_blas_thread_by_default()
    fewer_full_collections()
    freeze_at_exit()
    try:
        from servoelastic.cli.app import run_app

        run_app()
    except SystemExit:
        signals.ignore()  # the command has finished: a late signal changes nothing
        signum = signals.pending()
        if signum is None:
            raise
        # a signal arrived and its Interrupted was swallowed or replaced on the way: the
        # command still ends as the signal
        sys.exit(signals.exit_interrupted(signals.Interrupted(signum)))
    except (signals.Interrupted, KeyboardInterrupt) as exc:
        status = signals.exit_interrupted(exc)
        sys.exit(status)
    except BaseException:
        signum = signals.pending()
        if signum is None:
            raise
        # the Interrupted replaced by another exception (matplotlib's Agg renderer turns
        # one raised in its callback into "Invalid bounding box"): the signal's line and
        # status, no traceback
        sys.exit(signals.exit_interrupted(signals.Interrupted(signum)))


__all__ = [
    "BLAS_THREAD_VARIABLES",
    "FULL_COLLECTION_EVERY",
    "fewer_full_collections",
    "freeze_at_exit",
    "main",
    "one_blas_thread_by_default",
]

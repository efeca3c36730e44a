"""Root tables: the nominal sweep as long-format CSV, the gain study's cube as ``.npz``.

``roots.csv`` has one row per (channel, dynamic pressure, branch): a table a spreadsheet or
``pandas.read_csv`` reads directly. The gain study's full root cube is large (gains x grid x
states) and is written only on request (``analysis.save_roots = "all"``) as compressed NumPy
arrays, so a big map costs its computation, not its output.
"""

from __future__ import annotations

import csv
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from servoelastic.job.pipeline import RunResult

#: Column names of ``roots.csv``; units in docs/results.md.
ROOTS_COLUMNS: tuple[str, ...] = (
    "channel",
    "dynamic_pressure",
    "gain",
    "branch",
    "real",
    "imag",
    "frequency_hz",
    "damping_ratio",
)


def root_rows(result: RunResult) -> Iterator[tuple[object, ...]]:
    """Rows of ``roots.csv``: channel, qbar (Pa), gain (empty without a loop), branch label,
    real and imaginary part (1/s, rad/s), frequency (Hz), damping ratio (-).

    A mirrored channel (yaw copied from pitch) gets its own rows, so each channel reads alone.
    """
    # Each column is converted to Python floats (``tolist``) and formatted with ``repr`` (the
    # shortest text that reads back to the same float) a block of grid points at a time,
    # rather than element by element: the table has a row per (qbar, branch), some 16 000
    # rows for the bundled example and millions for a long grid of many modes, whose
    # columns are never all held as Python objects at once (ROWS_PER_BLOCK).
    for name, run in result.channels.items():
        sweep = run.stability.sweep
        gain = "" if sweep.gain is None else repr(float(sweep.gain))
        labels = list(sweep.branch_labels)
        nb = len(labels)
        q = np.asarray(sweep.dynamic_pressure, dtype=float)
        roots = np.asarray(sweep.roots)
        frequency = np.asarray(sweep.frequency_hz, dtype=float)
        damping = np.asarray(sweep.damping_ratio, dtype=float)
        step = max(1, ROWS_PER_BLOCK // max(nb, 1))
        for k in range(0, q.size, step):
            block = slice(k, k + step)
            points = q[block].size
            columns = (
                np.repeat(q[block], nb),
                roots[block].real.ravel(),
                roots[block].imag.ravel(),
                frequency[block].ravel(),
                damping[block].ravel(),
            )
            qbar, real, imag, freq, zeta = (map(repr, c.tolist()) for c in columns)
            yield from zip(
                [name] * (points * nb),
                qbar,
                [gain] * (points * nb),
                labels * points,
                real,
                imag,
                freq,
                zeta,
                strict=True,
            )


#: Rows of ``roots.csv`` formatted together (:func:`root_rows`): bounds the Python objects
#: held at once to about a megabyte.
ROWS_PER_BLOCK = 2048


def write_roots_csv(path: Path, result: RunResult) -> None:
    """Write ``roots.csv`` (columns :data:`ROOTS_COLUMNS`) for the nominal-gain sweeps."""
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(ROOTS_COLUMNS)
        writer.writerows(root_rows(result))


def write_roots_npz(path: Path, result: RunResult) -> bool:
    """Write the gain study's tracked root cube as compressed ``.npz``.

    Arrays, per channel ``<ch>`` that has a gain study with kept roots:
    ``<ch>_roots`` (ngain, nq, n) complex, 1/s; ``<ch>_gains`` (ngain,);
    ``<ch>_dynamic_pressure`` (nq,), Pa; ``<ch>_branches`` (n,) str, the nominal sweep's
    branch labels (the state order of the cube is the model's).

    Returns
    -------
    bool
        Whether anything was written (``False``: no gain study kept its roots).
    """
    arrays: dict[str, np.ndarray] = {}
    for name, run in result.channels.items():
        study = run.stability.gain_study
        if study is None or study.roots is None or run.mirrored_from is not None:
            continue
        arrays[f"{name}_roots"] = np.asarray(study.roots)
        arrays[f"{name}_gains"] = study.gains
        arrays[f"{name}_dynamic_pressure"] = np.asarray(study.dynamic_pressure, dtype=float)
        arrays[f"{name}_branches"] = np.asarray(run.stability.sweep.branch_labels, dtype=str)
    if not arrays:
        return False
    np.savez_compressed(path, **arrays)  # type: ignore[arg-type]
    return True


__all__ = ["ROOTS_COLUMNS", "root_rows", "write_roots_csv", "write_roots_npz"]

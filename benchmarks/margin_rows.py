"""Dump every margin row of three runs, to compare the naming before and after a change.

One line per row, ``channel loop qbar kind value frequency name`` (``qbar`` Pa, ``value``
dB or deg, ``frequency`` rad/s, full precision), for every margin study of the run: every
channel's points and its operating and limit conditions, and for a spinning vehicle's
coupled channel each loop's. The runs: the bundled example (``plain``), the same spinning
at ``flight.roll_rate = 20`` rad/s (``spin``) and with ``bench_fins.bench_vehicle()``'s
8-mode coupled G10 plate on its fins (``fins``). Also prints, per run (BLAS at one
thread, after one warm-up run): the pipeline's CPU, the CPU of naming the rows
(``margins.study.name_crossings``, every study) and the eigenproblems the continuations
solve (``margins.chains._roots``, the stacked ``eigvals`` of ``A + f gain B C``).
Nothing is asserted.

Run: ``python benchmarks/margin_rows.py PREFIX [plain spin fins]`` writes
``PREFIX_plain.txt`` and so on; with ``PYTHONPATH`` at another checkout's ``src`` the same
script dumps that code's rows, and ``diff`` of the two files counts the rows that changed
(docs/performance.md, "Margin names on the fine lattice").
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

sys.path.insert(0, str(Path(__file__).parent))


def rows(result: object) -> list[str]:
    """The lines of every margin row of a ``run_pipeline`` result."""
    out = []
    for channel, run in result.channels.items():  # type: ignore[attr-defined]
        if run.margins is None:
            continue
        studies = {channel: run.margins} if run.loop_margins is None else run.loop_margins
        for loop, study in studies.items():
            for a in (*study.analyses, *(a for _, a in study.conditions)):
                head = f"{channel} {loop} {a.dynamic_pressure!r}"
                out += [
                    f"{head} gain {g.db!r} {g.frequency!r} {g.branch}"
                    for g in a.margins.gain_margins
                ]
                out += [
                    f"{head} phase {p.deg!r} {p.frequency!r} {p.branch}"
                    for p in a.margins.phase_margins
                ]
    return out


def vehicle(name: str) -> object:
    from servoelastic.case.load import load_case

    if name == "plain":
        return load_case(None)
    if name == "spin":
        return load_case(None, ["flight.roll_rate=20"])
    if name == "fins":
        import bench_fins

        return bench_fins.bench_vehicle()
    raise SystemExit(f"unknown run {name!r} (plain, spin, fins)")


def counted() -> dict[str, float]:
    """Count the naming's CPU and the continuations' eigenproblems from now on."""
    from servoelastic.margins import chains, study

    count = {"naming": 0.0, "eigenproblems": 0.0}
    name_crossings, roots = study.name_crossings, chains._roots

    def timed(*args: object, **kwargs: object) -> object:
        t0 = time.process_time()
        try:
            return name_crossings(*args, **kwargs)  # type: ignore[arg-type]
        finally:
            count["naming"] += time.process_time() - t0

    def solved(loop: object, factors: np.ndarray) -> np.ndarray:
        count["eigenproblems"] += len(factors)
        return roots(loop, factors)  # type: ignore[arg-type]

    study.name_crossings = timed  # type: ignore[assignment]
    chains._roots = solved  # type: ignore[assignment]
    return count


def main() -> None:
    from servoelastic.job.pipeline import run_pipeline

    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    prefix, names = sys.argv[1], sys.argv[2:] or ["plain", "spin", "fins"]
    count = counted()
    with threadpool_limits(1):
        for name in names:
            case = vehicle(name)
            run_pipeline(case)  # type: ignore[arg-type]
            count.update(naming=0.0, eigenproblems=0.0)
            t0 = time.process_time()
            result = run_pipeline(case)  # type: ignore[arg-type]
            cpu = time.process_time() - t0
            lines = rows(result)
            Path(f"{prefix}_{name}.txt").write_text("\n".join(lines) + "\n")
            print(
                f"{name}: {len(lines)} rows, pipeline CPU {cpu:.2f} s, naming CPU "
                f"{count['naming']:.2f} s, continuation eigenproblems "
                f"{count['eigenproblems']:.0f}",
                flush=True,
            )


if __name__ == "__main__":
    main()

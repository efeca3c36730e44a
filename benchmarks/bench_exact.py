"""Benchmark: exact crossings against the sweep they replace, and cost against state count.

Prints (no assertions, not a test), for ``stability.synthetic.vehicle_like_model(k)`` with
``k`` bending modes, BLAS on one thread, CPU time (best of ``--repeats``):

- ``sweep``: the bare eigenvalues of the deflated pencil on a 500-point grid (one batched
  ``np.linalg.eigvals``: the floor of any sweep, before tracking and refinement);
- ``exact``: every flutter and divergence crossing by the bialternate and determinant
  pencils (:func:`servoelastic.stability.exact.exact_crossings`), and its ratio to
  ``sweep`` (target <= 0.5);
- ``L(jw)``: the margins kernel per frequency point at a single frequency (the root
  finder's call) and its ratio to one LAPACK ``np.linalg.solve`` of the same system;
- the growth exponent of each column with the state count (log-log slope, last points);
- the kernel's two paths over a block of ``m`` frequencies (one ``ztrtrs`` per frequency
  against the substitution vectorised over the block), per block, at 2 and 30 modes: the
  crossover that sets ``frequency_response._LOOP_MAX``.

With ``--reduced``, also (up to 40 states) the gain study's two paths on each pencil: the
exact lowest onsets from the reduced bialternate pencil
(:func:`servoelastic.stability.exact.lowest_onsets` with ``reduced=True``) against the sweep
path that replaces them above ``EXACT_MAX_STATES`` (``gain_study.swept_onsets``: eigenvalues,
tracking, refinement), their ratio, and how far apart their onsets are.

Run: ``python benchmarks/bench_exact.py [--modes 2 4 6 ...] [--repeats N] [--reduced]``.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np
from threadpoolctl import threadpool_limits

from bench_result import emit
from servoelastic.margins.frequency_response import OpenLoop, SchurLoop
from servoelastic.stability.exact import EXACT_MAX_STATES, exact_crossings
from servoelastic.stability.structural import deflate_structural
from servoelastic.stability.synthetic import vehicle_like_model

POINTS = 500
Q_MAX = 4e5  # Pa


def cpu(fn: Callable[[], object], repeats: int, min_time: float = 0.05) -> float:
    """Best CPU time (s) of ``fn`` over ``repeats`` batches of at least ``min_time``."""
    best = np.inf
    for _ in range(repeats):
        count, start = 0, time.process_time()
        while True:
            fn()
            count += 1
            elapsed = time.process_time() - start
            if elapsed >= min_time:
                break
        best = min(best, elapsed / count)
    return best


def slope(x: list[float], y: list[float]) -> float:
    """Log-log slope through the last three points."""
    lx, ly = np.log(x[-3:]), np.log(y[-3:])
    return float(np.polyfit(lx, ly, 1)[0])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--modes", type=int, nargs="+", default=[2, 4, 6, 8, 10, 15, 20, 30])
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument(
        "--reduced",
        action="store_true",
        help="also the exact onsets from the reduced pencil against the gain study's sweep",
    )
    args = parser.parse_args()
    q = np.linspace(0.0, Q_MAX, POINTS)
    rows = []
    reduced_rows: list[tuple[int, int, float, float, float, bool]] = []
    print(
        f"{'modes':>5} {'states':>6} {'sweep ms':>9} {'exact ms':>9} {'ratio':>6}"
        f" {'L(jw) us':>9} {'solve us':>9} {'ratio':>6}"
    )
    with threadpool_limits(1):
        for k in args.modes:
            model = vehicle_like_model(k)
            d = deflate_structural(model.A0, model.A1)
            m = d.A0.shape[0]
            stack = d.A0[None] + q[:, None, None] * d.A1[None]
            t_sweep = cpu(lambda s=stack: np.linalg.eigvals(s), args.repeats)
            t_exact = np.nan
            if m <= EXACT_MAX_STATES + 6:
                t_exact = cpu(lambda d=d: exact_crossings(d, 0.0, Q_MAX), args.repeats)
            if args.reduced and m <= REDUCED_MAX_STATES:
                reduced_rows.append(reduced_against_swept(k, d, q, args.repeats))
            rng = np.random.default_rng(k)
            A = d.A0 + 1e5 * d.A1
            b, c = rng.standard_normal(m), rng.standard_normal(m)
            evaluate = SchurLoop.from_loop(OpenLoop(A=A, B=b, C=c, gain=1.0))
            s = np.array([10.0j])
            t_kernel = cpu(lambda e=evaluate, s=s: e(s), args.repeats)
            M = 10.0j * np.eye(m) - A
            t_solve = cpu(lambda M=M, b=b: np.linalg.solve(M, b), args.repeats)
            rows.append((k, m, t_sweep, t_exact, t_kernel, t_solve))
            print(
                f"{k:>5} {m:>6} {t_sweep * 1e3:>9.2f} {t_exact * 1e3:>9.2f}"
                f" {t_exact / t_sweep:>6.2f} {t_kernel * 1e6:>9.1f} {t_solve * 1e6:>9.1f}"
                f" {t_kernel / t_solve:>6.2f}"
            )
    for k, _m, t_sweep, t_exact, *_ in rows:
        if k == 6 and np.isfinite(t_exact):  # six bending modes: issue 16's goal 0.5
            emit("exact_over_sweep_6_modes", t_exact / t_sweep, "x sweep eigvals", 0.5)
    states = [float(r[1]) for r in rows]
    exact_rows = [r for r in rows if np.isfinite(r[3])]
    print(f"growth with states: sweep n^{slope(states, [r[2] for r in rows]):.1f}", end="")
    if len(exact_rows) >= 3:
        ex = slope([float(r[1]) for r in exact_rows], [r[3] for r in exact_rows])
        print(f", exact n^{ex:.1f}", end="")
    print(f", L(jw) n^{slope(states, [r[4] for r in rows]):.1f}")
    cheaper = [r[1] for r in exact_rows if r[3] <= 0.5 * r[2]]
    print(
        f"exact at most 0.5 x sweep up to {max(cheaper) if cheaper else 0} states"
        f" (EXACT_MAX_STATES = {EXACT_MAX_STATES})"
    )
    if reduced_rows:
        print_reduced(reduced_rows)
    kernel_paths(args.repeats)


#: Largest state count of the ``--reduced`` table.
REDUCED_MAX_STATES = 40


def reduced_against_swept(
    k: int, d: object, q: np.ndarray, repeats: int
) -> tuple[int, int, float, float, float, bool]:
    """The gain study's two paths on one pencil: the exact lowest onsets from the reduced
    bialternate pencil and the sweep path it would replace above ``EXACT_MAX_STATES``
    (``gain_study.swept_onsets``: eigenvalues, tracking, refinement), CPU s each, the
    largest relative difference of their onsets and whether both find the same ones."""
    from servoelastic.stability.exact import lowest_onsets
    from servoelastic.stability.gain_study import swept_onsets

    t_reduced = cpu(lambda: lowest_onsets(d, 0.0, Q_MAX, reduced=True), repeats)  # type: ignore[arg-type]
    t_swept = cpu(lambda: swept_onsets(d, q), repeats)  # type: ignore[arg-type]
    exact = lowest_onsets(d, 0.0, Q_MAX, reduced=True)  # type: ignore[arg-type]
    swept = swept_onsets(d, q)  # type: ignore[arg-type]
    same, worst = True, 0.0
    for e, s in zip(exact, swept, strict=True):
        if (e is None) != (s is None):
            same = False
        elif e is not None and s is not None:
            worst = max(
                worst,
                abs(e.dynamic_pressure - s.dynamic_pressure) / max(abs(s.dynamic_pressure), 1.0),
            )
    m = int(d.A0.shape[0])  # type: ignore[attr-defined]
    return k, m, t_reduced, t_swept, worst, same


def print_reduced(rows: list[tuple[int, int, float, float, float, bool]]) -> None:
    print(
        f"gain-study paths, {POINTS}-point grid: exact lowest onsets from the reduced pencil"
        " against the sweep path (swept_onsets)"
    )
    print(
        f"{'modes':>5} {'states':>6} {'reduced ms':>10} {'swept ms':>9} {'ratio':>6}"
        f" {'max rel diff':>12} same"
    )
    for k, m, t_r, t_s, worst, same in rows:
        print(
            f"{k:>5} {m:>6} {t_r * 1e3:>10.1f} {t_s * 1e3:>9.1f} {t_r / t_s:>6.2f}"
            f" {worst:>12.1e} {same}"
        )


def kernel_paths(repeats: int) -> None:
    """Per block of ``m`` frequencies (us): a ``ztrtrs`` per frequency against the
    vectorised substitution, on the Schur form of a 2-mode and a 30-mode model."""
    import importlib

    fr = importlib.import_module("servoelastic.margins.frequency_response")
    blocks = (1, 2, 4, 8, 16, 32)
    print(f"kernel paths per block, us (loop/vectorised; _LOOP_MAX = {fr._LOOP_MAX}):")
    print(f"{'states':>6} " + " ".join(f"{'m=' + str(m):>13}" for m in blocks))
    with threadpool_limits(1):
        for k in (2, 30):
            model = vehicle_like_model(k)
            d = deflate_structural(model.A0, model.A1)
            m = d.A0.shape[0]
            rng = np.random.default_rng(k)
            A = d.A0 + 1e5 * d.A1
            loop = OpenLoop(A=A, B=rng.standard_normal(m), C=rng.standard_normal(m), gain=1.0)
            kernel = SchurLoop.from_loop(loop)
            cells = []
            for size in blocks:
                s = 1j * np.linspace(1.0, 100.0, size)
                T, b = kernel.T, kernel.b
                t_loop = cpu(
                    lambda s=s, T=T, b=b: [fr._one_frequency(T, b, sk) for sk in s], repeats
                )
                t_vec = cpu(lambda s=s, T=T, b=b: fr._back_substitution(T, b, s), repeats)
                cells.append(f"{t_loop * 1e6:>6.0f}/{t_vec * 1e6:<6.0f}")
            print(f"{m:>6} " + " ".join(cells))


if __name__ == "__main__":
    main()

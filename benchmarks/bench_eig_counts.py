"""Benchmark: how many matrices each stage of one analysis hands to the eigenvalue solvers.

Prints (no assertions, not a test) the number of matrices solved by ``np.linalg.eig``
(with eigenvectors) and by ``np.linalg.eigvals`` (without) in one ``run_pipeline`` of the
bundled example, or with ``--fin-plate`` of ``benchmarks/bench_fins.py``'s case (the
8-mode G10 plate coupled), after one warm-up run; a stacked call of shape (..., n, n)
counts every matrix of the stack. Each solve is put down to the innermost of the stages
below that is running (``run_channel``'s own sweep is "analyse_channel"; a call outside
them all is "other"), so the fin set's own envelope is counted apart from the body
channels' envelope around it. With ``--set K=V`` a case override (``flight.roll_rate=20``:
the spinning case). With ``--distinct`` each stage's count of distinct matrices too (by
their bytes: a matrix solved again is a repeat). Then the CPU time of one solve with and
without eigenvectors of a real 31 x 31 matrix (the coupled fin case's deflated pitch
channel size; a seeded random stack of 401, one BLAS thread, best of three), or of each
size of ``--sizes N ...`` with its ratio to the first (``--sizes-only``: those alone).

``--grow N``: what the same run's solves would cost if every channel matrix had ``N`` more
states (16 for the 8 coupled fin modes of ``--fin-plate``, two states a mode, in pitch and in
roll alike): each solve of ``np.linalg.eig``/``eigvals`` is recorded by its size, kind and
dtype; per matrix, the CPU of a seeded random stack of that size and dtype is timed at ``n``
and at ``n + N`` (one BLAS thread, best of three), and the sum of ``count x (t(n + N) -
t(n))`` is printed beside the run's own CPU. It is a floor for the coupled run under the
same algorithms: the rigid run's own eigenproblems at the coupled sizes, before the fin's
isolated analysis and before any crossing, sweep or fallback the coupled channels add
(scipy's generalised solves of the exact crossings are not counted, their growth taken as
nothing). docs/fins.md quotes it ("Cost of the coupled run").
docs/performance.md quotes it ("Envelope and sweeps, third pass"; "Item 2: the margins,
third pass").

``--newton``: only the eigenproblems of Newton's method on the flutter crossings
(``stability.exact._newton``: each step's ``eig_lr``, left and right vectors, and the final
eigenvalues) in one ``run_pipeline``, how many Newton passes each local crossing of the
envelope took (``flight.envelope_local.local_crossing_onset``, at most ``LOCAL_PASSES``),
and the steps each polish of a bialternate candidate in that run makes when every step of
``NEWTON_STEPS`` is taken (replayed from the same starts without the early stop), relative
to the dynamic pressure: the first step, and the ones after it.

Run: ``python benchmarks/bench_eig_counts.py [--fin-plate] [--distinct] [--set K=V ...]
[--sizes N ...] [--sizes-only] [--grow N] [--newton]``
"""

from __future__ import annotations

import argparse
import functools
import time
from collections import Counter
from collections.abc import Callable
from typing import Any

import numpy as np
from threadpoolctl import threadpool_limits

from bench_stages import _fin_plate, replace_everywhere

STAGES = (
    ("servoelastic.flight.envelope_fins", "fin_envelope_crossings"),
    ("servoelastic.flight.envelope", "envelope_analysis"),
    ("servoelastic.stability.gain_study", "gain_study"),
    ("servoelastic.stability.convergence", "mode_convergence"),
    ("servoelastic.margins.study", "margin_study"),
    ("servoelastic.stability.analysis", "analyse_channel"),
)


def newton_counts(sets: list[str]) -> None:
    """Newton's eigenproblems in one run of the bundled example (``sets``: overrides), and
    the Newton passes of each local crossing of the envelope."""
    import servoelastic.flight.envelope_local as local
    import servoelastic.stability.exact as exact
    from servoelastic.case.load import load_case
    from servoelastic.job.pipeline import run_pipeline

    vehicle = load_case(None, sets)
    run_pipeline(vehicle)  # warm-up: imports, caches
    solves = [0]
    passes: Counter[int] = Counter()
    in_local = [0]
    real_eig, real_newton = exact.eig_lr, exact._newton
    real_local = local.local_crossing_onset

    def eig_lr(matrix: Any, left: bool = True) -> Any:
        solves[0] += 1
        return real_eig(matrix, left=left)

    starts: list[tuple[Any, ...]] = []  # the exact crossings' polishes, from their candidates
    in_a_local = [False]

    def newton(*a: Any) -> Any:
        in_local[0] += 1
        if not in_a_local[0]:
            starts.append(a)
        return real_newton(*a)

    def local_crossing(*a: Any) -> Any:
        in_local[0], in_a_local[0] = 0, True
        try:
            return real_local(*a)
        finally:
            passes[in_local[0]] += 1
            in_a_local[0] = False

    exact.eig_lr, exact._newton = eig_lr, newton  # type: ignore[assignment]
    local.local_crossing_onset = local_crossing  # type: ignore[assignment]
    try:
        run_pipeline(vehicle)
    finally:
        exact.eig_lr, exact._newton = real_eig, real_newton  # type: ignore[assignment]
        local.local_crossing_onset = real_local  # type: ignore[assignment]
    case = " ".join(sets) or "the bundled example"
    print(f"{case}: {solves[0]} eigenproblems in Newton's method (exact._newton)")
    shown = ", ".join(f"{n} passes: {c}" for n, c in sorted(passes.items()))
    print(f"  local crossings of the envelope by their Newton passes: {shown or 'none'}")
    first, later = [], []
    for steps in (_full_steps(*start) for start in starts):
        first += steps[:1]
        later += steps[1:]
    if first:
        print(
            f"  a candidate's polish, every step taken ({len(first)} polishes): the first "
            f"{min(first):.1e} .. {max(first):.1e} of the dynamic pressure, the later ones "
            f"{min(later, default=0.0):.1e} .. {max(later, default=0.0):.1e}"
        )


def _full_steps(A0: Any, A1: Any, q: float, root: complex) -> list[float]:
    """The relative steps of ``exact._newton``'s iteration from ``(q, root)`` with every
    one of its ``NEWTON_STEPS + 1`` steps taken (no early stop)."""
    import servoelastic.stability.exact as exact

    lam, out = root, []
    for _ in range(exact.NEWTON_STEPS + 1):
        eigen = exact.eig_lr(A0 + q * A1)
        k = int(np.argmin(np.abs(eigen.values - lam)))
        lam = complex(eigen.values[k])
        w, v = eigen.left(k), eigen.right(k)
        overlap = complex(np.vdot(w, v))
        if abs(overlap) <= 1e-8 * np.linalg.norm(w) * np.linalg.norm(v):
            break
        slope = complex(np.vdot(w, A1 @ v)) / overlap
        if slope.real == 0.0:
            break
        step = lam.real / slope.real
        q -= step
        out.append(abs(step) / max(abs(q), 1.0))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fin-plate", action="store_true")
    parser.add_argument("--distinct", action="store_true")
    parser.add_argument("--set", dest="sets", action="append", default=[])
    parser.add_argument("--sizes", type=int, nargs="+", default=[31])
    parser.add_argument("--sizes-only", action="store_true", help="only the solve times of --sizes")
    parser.add_argument("--grow", type=int, default=None, help="states added to every matrix")
    parser.add_argument("--newton", action="store_true", help="only Newton's eigenproblems")
    args = parser.parse_args()
    if args.sizes_only:
        solve_times(args.sizes)
        return
    if args.newton:
        newton_counts(args.sets)
        return

    from servoelastic.case.load import load_case
    from servoelastic.job.pipeline import run_pipeline

    vehicle = _fin_plate(-1) if args.fin_plate else load_case(None, args.sets)
    run_pipeline(vehicle)  # warm-up: imports, caches
    active: list[str] = []
    counts: Counter[tuple[str, str]] = Counter()
    seen: dict[str, set[bytes]] = {}
    sizes: Counter[tuple[str, int, bool]] = Counter()

    def staged(name: str) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
        def make(original: Callable[..., Any]) -> Callable[..., Any]:
            @functools.wraps(original)
            def inside(*a: Any, **k: Any) -> Any:
                active.append(name)
                try:
                    return original(*a, **k)
                finally:
                    active.pop()

            return inside

        return make

    def counted(kind: str, original: Callable[..., Any]) -> Callable[..., Any]:
        @functools.wraps(original)
        def solve(matrix: Any, *a: Any, **k: Any) -> Any:
            shape = np.shape(matrix)
            stage = active[-1] if active else "other"
            counts[(stage, kind)] += int(np.prod(shape[:-2]))
            sizes[(kind, int(shape[-1]), bool(np.iscomplexobj(matrix)))] += int(np.prod(shape[:-2]))
            if args.distinct:
                stack = np.asarray(matrix).reshape(-1, *shape[-2:])
                seen.setdefault(stage, set()).update(m.tobytes() for m in stack)
            return original(matrix, *a, **k)

        return solve

    for module, name in STAGES:
        replace_everywhere(module, name, staged(name))
    eig, eigvals = np.linalg.eig, np.linalg.eigvals
    np.linalg.eig = counted("eig", eig)  # type: ignore[assignment]
    np.linalg.eigvals = counted("eigvals", eigvals)  # type: ignore[assignment]
    try:
        with threadpool_limits(1):
            start = time.process_time()
            run_pipeline(vehicle)
            run_cpu = time.process_time() - start
    finally:
        np.linalg.eig, np.linalg.eigvals = eig, eigvals  # type: ignore[assignment]
    case = "coupled fin plate" if args.fin_plate else "bundled example"
    print(f"matrices solved in one run_pipeline ({case}{''.join(' ' + s for s in args.sets)})")
    print(f"  {'stage':<24} {'eig':>8} {'eigvals':>8}" + (f" {'distinct':>8}" * args.distinct))
    for stage in [*(name for _, name in STAGES), "other"]:
        line = f"  {stage:<24} {counts[(stage, 'eig')]:>8,} {counts[(stage, 'eigvals')]:>8,}"
        print(line + (f" {len(seen.get(stage, ())):>8,}" if args.distinct else ""))
    total = {
        kind: sum(v for (_, k), v in counts.items() if k == kind) for kind in ("eig", "eigvals")
    }
    print(f"  {'whole run':<24} {total['eig']:>8,} {total['eigvals']:>8,}")
    if args.grow is not None:
        grown(sizes, args.grow, run_cpu)
        return
    solve_times(args.sizes)


def _per_matrix(kind: str, n: int, complex_: bool, count: int = 201, warm: int = 4) -> float:
    """CPU s of one ``kind`` solve of an ``n x n`` matrix (real or complex), from a seeded
    random stack of ``count``, one BLAS thread (the caller's), best of three, after a solve
    of its first ``warm`` (the first call of a solver in the process costs more)."""
    solve = np.linalg.eig if kind == "eig" else np.linalg.eigvals
    rng = np.random.default_rng(0)
    stack = rng.standard_normal((count, n, n))
    if complex_:
        stack = stack + 1j * rng.standard_normal((count, n, n))
    solve(stack[:warm])
    best = float("inf")
    for _ in range(3):
        start = time.process_time()
        solve(stack)
        best = min(best, time.process_time() - start)
    return best / count


def grown(sizes: Counter[tuple[str, int, bool]], grow: int, run_cpu: float) -> None:
    """Print the run's solves by size and what they would cost with ``grow`` more states."""
    print(f"the run's solves by size, and with {grow} more states each (CPU s, one BLAS thread)")
    print(f"  {'kind':<8} {'n':>4} {'dtype':<8} {'count':>7} {'at n':>8} {'at n+' + str(grow):>8}")
    at_n = at_grown = 0.0
    with threadpool_limits(1):
        for (kind, n, complex_), count in sorted(sizes.items()):
            here = count * _per_matrix(kind, n, complex_)
            there = count * _per_matrix(kind, n + grow, complex_)
            at_n, at_grown = at_n + here, at_grown + there
            dtype = "complex" if complex_ else "real"
            print(f"  {kind:<8} {n:>4} {dtype:<8} {count:>7,} {here:>8.3f} {there:>8.3f}")
    extra = at_grown - at_n
    print(
        f"run CPU {run_cpu:.3f} s; its solves {at_n:.3f} s at their sizes, {at_grown:.3f} s "
        f"with {grow} more states: the same run's floor {run_cpu + extra:.3f} s CPU, "
        f"{(run_cpu + extra) / run_cpu:.2f} x the run"
    )


def solve_times(sizes: list[int]) -> None:
    """CPU of one solve with and without eigenvectors of a real ``n x n`` matrix for each
    ``n`` of ``sizes`` (a seeded random stack of 401, one BLAS thread, best of three), and
    each size's ratio to the first."""
    first: dict[str, float] = {}
    with threadpool_limits(1):
        for n in sizes:
            for label in ("eig", "eigvals"):
                per = _per_matrix(label, n, False, count=401, warm=8)
                first.setdefault(label, per)
                print(
                    f"{label} of a {n} x {n} real matrix: {1e3 * per:.3f} ms CPU "
                    f"({per / first[label]:.2f} x the {sizes[0]} x {sizes[0]})"
                )


if __name__ == "__main__":
    main()

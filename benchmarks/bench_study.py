"""Benchmark: the cost of one study sample, and a study's throughput on 1 and 2 workers.

Prints (no assertions, not a test):

- the CPU per sample at the margin of a study of the bundled example with every channel,
  the pitch gain and the bending stiffness sampled, on one worker (the chunks of 120
  samples minus those of 20; issue 28's goal: at most 10 ms), and its result line for
  ``run_all.py``; beside it the reference workload of ``bench_run.py`` measured just after
  (the machine's speed moves within a day), and the sample per second of it;
- CPU time per stage of one sample of the bundled vehicle's pitch channel at six bending
  modes, no torsion modes (the pitch channel has none): modes, aerodynamics, channel model,
  the lowest onsets from the exact pencils (and, for comparison, the tracked sweep with its
  crossings that ``run`` makes), the smallest gain margin at the operating dynamic pressure
  (and ``run``'s full ``loop_margins``), on the case's 401-point grid and on a 101-point
  grid, best of ``--repeats``;
- the CPU per sample of ``channel_quantities`` when every input changes, and when only the
  bending stiffness changes (modes recomputed, aerodynamics reused: the CG does not move);
- the wall time and samples/s of a whole ``run_study`` (pitch and yaw, roll off) on 1 and
  2 worker processes, and their ratio; and the marginal rate (the chunks of ``3N`` samples
  minus those of ``N``: without the pool's start-up and the workers' first chunk).

Run: ``python benchmarks/bench_study.py`` (``--samples 48 --repeats 3`` by default);
``--sample-stages``: the marginal figure and what each stage of those samples costs;
``--phase-zeros``: only the smallest ``|GM|`` by the odd part's zeros
(``margins.phase_zeros``) against the grid's on the bundled loops (pitch, yaw and roll at
41 dynamic pressures, the spinning channel's loop at 11): the crossovers compared, the
loops left to the grid, the largest differences, the zeros' distance from the axis and
from the crossovers, the CPU of each method per loop, the loops on the ``n + 1`` rows of
``(A^2, B, C)``, one QZ by scipy and by ``pencil_eigvals``, and ``L(j w)`` by LU and by the
Schur form against extended precision; ``--candidates``: only the flutter candidates of 60
samples' pitch pencils by the full pencil's QZ, the reduced pencil's QZ and the standard
eigenproblem about a shift that a sample uses, interleaved, five rounds.
BLAS is limited to one thread, as in the study's workers.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from threadpoolctl import threadpool_limits

from bench_result import emit
from servoelastic.case.load import bundled_case_path, load_case, load_case_document, read_toml
from servoelastic.study.evaluate import Reuse, channel_quantities

PITCH_ONLY = ["analysis.torsion_modes=0", "control.roll.enabled=false"]
STUDY = """
[study]
seed = 1
chunk_size = 4
[[study.parameter]]
key = "control.pitch.gain"
distribution = "uniform"
low = 0.0
high = 0.05
[[study.parameter]]
key = "structure.bending_stiffness"
distribution = "normal"
mean = 1.0
std = 0.05
applies = "factor"
"""


def _cpu(fn: Callable[[], Any], repeats: int) -> tuple[float, Any]:
    best, out = np.inf, None
    for _ in range(repeats):
        start = time.process_time()
        out = fn()
        best = min(best, time.process_time() - start)
    return best, out


def stages(points: int, repeats: int) -> None:
    from servoelastic.aero.model import aerodynamics

    try:  # the study's: from the odd part's zeros where the tree has them
        from servoelastic.margins.phase_zeros import smallest_gain_margin_db
    except ImportError:
        from servoelastic.margins.crossovers import smallest_gain_margin_db
    from servoelastic.margins.frequency_response import open_loop
    from servoelastic.margins.margins import loop_margins
    from servoelastic.model.build import channel_model
    from servoelastic.stability.analysis import analyse_channel
    from servoelastic.structure.modes import free_free_modes
    from servoelastic.study.onsets import lowest_onsets

    vehicle = load_case(
        None,
        [
            "analysis.bending_modes=6",
            *PITCH_ONLY,
            f"analysis.dynamic_pressure.points={points}",
        ],
    )
    a = vehicle.analysis
    assert vehicle.flight and vehicle.aerodynamics and a.dynamic_pressure and vehicle.requirements
    grid = a.dynamic_pressure.values()
    t_modes, modes = _cpu(
        lambda: free_free_modes(vehicle.structure, a.bending_modes, a.torsion_modes), repeats
    )
    t_aero, aero = _cpu(
        lambda: aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station), repeats
    )
    t_model, model = _cpu(lambda: channel_model(vehicle, modes, aero, "pitch"), repeats)
    t_onsets, _ = _cpu(lambda: lowest_onsets(model, grid), repeats)
    t_sweep, _ = _cpu(lambda: analyse_channel(model, grid), repeats)
    q_op = vehicle.requirements.operating_dynamic_pressure
    t_margin, _ = _cpu(lambda: smallest_gain_margin_db(open_loop(model, q_op)), repeats)
    t_full, _ = _cpu(lambda: loop_margins(open_loop(model, q_op)), repeats)
    total = t_modes + t_aero + t_model + t_onsets
    print(
        f"pitch channel, six bending modes, no torsion, {points}-point grid "
        f"(CPU, best of {repeats}):"
    )
    for name, t in (
        ("modes", t_modes),
        ("aerodynamics", t_aero),
        ("channel model", t_model),
        ("onsets (exact pencils)", t_onsets),
        ("  [run's sweep + crossings]", t_sweep),
        ("smallest |GM| at operating", t_margin),
        ("  [run's loop_margins]", t_full),
    ):
        print(f"  {name:30s} {t * 1e3:8.1f} ms")
    print(f"  per case without the margins   {total * 1e3:8.1f} ms  (goal <= 30 ms)")
    print(f"  per case with the margins      {(total + t_margin) * 1e3:8.1f} ms")


def reuse(repeats: int) -> None:
    document = read_toml(bundled_case_path())
    base = ["analysis.bending_modes=6", *PITCH_ONLY]
    nominal = document["structure"]["bending_stiffness"]

    def sample(k: int, structure_only: bool, shared: Reuse) -> None:
        factor = 1.0 + 0.01 * k
        sets = [*base, f"structure.bending_stiffness={[v * factor for v in nominal]!r}"]
        if not structure_only:  # a fin moved: aerodynamics and modes both change
            sets.append(f"aerodynamics.fin_set.0.span={0.36 * factor!r}")
        channel_quantities(load_case_document(document, "example", sets), shared)

    for label, structure_only in (("every input changes", False), ("structure only", True)):
        shared = Reuse()
        t, _ = _cpu(lambda s=structure_only, r=shared: [sample(k, s, r) for k in range(8)], 1)
        print(
            f"channel_quantities, pitch+yaw, {label}: {t / 8 * 1e3:.1f} ms CPU per sample "
            f"(aerodynamics reused {shared.hits['aero']} of 8)"
        )


def marginal(repeats: int, small: int = 20, large: int = 120) -> float:
    """CPU per sample at the margin of a study of the bundled example as it is (every
    channel; the pitch gain and the bending stiffness sampled, ``chunk_size = 4``; one
    worker, in this process): the chunks of ``large`` samples minus those of ``small``, per
    sample, best of ``repeats``. Issue 28's goal: at most 10 ms."""
    import dataclasses

    from servoelastic.study.evaluate import evaluate_chunk
    from servoelastic.study.run import prepare_study

    with tempfile.TemporaryDirectory() as tmp:
        case = Path(tmp) / "bench.toml"
        case.write_text(bundled_case_path().read_text() + STUDY)
        spec = prepare_study(case, [], samples=small)

    def cpu(samples: int) -> float:
        sized = dataclasses.replace(spec, design=dataclasses.replace(spec.design, samples=samples))
        start = time.process_time()
        for chunk in range(sized.chunks):
            evaluate_chunk(sized, chunk)
        return time.process_time() - start

    cpu(4)  # warm: imports, first calls
    best = np.inf
    for _ in range(repeats):
        best = min(best, (cpu(large) - cpu(small)) / (large - small))
    print(
        f"a study sample of the bundled example (channels {', '.join(spec.channels)}; "
        f"pitch gain and bending stiffness sampled; one worker), CPU at the margin "
        f"({large} samples against {small}): {best * 1e3:.1f} ms (goal <= 10 ms)"
    )
    # the machine's speed moves by a factor of two within a day: the sample beside the
    # reference workload of bench_run.py, measured just after it
    from bench_run import reference_cpu

    reference = reference_cpu()
    print(
        f"  the reference workload of bench_run.py just after: {reference:.2f} s CPU; the "
        f"sample is {best * 1e3 / reference:.2f} ms per second of it"
    )
    emit("study_sample_marginal_cpu", best * 1e3, "ms", 10.0, "study sample at the margin")
    return best


#: the stages ``--sample-stages`` times: (module, function, label), outermost first
SAMPLE_STAGES = (
    ("servoelastic.case.load", "load_case_document", "loading the case with the overrides"),
    ("servoelastic.study.evaluate", "sample_values", "the sample's values"),
    ("servoelastic.study.evaluate", "_model", "the channel models (pitch, roll)"),
    ("servoelastic.study.onsets", "lowest_onsets", "the lowest onsets (pitch)"),
    ("servoelastic.stability.structural", "deflate_structural", "  structural deflation"),
    ("servoelastic.stability.exact", "flutter_candidates", "  flutter candidates"),
    ("servoelastic.stability.bialternate", "candidates", "    the pencil's QZ"),
    ("servoelastic.stability.bialternate", "reduced_pencil", "      of which the reduction"),
    ("servoelastic.stability.bialternate", "shifted_candidates", "    one standard eigenproblem"),
    ("servoelastic.stability.exact", "_axis_pairs", "  axis pairs and Newton"),
    ("servoelastic.stability.exact", "divergence_crossings", "  divergence (det pencil)"),
    ("servoelastic.margins.crossovers", "smallest_gain_margin_db", "the smallest |GM|, on a grid"),
    ("servoelastic.margins.crossovers", "response_and_evaluator", "  frequency grid and Schur"),
    ("servoelastic.margins.crossovers", "phase_crossovers", "  phase crossovers (Brent)"),
    ("servoelastic.margins.phase_zeros", "smallest_gain_margin_db", "the smallest |GM|, by zeros"),
    ("servoelastic.margins.phase_zeros", "odd_part_zeros", "  the odd part's zeros (QZ)"),
    ("servoelastic.margins.phase_zeros", "brent", "  the candidates' brackets (Brent)"),
    ("servoelastic.margins.frequency_response", "SchurLoop.at", "  L(j w) at one frequency"),
    ("servoelastic.margins.phase_zeros", "loop_at", "  L's evaluator by LU (set-up)"),
    ("servoelastic.stability.structural", "_null_space", "  a null space (one SVD)"),
    ("servoelastic.study.reuse", "yaw_mirrors_pitch", "whether yaw mirrors pitch"),
)


def sample_stages(samples: int = 200) -> None:
    """CPU per sample of each stage of the marginal study's samples (chunks after the
    first; each stage's function wrapped by a timer, so a stage includes what it calls),
    and its calls per sample. A stage ``Class.method`` wraps the class's method."""
    import dataclasses
    import importlib
    from collections import Counter

    from servoelastic.study.evaluate import evaluate_chunk
    from servoelastic.study.run import prepare_study

    spent: Counter[str] = Counter()
    calls: Counter[str] = Counter()

    def timed(function: Callable[..., Any], label: str) -> Callable[..., Any]:
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            start = time.process_time()
            calls[label] += 1
            try:
                return function(*args, **kwargs)
            finally:
                spent[label] += time.process_time() - start

        return wrapper

    originals = []
    shown = []
    for module_name, path, label in SAMPLE_STAGES:
        try:  # a stage the tree does not have (the parent of a change) is left out
            owner: Any = importlib.import_module(module_name)
            *outer, name = path.split(".")
            for part in outer:
                owner = getattr(owner, part)
            original = vars(owner)[name] if isinstance(owner, type) else getattr(owner, name)
        except (ImportError, AttributeError, KeyError):
            continue
        shown.append(label)
        originals.append((owner, name, original))
        setattr(owner, name, timed(getattr(owner, name), label))
    try:
        with tempfile.TemporaryDirectory() as tmp:
            case = Path(tmp) / "bench.toml"
            case.write_text(bundled_case_path().read_text() + STUDY)
            spec = prepare_study(case, [], samples=samples)
        spec = dataclasses.replace(spec, design=dataclasses.replace(spec.design, samples=samples))
        evaluate_chunk(spec, 0)  # warm; the stages of the later chunks are counted
        spent.clear()
        start = time.process_time()
        for chunk in range(1, spec.chunks):
            evaluate_chunk(spec, chunk)
        total = time.process_time() - start
    finally:
        for owner, name, original in originals:
            setattr(owner, name, original)
    counted = samples - spec.chunk_size
    print(
        f"stages of a sample ({counted} samples, CPU and calls per sample; a stage includes "
        f"its callees):"
    )
    print(f"  {'whole sample':40s} {total / counted * 1e3:6.2f} ms")
    for label in shown:
        print(
            f"  {label:40s} {spent[label] / counted * 1e3:6.2f} ms "
            f"{calls[label] / counted:6.2f} calls"
        )


def _pool_start() -> float:
    # what a pool costs before the first sample: spawning and importing the workers
    from servoelastic.study.executors import run_pool
    from servoelastic.study.run import prepare_study

    with tempfile.TemporaryDirectory() as tmp:
        case = Path(tmp) / "bench.toml"
        case.write_text(bundled_case_path().read_text() + STUDY)
        spec = prepare_study(case, [*PITCH_ONLY, "analysis.dynamic_pressure.points=2"], samples=2)
        start = time.perf_counter()
        list(run_pool(spec, [0, 0], 2))
        return time.perf_counter() - start


def _busy(n: int) -> int:
    total = 0
    for i in range(n):
        total += i * i
    return total


def _machine_ratio() -> float:
    """What the machine gives a second process right now: the speed-up of a pure-Python
    busy loop on 2 processes over 1 (2.0 on two idle cores; less when the cores are shared
    with other work). The study's ratio is to be read against it."""
    from concurrent.futures import ProcessPoolExecutor

    walls = {}
    for workers in (1, 2):
        with ProcessPoolExecutor(workers) as pool:
            list(pool.map(_busy, [10] * workers))  # started
            start = time.perf_counter()
            list(pool.map(_busy, [2_000_000] * 8))
            walls[workers] = time.perf_counter() - start
    return walls[1] / walls[2]


def _chunks_wall(spec: Any, workers: int) -> float:
    from servoelastic.study.executors import run_chunks

    start = time.perf_counter()
    for _ in run_chunks(spec, list(range(spec.chunks)), workers, None):
        pass
    return time.perf_counter() - start


def _import_wall(modules: str) -> float:
    import subprocess
    import sys

    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", f"import {modules}"], check=True)
    return time.perf_counter() - start


def throughput(samples: int) -> None:
    import dataclasses
    import os
    import pickle

    from servoelastic.study.run import prepare_study, run_study

    print(f"load average before the runs: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print(f"2-worker pool start-up and one tiny chunk each: {_pool_start():.2f} s wall")

    with tempfile.TemporaryDirectory() as tmp:
        case = Path(tmp) / "bench.toml"
        case.write_text(bundled_case_path().read_text() + STUDY)
        spec = prepare_study(case, ["analysis.bending_modes=6", *PITCH_ONLY], samples=samples)
        print(f"pickled study spec sent with each chunk: {len(pickle.dumps(spec))} bytes")
        base = min(_import_wall("numpy, scipy.linalg") for _ in range(3))
        stats = min(_import_wall("numpy, scipy.linalg, scipy.stats") for _ in range(3))
        print(
            f"importing scipy.stats in a fresh process (preloaded by the pool's server): "
            f"{stats - base:.2f} s wall"
        )
        rates = {}
        for workers in (1, 2):
            start = time.perf_counter()
            run_study(spec, Path(tmp) / f"w{workers}", workers=workers)
            wall = time.perf_counter() - start
            rates[workers] = samples / wall
            print(
                f"run_study, {samples} samples, {workers} worker(s): {wall:.2f} s wall, "
                f"{rates[workers]:.2f} samples/s (pool start-up, store and summary included)"
            )
        print(f"throughput ratio 2 workers / 1 worker: {rates[2] / rates[1]:.2f}")
        # the marginal rate: the chunks of 3N samples minus those of N, which cancels the
        # fixed costs (pool start-up, each worker's first chunk)
        small = spec
        large = dataclasses.replace(
            spec, design=dataclasses.replace(spec.design, samples=3 * samples)
        )
        marginal = {}
        for workers in (1, 2):
            extra = _chunks_wall(large, workers) - _chunks_wall(small, workers)
            marginal[workers] = 2 * samples / extra
            print(
                f"marginal rate, {workers} worker(s): {marginal[workers]:.1f} samples/s "
                f"({extra / (2 * samples) * 1e3:.1f} ms wall per sample)"
            )
        print(f"marginal ratio 2 workers / 1 worker: {marginal[2] / marginal[1]:.2f}")
        machine = _machine_ratio()
        print(
            f"the machine's own ratio (a busy loop on 2 processes / 1): {machine:.2f}; "
            f"the study's marginal ratio is {marginal[2] / marginal[1] / machine:.2f} of it"
        )
        print(f"load average after the runs: {os.getloadavg()[0]:.1f}")


def _evaluators_against_extended_precision() -> None:
    """``L(j w)`` by ``phase_zeros.loop_at`` (LU) and by ``SchurLoop`` against extended
    precision, at the test's points (a crossover of each loop, 0.01 rad/s spinning)."""
    import sys

    from servoelastic.cli.margins import build_loop_models
    from servoelastic.margins import phase_zeros
    from servoelastic.margins.frequency_response import SchurLoop, open_loop

    # the test's reference (tests/extended_precision.py)
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    from extended_precision import extended_precision_L

    points = (
        ([], "pitch", 60e3, 29.99),
        ([], "roll", 40e3, 56.0),
        (["flight.roll_rate=20"], "pitch_yaw", 60e3, 30.0),
        (["flight.roll_rate=20"], "pitch_yaw", 10e3, 0.01),
        (["flight.roll_rate=20"], "pitch_yaw", 50e3, 0.01),
    )
    print("  L(j w) against extended precision (relative error: LU, Schur form):")
    for overrides, channel, q, w in points:
        loop = open_loop(build_loop_models(load_case(None, overrides))[channel], q)
        reference = extended_precision_L(loop, 1j * w)
        lu = phase_zeros.loop_at(loop)(1j * w)
        schur = SchurLoop.from_loop(loop).at(1j * w)
        print(
            f"    {channel} {'spinning ' if overrides else ''}at {q / 1e3:g} kPa, {w:g} rad/s: "
            f"{abs(lu - reference) / abs(reference):.1e}, "
            f"{abs(schur - reference) / abs(reference):.1e}"
        )


def phase_zeros_against_grid() -> None:
    """The odd part's zeros against the frequency grid on the bundled loops (``--phase-zeros``)."""
    from servoelastic.cli.margins import build_loop_models
    from servoelastic.margins import crossovers, phase_zeros
    from servoelastic.margins.frequency_response import open_loop, response_and_evaluator

    loops = []
    for overrides, channels, points in (
        ([], None, 41),
        (["flight.roll_rate=20"], ("pitch_yaw",), 11),
    ):
        vehicle = load_case(None, overrides)
        top = float(vehicle.analysis.dynamic_pressure.values()[-1])  # type: ignore[union-attr]
        for name, model in build_loop_models(vehicle).items():
            if channels is None or name in channels:
                loops += [open_loop(model, float(q)) for q in np.linspace(0.0, top, points)]
    from servoelastic.margins.frequency_response import _balancing, default_frequency_range

    compared = singular = squared = 0
    worst_w = worst_db = worst_axis = worst_zero = 0.0
    lowest, highest = np.inf, 0.0
    forms: dict[str, list[int]] = {}  # per channel: loops on the n + 1 rows, loops
    floor, norm_a2 = np.inf, 0.0
    t_grid = t_zeros = t_own = t_square = 0.0
    for loop in loops:
        omega_min = default_frequency_range(loop)[0]
        d = _balancing(loop)
        if hasattr(phase_zeros, "SQUARED_RTOL"):  # the zeros of (A^2, B, C) and of the 2n form
            start = time.process_time()
            for _ in range(5):
                phase_zeros.odd_part_zeros(loop, d)
            t_own += (time.process_time() - start) / 5
            start = time.process_time()
            for _ in range(5):
                phase_zeros.odd_part_zeros(loop, d, omega_min)
            t_square += (time.process_time() - start) / 5
            A2 = (loop.A * (d[None, :] / d[:, None])) @ (loop.A * (d[None, :] / d[:, None]))
            used = (
                np.finfo(float).eps * np.linalg.norm(A2) <= phase_zeros.SQUARED_RTOL * omega_min**2
            )
            squared += bool(used)
            forms.setdefault(loop.channel, [0, 0])[0] += bool(used)
            forms[loop.channel][1] += 1
            floor = min(floor, omega_min)
            norm_a2 = max(norm_a2, float(np.linalg.norm(A2)))
        start = time.process_time()
        response, evaluate = response_and_evaluator(loop)
        grid = crossovers.phase_crossovers(evaluate, response.omega, response.response)
        t_grid += time.process_time() - start
        start = time.process_time()
        found = phase_zeros.phase_crossovers(loop)
        t_zeros += time.process_time() - start
        if found is None:
            singular += 1
            continue
        if len(found) != len(grid):
            print(f"  differ: {loop.channel} at {loop.dynamic_pressure:.6g} Pa: {found} {grid}")
            continue
        try:  # the zeros phase_crossovers used
            zeros = phase_zeros.odd_part_zeros(loop, d, omega_min)
        except TypeError:  # a tree before the zeros of (A^2, B, C)
            zeros = phase_zeros.odd_part_zeros(loop, d)
        assert zeros is not None
        for (w, value), (w_grid, value_grid) in zip(found, grid, strict=True):
            compared += 1
            lowest, highest = min(lowest, w), max(highest, w)
            worst_w = max(worst_w, abs(w - w_grid) / w_grid)
            gm, gm_grid = crossovers.gain_margin_db(value), crossovers.gain_margin_db(value_grid)
            worst_db = max(worst_db, abs(gm - gm_grid))
            z = zeros[np.argmin(np.abs(zeros - 1j * w))]
            worst_axis = max(worst_axis, abs(z.real) / abs(z))
            worst_zero = max(worst_zero, abs(z.imag - w) / w)
    print(
        f"phase crossovers on {len(loops)} bundled loops: {compared} compared, {singular} loops "
        f"with a singular pencil (left to the grid); largest differences: frequency "
        f"{worst_w:.2g} relative, gain margin {worst_db:.2g} dB; the crossovers' zeros within "
        f"{worst_axis:.2g} relative of the axis and within {worst_zero:.2g} relative of the "
        f"crossover in frequency; the crossovers from {lowest:.4g} to {highest:.4g} rad/s"
    )
    print(
        f"  CPU per loop: the grid {t_grid / len(loops) * 1e3:.2f} ms (frequency response "
        f"and crossovers), the zeros {t_zeros / len(loops) * 1e3:.2f} ms"
    )
    if hasattr(phase_zeros, "pencil_eigvals"):
        import scipy.linalg

        loop = next(lp for lp in loops if lp.channel == "pitch" and lp.dynamic_pressure > 0)
        n = loop.n_states
        M = np.zeros((n + 1, n + 1))
        M[:n, :n], M[:n, n], M[n, :n] = loop.A @ loop.A, loop.B, loop.C
        N = np.diag([1.0] * n + [0.0])
        cpu = {}
        for name, call in (
            ("scipy.linalg.eigvals", lambda: scipy.linalg.eigvals(M, N, homogeneous_eigvals=True)),
            ("stability.eigen.pencil_eigvals", lambda: phase_zeros.pencil_eigvals(M, N)),
        ):
            cpu[name] = _cpu(lambda call=call: [call() for _ in range(200)], 3)[0] / 200
        print(
            "  one QZ of "
            + f"{n + 1} rows (the pitch loop's (A^2, B, C)), CPU per call, best of 3 x 200: "
            + ", ".join(f"{k} {v * 1e6:.0f} us" for k, v in cpu.items())
        )
    if hasattr(phase_zeros, "loop_at"):
        _evaluators_against_extended_precision()
    if hasattr(phase_zeros, "SQUARED_RTOL"):
        print(
            f"  {squared} of {len(loops)} loops on the n + 1 rows of (A^2, B, C), the others on "
            f"the odd part's 2n + 1 (their range reaches too low); the zeros alone, CPU per "
            f"loop, mean of 5: the 2n + 1 rows {t_own / len(loops) * 1e3:.3f} ms, as used "
            f"{t_square / len(loops) * 1e3:.3f} ms"
        )
        print(
            "  on the n + 1 rows, per channel: "
            + ", ".join(f"{k} {u} of {n}" for k, (u, n) in forms.items())
            + f"; the ranges' lowest bottom {floor:.3g} rad/s, the largest |A^2| (balanced, "
            f"Frobenius) {norm_a2:.3g} 1/s^2"
        )


def candidates_on_samples(samples: int = 60, rounds: int = 5) -> None:
    """The flutter candidates of a study's own pitch pencils three ways, interleaved
    (``--candidates``): the full bialternate pencil's QZ (``run``'s), the reduced pencil's
    QZ, and the standard eigenproblem about the range's middle that a sample uses
    (``bialternate.shifted_candidates``)."""
    import dataclasses

    from servoelastic.stability import bialternate, exact
    from servoelastic.study.evaluate import evaluate_chunk
    from servoelastic.study.run import prepare_study

    pencils = []
    lowest = exact.lowest_onsets

    def kept(deflation: Any, q_min: float, q_max: float, **kwargs: Any) -> Any:
        pencils.append((np.array(deflation.A0), np.array(deflation.A1), q_min, q_max))
        return lowest(deflation, q_min, q_max, **kwargs)

    with tempfile.TemporaryDirectory() as tmp:
        case = Path(tmp) / "bench.toml"
        case.write_text(bundled_case_path().read_text() + STUDY)
        spec = prepare_study(case, [], samples=samples)
    spec = dataclasses.replace(spec, design=dataclasses.replace(spec.design, samples=samples))
    exact.lowest_onsets = kept  # type: ignore[assignment]
    try:
        for chunk in range(spec.chunks):
            evaluate_chunk(spec, chunk)
    finally:
        exact.lowest_onsets = lowest  # type: ignore[assignment]
    ways: dict[str, Callable[..., Any]] = {
        "the full pencil's QZ": lambda A0, A1, lo, hi: bialternate.candidates(A0, A1),
        "the reduced pencil's QZ": lambda A0, A1, lo, hi: bialternate.candidates(
            A0, A1, reduced=True
        ),
        "one standard eigenproblem": lambda A0, A1, lo, hi: bialternate.shifted_candidates(
            A0, A1, lo + exact.SHIFTS[0] * (hi - lo), hi - lo
        ),
    }
    spent: dict[str, list[float]] = {name: [] for name in ways}
    for _ in range(rounds):
        for name, way in ways.items():
            start = time.process_time()
            for pencil in pencils:
                way(*pencil)
            spent[name].append((time.process_time() - start) / len(pencils) * 1e3)
    states = pencils[0][0].shape[0]
    print(f"flutter candidates of {len(pencils)} sample pencils ({states} states), CPU per pencil:")
    for name, values in spent.items():
        shown = " ".join(f"{v:.2f}" for v in values)
        print(f"  {name:28s} median {np.median(values):.2f} ms ({rounds} rounds: {shown})")
    # what a sample keeps (exact.flutter_candidates), with the shifts and with the full QZ
    worst, differ, found = 0.0, 0, 0
    for A0, A1, lo, hi in pencils:
        full = exact.flutter_candidates(A0, A1, lo, hi)
        shifted = exact.flutter_candidates(A0, A1, lo, hi, reduced=True)
        found += full.size
        if full.size != shifted.size:
            differ += 1
        elif full.size:
            worst = max(worst, float(np.max(np.abs(full - shifted))) / max(hi - lo, 1.0))
    print(
        f"  the candidates a sample keeps: {found} from the full pencil's QZ; {differ} pencils "
        f"with another number from the shifted eigenproblem; the largest difference "
        f"{worst:.2g} of the range"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=48)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument(
        "--sample-stages",
        action="store_true",
        help="print only the marginal figure and the CPU per sample of each stage of it",
    )
    parser.add_argument(
        "--phase-zeros", action="store_true", help="only the gain margin's zeros against the grid"
    )
    parser.add_argument(
        "--candidates",
        action="store_true",
        help="only the flutter candidates of the samples' pencils, three ways, interleaved",
    )
    args = parser.parse_args()
    if args.candidates:
        with threadpool_limits(1):
            candidates_on_samples()
        return
    if args.phase_zeros:
        with threadpool_limits(1):
            phase_zeros_against_grid()
        return
    # scipy's own OpenBLAS must be loaded before the limit, or it keeps a thread per core
    import scipy.linalg  # noqa: F401

    with threadpool_limits(1):
        marginal(args.repeats)
        if args.sample_stages:
            sample_stages()
            return
        stages(401, args.repeats)
        stages(101, args.repeats)
        reuse(args.repeats)
    throughput(args.samples)


if __name__ == "__main__":
    main()

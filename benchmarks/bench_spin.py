"""Benchmark: the spinning case's stability stages (docs/spin.md, "Cost"; issue 28 item 2).

Prints (no assertions, not a test), for the bundled example at ``flight.roll_rate = 20``
rad/s (the coupled ``pitch_yaw`` channel, 32 states, 30 after deflation; 401 points to
600 kPa), BLAS on one thread, CPU time (best of ``--repeats``) of:

- ``whirl``: the spin verdict's ten whirl-onset searches
  (``flight.spin.vehicle_spin_verdict``);
- ``gain study``: ``stability.gain_study.gain_study`` of the channel over the case's 11
  gains;
- ``sweep real`` / ``sweep half``: ``stability.sweep.sweep_roots`` of the channel, by the
  real eigen solves and with ``half_size=True`` (the half-size complex form,
  ``stability.axisymmetric``), and the largest difference of their roots relative to the
  spectral radius;
- with ``--fins``, ``fin gain study``: the same study of the pitch channel of the bundled
  example with an 8-mode coupled G10 plate on its fins (32 states; ``bench_fins.py``);
- with ``--envelope N``: ``flight.envelope.envelope_analysis`` of the spinning case ``N``
  times each way, alternating, with the local crossings' Newton iterations on the
  half-size complex form where it is clear (``flight.envelope_local.HALF_CLEAR_RATIO``,
  the default) and on the real pencil throughout (the ratio set to 0): the median and
  fastest CPU of each, the Newton passes (``stability.exact._newton`` calls) on each
  size, and the largest relative change of any crossing's dynamic pressure or frequency;
- with ``--kept N [--set K=V ...]``: ``job.pipeline.run_pipeline`` of the spinning case
  ``N`` times each way, alternating, with the structural deflations kept by their pencils'
  bits (``stability.structural.deflate_structural``, the default) and each one computed:
  the median and fastest CPU of each, the deflations asked for and the distinct pencils,
  whether ``results.json``'s text is the same both ways, and the calls and CPU of
  ``model.pitch.pitch_aero_matrix`` in one more run (``--set flight.roll_rate=0``: the
  plain case).

The script runs on any checkout (``PYTHONPATH=<checkout>/src``): a stage the checkout does
not have (``half_size``) is skipped, so the parent commit and a change can be timed back to
back. BENCHMARK-RESULT lines: ``spin_whirl_cpu``, ``spin_gain_study_cpu``,
``spin_sweep_half_over_real`` (no goals: the pipeline's figure is ``bench_run.py``'s
``spin_cpu_over_plain``).

Run: ``python benchmarks/bench_spin.py [--repeats N] [--fins] [--envelope N | --kept N]
[--set K=V ...]``.
"""

from __future__ import annotations

import argparse
import os

import numpy as np
from threadpoolctl import threadpool_limits

from bench_result import cpu, emit


def spinning_case(roll_rate: float = 20.0, overrides: tuple[str, ...] = ()):  # type: ignore[no-untyped-def]
    """The bundled example at ``roll_rate`` (rad/s), with ``overrides`` (``K=V``) after it:
    vehicle, modes, pitch_yaw model."""
    from servoelastic.aero.model import aerodynamics
    from servoelastic.cli.common import load_vehicle
    from servoelastic.model.build import channel_models
    from servoelastic.structure.modes import free_free_modes

    vehicle = load_vehicle(None, [f"flight.roll_rate={roll_rate}", *overrides])
    analysis = vehicle.analysis
    modes = free_free_modes(vehicle.structure, analysis.bending_modes, analysis.torsion_modes)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    return vehicle, modes, channel_models(vehicle, modes, aero)["pitch_yaw"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--fins", action="store_true", help="also the 8-mode fin gain study")
    parser.add_argument(
        "--envelope", type=int, default=0, metavar="N", help="envelope, half-size Newton or not"
    )
    parser.add_argument(
        "--set", dest="overrides", action="append", default=[], help="K=V (--envelope, --kept)"
    )
    parser.add_argument(
        "--kept", type=int, default=0, metavar="N", help="pipeline, deflations kept or not"
    )
    args = parser.parse_args()
    if args.kept:
        kept(args.kept, tuple(args.overrides))
        return
    if args.envelope:
        envelope(args.envelope, tuple(args.overrides))
        return
    from servoelastic.flight.spin import vehicle_spin_verdict
    from servoelastic.stability.gain_study import gain_study
    from servoelastic.stability.sweep import sweep_roots

    vehicle, modes, model = spinning_case()
    grid = vehicle.analysis.dynamic_pressure.values()
    gains = vehicle.analysis.gain_sweep.values
    print(f"load average {os.getloadavg()[0]:.2f}; pitch_yaw {model.n_states} states")
    with threadpool_limits(1):
        whirl = cpu(lambda: vehicle_spin_verdict(vehicle, modes, model), args.repeats)
        study = cpu(lambda: gain_study(model, gains, grid), args.repeats)
        real = cpu(lambda: sweep_roots(model, grid), args.repeats)
        print(f"whirl (10 onset searches): {whirl:.3f} s CPU")
        print(f"gain study ({len(gains)} gains, {grid.size} points): {study:.3f} s CPU")
        print(f"sweep real: {real:.3f} s CPU")
        emit("spin_whirl_cpu", whirl, "s", None, "spin verdict's whirl searches, CPU")
        emit("spin_gain_study_cpu", study, "s", None, "spinning channel's gain study, CPU")
        try:
            half_sweep = sweep_roots(model, grid, half_size=True)  # type: ignore[call-arg]
        except TypeError:
            print("sweep half: not in this checkout")
        else:
            half = cpu(lambda: sweep_roots(model, grid, half_size=True), args.repeats)  # type: ignore[call-arg]
            full = sweep_roots(model, grid)
            rho = np.max(np.abs(full.roots), axis=1, keepdims=True)
            worst = float(np.max(np.abs(half_sweep.roots - full.roots) / rho))
            same = half_sweep.branch_labels == full.branch_labels
            print(
                f"sweep half: {half:.3f} s CPU, {half / real:.2f} x real; largest root change "
                f"{worst:.2g} of the spectral radius; same branch names: {same}"
            )
            emit("spin_sweep_half_over_real", half / real, "x real sweep", None)
        if args.fins:
            import bench_fins
            from servoelastic.aero.model import aerodynamics
            from servoelastic.model.build import channel_models
            from servoelastic.structure.modes import free_free_modes

            fin_vehicle = bench_fins.bench_vehicle(coupled_modes=8)
            a = fin_vehicle.analysis
            fin_modes = free_free_modes(fin_vehicle.structure, a.bending_modes, a.torsion_modes)
            fin_aero = aerodynamics(
                fin_vehicle.aerodynamics, fin_vehicle.flight, fin_modes.cg_station
            )
            pitch = channel_models(fin_vehicle, fin_modes, fin_aero)["pitch"]
            fin_grid = a.dynamic_pressure.values()
            fin = cpu(lambda: gain_study(pitch, a.gain_sweep.values, fin_grid), args.repeats)
            print(f"fin gain study (pitch, {pitch.n_states} states): {fin:.3f} s CPU")
            emit("fin_gain_study_cpu", fin, "s", None, "8-mode fin pitch gain study, CPU")


def envelope(pairs: int, overrides: tuple[str, ...] = ()) -> None:
    """``envelope_analysis`` of the spinning case (``overrides`` after its roll rate) with
    Newton's method on the half-size form (where clear) and on the real pencil,
    alternately ``pairs`` times each."""
    import statistics
    import time
    from collections import Counter

    from servoelastic.flight import envelope_local
    from servoelastic.flight.envelope import envelope_analysis
    from servoelastic.stability import exact

    vehicle, modes, _ = spinning_case(overrides=overrides)
    default = envelope_local.HALF_CLEAR_RATIO
    newton = exact._newton
    sizes: Counter[tuple[str, int]] = Counter()
    ways = {"half-size where clear": default, "real pencil": 0.0}

    def counted(A0, A1, q, root):  # type: ignore[no-untyped-def]
        sizes[(way, A0.shape[0])] += 1
        return newton(A0, A1, q, root)

    times: dict[str, list[float]] = {w: [] for w in ways}
    found = {}
    exact._newton = counted  # type: ignore[assignment]
    try:
        with threadpool_limits(1):
            for k in range(pairs):
                order = list(ways) if k % 2 == 0 else list(ways)[::-1]
                for way in order:
                    envelope_local.HALF_CLEAR_RATIO = ways[way]
                    start = time.process_time()
                    found[way] = envelope_analysis(vehicle, modes)
                    times[way].append(time.process_time() - start)
    finally:
        exact._newton = newton  # type: ignore[assignment]
        envelope_local.HALF_CLEAR_RATIO = default
    print(
        f"envelope_analysis, spinning case {' '.join(overrides)}, {pairs} each, alternating "
        f"(load average "
        f"{os.getloadavg()[0]:.2f}):"
    )
    for way, t in times.items():
        calls = ", ".join(
            f"{n // pairs} of {m} states" for (w, m), n in sorted(sizes.items()) if w == way
        )
        print(
            f"  {way}: median {statistics.median(t):.3f} s, fastest {min(t):.3f} s CPU; "
            f"Newton passes per run (each up to NEWTON_STEPS + 2 eigenproblems): {calls}"
        )
    a, b = (found[w] for w in ways)
    worst = 0.0
    for pa, pb in zip(a.points, b.points, strict=True):
        for name in pa.channels:
            for ca, cb in zip(pa.channels[name], pb.channels[name], strict=True):
                assert (ca.kind, ca.onset, ca.branch) == (cb.kind, cb.onset, cb.branch)
                for x, y in (
                    (ca.dynamic_pressure, cb.dynamic_pressure),
                    (ca.frequency_hz, cb.frequency_hz),
                ):
                    worst = max(worst, abs(x - y) / max(abs(y), 1e-300))
    ratio = statistics.median(times["half-size where clear"]) / statistics.median(
        times["real pencil"]
    )
    print(
        f"  median ratio {ratio:.3f}; the same crossings and names, the largest relative "
        f"change of a dynamic pressure or frequency {worst:.2g}"
    )
    emit("spin_envelope_half_newton_over_real", ratio, "x real pencil", None)


def kept(pairs: int, overrides: tuple[str, ...] = ()) -> None:
    """``run_pipeline`` of the spinning case (``overrides`` after its roll rate) with the
    structural deflations kept and each computed, alternately ``pairs`` times each; and
    the calls of ``model.pitch.pitch_aero_matrix`` a run makes."""
    import statistics
    import time

    from servoelastic.cli.common import load_vehicle
    from servoelastic.job.pipeline import run_pipeline
    from servoelastic.model import pitch, pitch_yaw
    from servoelastic.report.json_text import to_json
    from servoelastic.report.results import CaseSource, results_dict
    from servoelastic.stability import structural

    class Never(dict):  # type: ignore[type-arg]
        """A store that keeps nothing: every deflation computed."""

        def __setitem__(self, key: object, value: object) -> None:
            asked[0] += 1

    vehicle = load_vehicle(None, ["flight.roll_rate=20", *overrides])
    store = structural._KEPT
    asked = [0]
    distinct: set[bytes] = set()
    original = structural._deflate
    aero_matrix = pitch.pitch_aero_matrix
    aero_calls = [0, 0.0]

    deflating = {"kept": [0, 0.0], "each computed": [0, 0.0]}  # calls, CPU (s)

    def counted(a0, a1):  # type: ignore[no-untyped-def]
        distinct.add(a0.tobytes() + a1.tobytes())
        start = time.process_time()
        out = original(a0, a1)
        deflating[way][0] += 1
        deflating[way][1] += time.process_time() - start
        return out

    def counted_aero(*args):  # type: ignore[no-untyped-def]
        start = time.process_time()
        out = aero_matrix(*args)
        aero_calls[0] += 1
        aero_calls[1] += time.process_time() - start
        return out

    ways = {"kept": store, "each computed": Never()}
    times: dict[str, list[float]] = {w: [] for w in ways}
    texts = {}
    try:
        with threadpool_limits(1):
            run_pipeline(vehicle)  # imports and first calls, not timed
            for k in range(pairs):
                for way in list(ways) if k % 2 == 0 else list(ways)[::-1]:
                    structural._KEPT = ways[way]
                    store.clear()
                    structural._deflate = counted
                    start = time.process_time()
                    result = run_pipeline(vehicle)
                    times[way].append(time.process_time() - start)
                    texts[way] = to_json(results_dict(result, CaseSource(None), []))
            structural._KEPT, structural._deflate = store, original
            pitch.pitch_aero_matrix = pitch_yaw.pitch_aero_matrix = counted_aero  # type: ignore[assignment]
            run_pipeline(vehicle)
    finally:
        structural._KEPT = store
        structural._deflate = original
        pitch.pitch_aero_matrix = pitch_yaw.pitch_aero_matrix = aero_matrix  # type: ignore[assignment]
    print(f"run_pipeline, spinning case {' '.join(overrides)}, {pairs} each, alternating "
          f"(load average {os.getloadavg()[0]:.2f}):")  # fmt: skip
    for way, t in times.items():
        print(f"  {way}: median {statistics.median(t):.3f} s, fastest {min(t):.3f} s CPU")
    print(
        f"  deflations asked for per run {asked[0] // pairs}, of {len(distinct)} distinct "
        f"pencils; results.json the same text: {texts['kept'] == texts['each computed']}"
    )
    for way, (calls, spent) in deflating.items():
        print(f"  {way}: {calls // pairs} deflations computed a run, {spent / pairs:.3f} s CPU")
    ratio = statistics.median(times["kept"]) / statistics.median(times["each computed"])
    print(f"  median ratio {ratio:.3f}")
    print(f"  pitch_aero_matrix: {aero_calls[0]} calls a run, {aero_calls[1]:.3f} s CPU")


if __name__ == "__main__":
    main()

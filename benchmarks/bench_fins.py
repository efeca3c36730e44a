"""Benchmark: the isolated fin flutter's cost (docs/fins.md).

Prints (no assertions, not a test), for the bundled example's tail fin with a 3.2 mm G10
plate (``E`` 18.6 GPa, ``nu`` 0.12, 1850 kg/m^3) at its flight condition (Mach 4.7,
1400 m/s) and sweep grid (401 points to 600 kPa), BLAS on one thread, CPU time (best of
``--repeats``) of each stage for each mode count:

- ``modes``: the plate's in-vacuo modes (``fins.modes.fin_modes``, the other half of the
  issue, shown for scale);
- ``aero``: the generalised aerodynamic matrices (``fins.aero.fin_aero``);
- ``flutter``: the model, the tracked sweep and the refined crossings
  (``analysis.fins.isolated_fin_flutter`` without the modes);
- ``exact``: the same model's exact bialternate crossings, for comparison.

Then, subsonic (Mach 0.5, 170 m/s, the same grid): ``dlm+fit``, the doublet-lattice forces at
the fitted reduced frequencies and Roger's fit (``fins.flutter_subsonic.subsonic_fit``), and
``flutter``, the whole isolated analysis with them (``analysis.fins.isolated_fin_flutter``).


``--basis``: the reduced coupled basis' table (docs/fins.md, "Reduced coupled basis"): the
lowest coupled onsets with ``plate.coupled_modes`` = 8, 6, 4, 3, 2, 1 on the 3.2 mm plate and
a 2 mm one, their largest offset from every mode coupled, and on the 3.2 mm plate the whole
run's CPU time against the rigid-fin run's.

Then the coupled run (docs/fins.md, "Coupled with the body"): ``run_pipeline`` (every channel's
sweep, crossings, gain study, mode convergence and margins, and the envelope) of the bundled
example with rigid fins, with the same plate at 8 modes uncoupled (``coupled = false``: the
isolated fin analysis and its envelope only) and coupled (``coupled = true``; with
``--coupled-modes N`` only its N lowest modes as states), CPU time of one run each, back to
back, and the load average. ``--no-coupled`` skips it. BENCHMARK-RESULT lines:
``fin_isolated_ms`` (the 8-mode isolated flutter, when 8 is among ``--modes``),
``fin_uncoupled_ratio`` and ``fin_coupled_ratio`` (the issue's goal: at most 1.5 x).

Run: ``python benchmarks/bench_fins.py [--modes 4 8 12] [--repeats N] [--no-coupled]
[--basis] [--coupled-modes N]``.
"""

from __future__ import annotations

import argparse
import os
import time
from dataclasses import replace

import numpy as np
from threadpoolctl import threadpool_limits

from bench_result import cpu, emit
from servoelastic.analysis.fins import fin_channel_model, isolated_fin_flutter
from servoelastic.fins.aero import fin_aero
from servoelastic.fins.flutter import fin_flutter_model
from servoelastic.fins.flutter_subsonic import subsonic_fit
from servoelastic.fins.modes import FinGeometry, fin_modes
from servoelastic.stability.exact import lowest_onsets
from servoelastic.stability.structural import deflate_structural
from servoelastic.vehicle import Vehicle
from servoelastic.vehicle.fins import FinPlate

TAIL = FinGeometry(0.42, 0.19, 0.36, 0.23)
GRID = np.linspace(0.0, 6.0e5, 401)
MACH, SPEED = 4.7, 1400.0
SUB_MACH, SUB_SPEED = 0.5, 170.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--modes", type=int, nargs="+", default=[4, 8, 12])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-coupled", action="store_true")
    parser.add_argument("--basis", action="store_true", help="print the reduced-basis table")
    parser.add_argument("--coupled-modes", type=int, default=None)
    args = parser.parse_args()
    print(f"isolated fin flutter, Mach {MACH}, {SPEED} m/s, {GRID.size}-point grid, CPU ms")
    print(
        f"{'modes':>5} {'states':>6} {'modes ms':>9} {'aero ms':>8} {'flutter ms':>10} "
        f"{'exact ms':>9}  flutter qbar (kPa)"
    )
    isolated_ms = 0.0
    with threadpool_limits(1):
        for n in args.modes:
            plate = FinPlate.isotropic(0.0032, 18.6e9, 0.12, 1850.0, modes=n)
            t_modes = cpu(lambda plate=plate, n=n: fin_modes(TAIL, plate, n), args.repeats)
            modes = fin_modes(TAIL, plate, n)
            t_aero = cpu(lambda modes=modes: fin_aero(modes, MACH), args.repeats)
            t_flutter = cpu(
                lambda modes=modes: isolated_fin_flutter("tail", modes, MACH, SPEED, GRID),
                args.repeats,
            )
            model = fin_channel_model(fin_flutter_model("tail", modes, MACH, SPEED))
            deflation = deflate_structural(model.A0, model.A1)
            t_exact = cpu(
                lambda d=deflation: lowest_onsets(d, float(GRID[0]), float(GRID[-1])),
                args.repeats,
            )
            if n == 8:
                isolated_ms = 1e3 * t_flutter
            result = isolated_fin_flutter("tail", modes, MACH, SPEED, GRID)
            q = result.flutter_dynamic_pressure
            shown = "none" if q is None else f"{q / 1e3:.6g}"
            print(
                f"{n:>5} {2 * n:>6} {1e3 * t_modes:>9.1f} {1e3 * t_aero:>8.1f} "
                f"{1e3 * t_flutter:>10.1f} {1e3 * t_exact:>9.1f}  {shown}"
            )
    print(f"subsonic fin flutter, Mach {SUB_MACH}, {SUB_SPEED} m/s, CPU ms")
    print(
        f"{'modes':>5} {'states':>6} {'dlm+fit ms':>10} {'flutter ms':>10}  fit error  qbar (kPa)"
    )
    with threadpool_limits(1):
        for n in args.modes:
            plate = FinPlate.isotropic(0.0032, 18.6e9, 0.12, 1850.0, modes=n)
            modes = fin_modes(TAIL, plate, n)
            t_fit = cpu(lambda m=modes: subsonic_fit(m, SUB_MACH, SUB_SPEED), args.repeats)
            t_all = cpu(
                lambda m=modes: isolated_fin_flutter("tail", m, SUB_MACH, SUB_SPEED, GRID),
                args.repeats,
            )
            result = isolated_fin_flutter("tail", modes, SUB_MACH, SUB_SPEED, GRID)
            q = result.flutter_dynamic_pressure
            shown = "none" if q is None else f"{q / 1e3:.6g}"
            print(
                f"{n:>5} {6 * n:>6} {1e3 * t_fit:>10.1f} {1e3 * t_all:>10.1f}  "
                f"{result.fit_error:>9.3g}  {shown}"
            )

    envelope_run(args.repeats)
    if isolated_ms:
        emit(
            "fin_isolated_ms", isolated_ms, "ms CPU", None,
            "isolated fin flutter (sweep and crossings), 8 modes, Mach 4.7",
        )  # fmt: skip
    if args.basis:
        basis_table()
    if not args.no_coupled:
        coupled_run(args.coupled_modes)


def envelope_run(repeats: int) -> None:
    """The 3.2 mm, 8-mode fin's matched envelope alone (docs/fins.md, "Across the envelope"):
    :func:`servoelastic.flight.envelope_fins.fin_envelope_crossings` at the bundled example's
    six Mach numbers on their envelope grids, the plate's modes computed beforehand."""
    from servoelastic.analysis.fins import analyse_fin_sets
    from servoelastic.flight.envelope import envelope_grid
    from servoelastic.flight.envelope_fins import fin_envelope_crossings

    vehicle = bench_vehicle()
    spec = vehicle.analysis.envelope
    assert spec is not None
    with threadpool_limits(1):
        fins = analyse_fin_sets(vehicle)
        grids = [(mach, envelope_grid(vehicle, mach)) for mach in spec.mach]

        def run() -> None:
            for mach, grid in grids:
                fin_envelope_crossings(fins, mach, grid, vehicle.temperature_offset)

        took = cpu(run, repeats)
    print(f"isolated fin envelope, {len(grids)} Mach numbers: {1e3 * took:.0f} ms CPU")


def bench_vehicle(thick: float = 0.0032, **options: int | None) -> Vehicle:
    """The bundled example with the bench's G10 plate (``thick`` m, 8 modes, coupled) on
    its tail fin set; ``options`` more plate fields (``coupled_modes``)."""
    from servoelastic.case import load_case

    rigid = load_case(None)
    aero = rigid.aerodynamics
    assert aero is not None
    plate = FinPlate.isotropic(
        thick, 18.6e9, 0.12, 1850.0, damping_ratio=0.02, modes=8, coupled=True, **options
    )
    sets = tuple(replace(fs, plate=plate) for fs in aero.fin_sets)
    return replace(rigid, aerodynamics=replace(aero, fin_sets=sets))


def coupled_run(coupled_modes: int | None) -> None:
    """The bundled example's whole run (one each, back to back) with rigid fins, with the
    8-mode plate uncoupled (the isolated fin analysis only) and coupled with
    ``coupled_modes`` of its modes as states (None: the case default, every mode)."""
    from servoelastic.case import load_case
    from servoelastic.job.pipeline import run_pipeline

    shown = "every mode" if coupled_modes is None else f"coupled_modes = {coupled_modes}"
    runs = (
        ("rigid fins", load_case(None)),
        ("8-mode plate, uncoupled", replace(bench_vehicle(), aerodynamics=_uncoupled())),
        (f"8-mode plate, coupled ({shown})", bench_vehicle(coupled_modes=coupled_modes)),
    )
    times = []
    with threadpool_limits(1):
        for name, vehicle in runs:
            start = time.process_time()
            result = run_pipeline(vehicle)
            times.append(time.process_time() - start)
            states = ", ".join(f"{c} {run.model.n_states}" for c, run in result.channels.items())
            print(f"run_pipeline, {name}: {times[-1]:.2f} s CPU (states: {states})")
    print(f"load average: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    for (name, _), t in zip(runs[1:], times[1:], strict=True):
        print(f"{name} / rigid fins: {t / times[0]:.2f} x")
    emit(
        "fin_uncoupled_ratio", times[1] / times[0], "x rigid fins", None,
        "run_pipeline, 8-mode plate judged alone (isolated analysis, envelope), against rigid",
    )  # fmt: skip
    emit(
        "fin_coupled_ratio", times[2] / times[0], "x rigid fins", 1.5,
        f"run_pipeline, 8-mode plate coupled ({shown}), against rigid fins",
    )  # fmt: skip


def _uncoupled() -> object:
    aero = bench_vehicle().aerodynamics
    assert aero is not None
    sets = tuple(
        replace(fs, plate=None if fs.plate is None else replace(fs.plate, coupled=False))
        for fs in aero.fin_sets
    )
    return replace(aero, fin_sets=sets)


def basis_table(
    thicknesses: tuple[float, ...] = (0.0032, 0.002), counts: tuple[int, ...] = (1, 2, 3, 4, 6, 8)
) -> None:
    """The coupled onsets of the reduced basis (``coupled_modes``) against every mode
    (docs/fins.md, "Reduced coupled basis"): per channel the lowest flutter onset (kPa, Hz,
    branch) and divergence onset of the sweep over the case's grid, and the restrained
    divergence; the largest relative offset from every mode coupled (``off``, inf where an
    onset is lost); on the first plate, the CPU time of the whole ``run_pipeline`` against
    the rigid-fin run's (one run each)."""
    from servoelastic.aero.model import aerodynamics
    from servoelastic.case import load_case
    from servoelastic.job.pipeline import run_pipeline
    from servoelastic.model.build import channel_model
    from servoelastic.stability.crossings import find_instabilities
    from servoelastic.stability.restrained import restrained_divergence
    from servoelastic.stability.sweep import sweep_roots
    from servoelastic.structure.modes import free_free_modes

    print("reduced coupled basis: lowest onsets of the sweep (kPa, Hz), bundled example")
    with threadpool_limits(1):
        rigid = cpu(lambda: run_pipeline(load_case(None)), 1)
        print(f"run_pipeline, rigid fins: {rigid:.2f} s CPU")
        for thick in thicknesses:
            base = bench_vehicle(thick)
            assert base.flight is not None and base.aerodynamics is not None
            modes = free_free_modes(base.structure, 5, 2)
            aero = aerodynamics(base.aerodynamics, base.flight, modes.cg_station)
            grid = base.analysis.dynamic_pressure.values()
            full: dict[str, list[float]] = {}
            for n in sorted(counts, reverse=True):
                vehicle = bench_vehicle(thick, coupled_modes=n)
                cells, worst = [], 0.0
                for channel in ("pitch", "roll"):
                    model = channel_model(vehicle, modes, aero, channel)
                    found = [i for i in find_instabilities(model, sweep_roots(model, grid))]
                    flutter = next((i for i in found if i.kind == "flutter" and i.onset), None)
                    diverge = next((i for i in found if i.kind == "divergence" and i.onset), None)
                    restrained = restrained_divergence(model)
                    values = [
                        np.nan if flutter is None else flutter.dynamic_pressure,
                        np.nan if flutter is None else flutter.frequency_hz,
                        np.nan if diverge is None else diverge.dynamic_pressure,
                        np.nan if restrained is None else restrained,
                    ]
                    ref = full.setdefault(channel, values)
                    off = [
                        abs(a - b) / abs(b)
                        for a, b in zip(values, ref, strict=True)
                        if np.isfinite(b)
                    ]
                    if any(
                        np.isfinite(a) != np.isfinite(b) for a, b in zip(values, ref, strict=True)
                    ):
                        off.append(np.inf)
                    worst = max([worst, *off])
                    branch = "-" if flutter is None else flutter.branch
                    cells.append(
                        f"{channel} {model.n_states:>2} st: flutter {values[0] / 1e3:8.4g} kPa "
                        f"{values[1]:6.4g} Hz {branch:<18} div {values[2] / 1e3:8.4g} "
                        f"restr {values[3] / 1e3:8.4g}"
                    )
                cost = ""
                if thick == thicknesses[0]:
                    run = cpu(lambda v=vehicle: run_pipeline(v), 1)
                    cost = f" | run {run:.2f} s = {run / rigid:.2f} x rigid"
                print(f"{1e3 * thick:.1f} mm, {n} modes | " + " | ".join(cells)
                      + f" | off {worst:.2e}{cost}")  # fmt: skip


if __name__ == "__main__":
    main()

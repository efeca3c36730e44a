"""The matched-point envelope's table on three cases, dumped and compared (not a test).

``python benchmarks/envelope_table.py dump OUT.json`` runs
:func:`servoelastic.flight.envelope.envelope_analysis` on

- ``example``: the bundled example (rigid fins, pitch 16 states);
- ``spinning``: the same with ``flight.roll_rate = 20`` rad/s (coupled pitch_yaw, 32 states);
- ``fins``: the bundled example with the 8-mode coupled G10 plate of
  ``bench_fins.bench_vehicle()`` (pitch and yaw 32 states, and the fin set's own envelope),

(``--case``: any of these and ``spin5``, ``spin50`` (roll rates 5 and 50 rad/s),
``modes12`` (``analysis.bending_modes = 12``: pitch 30 states), ``modes12spin`` (the same
spinning at 20 rad/s: 60 states), ``plate4`` (the plate with ``coupled_modes = 4``),
``band_spin`` (spinning at 20 rad/s, the envelope over the 0-30 km band), ``hot_spin``
(the same on a +20 K day), ``cold_spin10`` (10 rad/s on a -15 K day), ``gain_spin`` (20
rad/s, pitch gain 0.05)),
and writes every crossing (per case, Mach, channel: kind, onset, branch, dynamic pressure
Pa, frequency Hz, speed m/s, converged, iterations) with the envelope's CPU time per case
(modes and fin analyses computed outside it, BLAS on one thread). ``--full``: the full
method, every crossing ending on a labelled sweep at its converged speed
(``matched_crossings(..., local=False)``, patched in), for a comparison within one tree.

``python benchmarks/envelope_table.py compare BEFORE.json AFTER.json`` pairs the crossings
by (case, Mach, channel, kind, onset, branch, rank) and prints the largest relative change
of the dynamic pressure and of the frequency, any crossing found by one and not the other,
and the CPU ratio per case. The envelope's own tolerance on an onset is the fixed point's
:data:`servoelastic.flight.matched.QBAR_RTOL` (1e-9 relative, docs/envelope.md) on top of
the stability core's refinement; a change above ``--rtol`` (default 1e-8) is listed, and
the exit status is 1 when anything is lost, new or changed.

Run: ``python benchmarks/envelope_table.py dump OUT.json [--full] [--case NAME ...]``, then
``python benchmarks/envelope_table.py compare BEFORE.json AFTER.json [--rtol R]`` (for a
parent commit: ``PYTHONPATH`` on a copy of its ``src``).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import warnings
from collections import Counter
from pathlib import Path
from typing import Any

from threadpoolctl import threadpool_limits

sys.path.insert(0, str(Path(__file__).parent))


#: More cases (``--case``): overrides of the bundled example (``plate4``: the plate at 4
#: coupled modes).
EXTRA: dict[str, list[str]] = {
    "spin5": ["flight.roll_rate=5"],
    "spin50": ["flight.roll_rate=50"],
    "modes12": ["analysis.bending_modes=12"],
    "modes12spin": ["analysis.bending_modes=12", "flight.roll_rate=20"],
    "plate4": [],
    "band_spin": [
        "flight.roll_rate=20",
        "analysis.envelope.altitude.min=0",
        "analysis.envelope.altitude.max=30000",
    ],
    "hot_spin": ["flight.roll_rate=20", "atmosphere.temperature_offset=20"],
    "cold_spin10": ["flight.roll_rate=10", "atmosphere.temperature_offset=-15"],
    "gain_spin": ["flight.roll_rate=20", "control.pitch.gain=0.05"],
}


def cases(names: list[str] | None = None) -> dict[str, Any]:
    """The cases by name: ``example``, ``spinning`` and ``fins``, or ``names`` (of those and
    :data:`EXTRA`)."""
    from bench_fins import bench_vehicle
    from servoelastic.case.load import load_case

    out: dict[str, Any] = {}
    for name in names or ["example", "spinning", "fins"]:
        if name == "fins":
            out[name] = bench_vehicle()
        elif name == "plate4":
            out[name] = bench_vehicle(coupled_modes=4)
        elif name == "spinning":
            out[name] = load_case(None, ["flight.roll_rate=20"])
        else:
            out[name] = load_case(None, EXTRA.get(name, []))
    return out


def table(vehicle: Any) -> tuple[list[dict[str, Any]], float]:
    """The envelope's crossings of ``vehicle`` and its CPU time, s."""
    from servoelastic.flight.envelope import envelope_analysis
    from servoelastic.job.pipeline import run_fins
    from servoelastic.structure.modes import free_free_modes

    analysis = vehicle.analysis
    with threadpool_limits(1):
        modes = free_free_modes(vehicle.structure, analysis.bending_modes, analysis.torsion_modes)
        fins = run_fins(vehicle)
        start = time.process_time()
        envelope = envelope_analysis(vehicle, modes, fins=fins)
        took = time.process_time() - start
    rows = []
    for point in envelope.points:
        for channel, found in point.crossings().items():
            for c in found:
                rows.append(
                    {
                        "mach": point.mach,
                        "channel": channel,
                        "kind": c.kind,
                        "onset": c.onset,
                        "branch": c.branch,
                        "dynamic_pressure": c.dynamic_pressure,
                        "frequency_hz": c.frequency_hz,
                        "speed": c.point.speed,
                        "converged": c.converged,
                        "iterations": c.iterations,
                    }
                )
    return rows, took


def dump(out: Path, names: list[str], full: bool = False) -> None:
    warnings.simplefilter("ignore")
    if full:
        import servoelastic.flight.envelope_fins as fins_module
        import servoelastic.flight.envelope_fixed_point as fixed_point

        local = fixed_point.matched_crossings

        def everything_swept(*args: Any) -> Any:
            return local(*args, local=False)

        fixed_point.matched_crossings = everything_swept  # type: ignore[assignment]
        fins_module.matched_crossings = everything_swept  # type: ignore[assignment]
    data = {}
    for name, vehicle in cases(names).items():
        rows, took = table(vehicle)
        data[name] = {"cpu": took, "rows": rows}
        print(f"{name}: {len(rows)} crossings, envelope {took:.2f} s CPU")
    out.write_text(json.dumps(data, indent=1))


def _keyed(rows: list[dict[str, Any]]) -> dict[tuple[Any, ...], dict[str, Any]]:
    seen: Counter[tuple[Any, ...]] = Counter()
    out = {}
    for r in rows:
        key = (r["mach"], r["channel"], r["kind"], r["onset"], r["branch"])
        out[(*key, seen[key])] = r
        seen[key] += 1
    return out


def compare(before: Path, after: Path, rtol: float) -> int:
    a, b = json.loads(before.read_text()), json.loads(after.read_text())
    bad = 0
    for name in a:
        if name not in b:
            continue
        ra, rb = _keyed(a[name]["rows"]), _keyed(b[name]["rows"])
        lost, new = sorted(set(ra) - set(rb)), sorted(set(rb) - set(ra))
        worst_q = worst_f = 0.0
        changed = []
        for key in set(ra) & set(rb):
            qa, qb = ra[key]["dynamic_pressure"], rb[key]["dynamic_pressure"]
            fa, fb = ra[key]["frequency_hz"], rb[key]["frequency_hz"]
            dq = abs(qb - qa) / abs(qa)
            df = abs(fb - fa) / max(abs(fa), 1e-300) if fa or fb else 0.0
            worst_q, worst_f = max(worst_q, dq), max(worst_f, df)
            same_flags = ra[key]["converged"] == rb[key]["converged"]
            if dq > rtol or df > rtol or not same_flags:
                changed.append((key, qa, qb, ra[key]["converged"], rb[key]["converged"]))
        ratio = b[name]["cpu"] / a[name]["cpu"]
        print(
            f"{name}: {len(ra)} / {len(rb)} crossings, lost {len(lost)}, new {len(new)}, "
            f"largest change qbar {worst_q:.2e}, frequency {worst_f:.2e} (relative); "
            f"envelope CPU {a[name]['cpu']:.2f} s -> {b[name]['cpu']:.2f} s ({ratio:.2f} x)"
        )
        for key in lost:
            print("  lost", key, ra[key]["dynamic_pressure"])
        for key in new:
            print("  new ", key, rb[key]["dynamic_pressure"])
        for item in changed:
            print("  changed", *item)
        bad += len(lost) + len(new) + len(changed)
    return bad


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    d = sub.add_parser("dump")
    d.add_argument("out", type=Path)
    d.add_argument("--case", nargs="*", default=[], choices=["example", "spinning", "fins", *EXTRA])
    d.add_argument("--full", action="store_true", help="every crossing ends on a sweep")
    c = sub.add_parser("compare")
    c.add_argument("before", type=Path)
    c.add_argument("after", type=Path)
    c.add_argument("--rtol", type=float, default=1e-8)
    args = parser.parse_args()
    if args.command == "dump":
        dump(args.out, args.case, args.full)
    else:
        sys.exit(1 if compare(args.before, args.after, args.rtol) else 0)


if __name__ == "__main__":
    main()

"""Benchmark: the wind (q-alpha) loads along a trajectory (docs/loads.md, "Wind along the
trajectory").

The bundled boost case (``servoelastic run --example boost``) resampled to ``--points``
points (linear interpolation of its time, altitude and speed), with a four-point wind
profile. The figure is the wall time of ``flight.wind_loads.analyse_wind`` per trajectory
point, flexible (the case's five bending modes), rigid, and flexible trimmed, and its ratio
to the reference: ``servoelastic loads``' own in-process path (``cli.loads.loads_document``:
modes, aerodynamics, load model, static solve) called once per point at that point's
condition, three times when trimmed (target <= 1: the trajectory driver is no slower than
the loads command per point). BLAS at
one thread, in this process. Prints figures; asserts nothing.

Run: ``python benchmarks/bench_wind.py [--points 200]``.
"""

from __future__ import annotations

import argparse
import os
import time
import warnings

from threadpoolctl import threadpool_limits

from bench_result import emit
from bench_trajectory import resampled  # the same resampled boost trajectory
from servoelastic.case.load import bundled_case_path, load_case
from servoelastic.flight.history import flight_history, vehicle_at
from servoelastic.flight.wind_loads import analyse_wind
from servoelastic.vehicle import Vehicle

WIND = "response.wind={altitude=[0.0, 10000.0, 20000.0, 30000.0], speed=[5.0, 40.0, 60.0, 20.0]}"


def reference(vehicle: Vehicle, rigid: bool, trim: bool) -> float:
    """Seconds for ``loads_document`` at every point's condition and alpha_w (trimmed: also
    at a unit angle and a unit deflection, the two solves the trim takes)."""
    from servoelastic.cli.loads import loads_document
    from servoelastic.response.wind import wind_angle_of_attack, wind_speed_at

    traj, spec = vehicle.trajectory, vehicle.response
    assert traj is not None and spec is not None and spec.wind is not None
    history = flight_history(vehicle, traj)
    wind, _ = wind_speed_at(spec.wind, history.altitude)
    alpha = wind_angle_of_attack(wind, history.speed)
    start = time.perf_counter()
    for i in range(history.time.size):
        at = vehicle_at(vehicle, history.mach[i], history.speed[i], history.propellant_fraction[i])
        qbar = float(history.dynamic_pressure[i])
        if trim:
            loads_document(at, qbar, 1.0e-3, 0.0, rigid)
            loads_document(at, qbar, 0.0, 1.0e-3, rigid)
        loads_document(at, qbar, float(alpha[i]), 0.0, rigid)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--points", type=int, default=200)
    points = parser.parse_args().points
    warnings.simplefilter("ignore")  # aerodynamic validity at the transonic points
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    for rigid, trim in ((False, False), (True, False), (False, True)):
        overrides = [WIND, f"response.wind.rigid={str(rigid).lower()}"]
        overrides.append(f"response.wind.trim={str(trim).lower()}")
        vehicle = resampled(load_case(bundled_case_path("boost.toml"), overrides), points)
        kind = "rigid" if rigid else f"flexible, {vehicle.analysis.bending_modes} modes"
        kind += ", trimmed" if trim else ""
        with threadpool_limits(1):
            start = time.perf_counter()
            result = analyse_wind(vehicle)
            seconds = time.perf_counter() - start
            ref = reference(vehicle, rigid, trim)
        n = result.time.size
        print(
            f"{kind}: {n} points, 41 cuts: analyse_wind {seconds:.2f} s "
            f"({1e3 * seconds / n:.1f} ms/point); loads_document per point {ref:.2f} s "
            f"({1e3 * ref / n:.1f} ms/point); ratio {seconds / ref:.2f}"
        )
        tag = ("rigid" if rigid else "flexible") + ("_trimmed" if trim else "")
        emit(f"wind_loads_ms_per_point_{tag}", 1e3 * seconds / n, "ms/point", None, kind)
        emit(
            f"wind_loads_over_loads_command_{tag}",
            seconds / ref,
            "x loads_document per point",
            1.0,
            kind,
        )


if __name__ == "__main__":
    main()

"""The envelope's local start: local crossings equal the sweep's, and the fixed point then
needs one sweep.

Independent model: the labelled sweep's refined crossings
(:func:`servoelastic.flight.envelope.fixed_speed_crossings`, refined to 1e-10 relative by the
stability core) of the same fixed-speed model; the local crossing (Newton's method on the
root on the axis, or the real generalised eigenvalue of the pencil) must land on each to
1e-8 relative (the exact-crossing tolerance of ``tests/unit/test_stability_exact.py``),
started 2 % away from it.
"""

from __future__ import annotations

from dataclasses import replace

import pytest


@pytest.fixture(scope="module")
def pitch_at_mach_4_2():
    from servoelastic.aero.model import aerodynamics
    from servoelastic.case.load import load_case
    from servoelastic.model.build import channel_model
    from servoelastic.structure.modes import free_free_modes
    from servoelastic.vehicle import Flight

    vehicle = load_case(None)
    modes = free_free_modes(vehicle.structure, vehicle.analysis.bending_modes, 0)
    aero = aerodynamics(vehicle.aerodynamics, Flight(mach=4.2, speed=1.0), modes.cg_station)
    flight = Flight(mach=4.2, speed=1300.0)
    model = channel_model(replace(vehicle, flight=flight), modes, aero, "pitch")
    return model, vehicle.analysis.dynamic_pressure.values()


def test_local_crossing_lands_on_each_sweep_crossing(pitch_at_mach_4_2):
    from servoelastic.flight.envelope import fixed_speed_crossings
    from servoelastic.flight.envelope_local import local_crossing

    model, grid = pitch_at_mach_4_2
    crossings = fixed_speed_crossings(model, grid)
    kinds = {c.kind for c in crossings}
    assert kinds == {"flutter", "divergence"}
    for c in crossings:
        start = replace(c, dynamic_pressure=1.02 * c.dynamic_pressure)
        found = local_crossing(model, start)
        assert found is not None
        assert found.dynamic_pressure == pytest.approx(c.dynamic_pressure, rel=1e-8)
        assert found.frequency_hz == pytest.approx(c.frequency_hz, rel=1e-8, abs=1e-9)
        assert (found.kind, found.onset, found.branch) == (c.kind, c.onset, c.branch)


def test_the_local_start_leaves_one_sweep_per_crossing():
    """Bundled example, pitch at Mach 4.2 (flutter onset and recovery, divergence): each
    fixed point converges, on its first sweep after the seed (without the local start the
    sweep-based iteration took two or three, as ``iterations`` then reported)."""
    from servoelastic.aero.model import aerodynamics
    from servoelastic.case.load import load_case
    from servoelastic.flight.envelope import envelope_grid, matched_point
    from servoelastic.flight.envelope_fixed_point import matched_crossings
    from servoelastic.flight.envelope_local import local_crossing
    from servoelastic.model.build import channel_model
    from servoelastic.stability.crossings import Instability
    from servoelastic.structure.modes import free_free_modes
    from servoelastic.vehicle import Flight

    vehicle = load_case(None)
    modes = free_free_modes(vehicle.structure, vehicle.analysis.bending_modes, 0)
    aero = aerodynamics(vehicle.aerodynamics, Flight(mach=4.2, speed=1.0), modes.cg_station)
    grid = envelope_grid(vehicle, 4.2)

    def build(speed):
        flight = Flight(mach=4.2, speed=speed)
        return channel_model(replace(vehicle, flight=flight), modes, aero, "pitch")

    first = build(matched_point(4.2, float(grid[len(grid) // 2])).speed)
    found = matched_crossings(build, first, 4.2, grid)
    assert {(c.kind, c.onset) for c in found} >= {("flutter", True), ("divergence", True)}
    for c in found:
        assert c.converged and c.iterations == 1
        own = build(c.point.speed)  # the fixed point: the crossing of its own speed's model
        seed = Instability(c.kind, c.onset, c.dynamic_pressure, c.frequency_hz, c.branch)
        again = local_crossing(own, seed)
        assert again is not None
        assert again.dynamic_pressure == pytest.approx(c.dynamic_pressure, rel=1e-8)


@pytest.mark.parametrize(
    "overrides", [[], ["control.pitch.gain=0.05"], ["analysis.bending_modes=3"]]
)
def test_exact_seeds_are_the_sweep_crossings(overrides):
    """Independent model: the labelled sweep's refined crossings
    (:func:`servoelastic.flight.envelope.fixed_speed_crossings`) of each channel's first model at
    every Mach of the bundled envelope; the exact seeds must be the same list (kind and
    direction exactly, dynamic pressure and frequency to 1e-8 relative, the exact-crossing
    tolerance), the rigid double zero's edge crossing at the grid's first point left out as
    the sweep leaves it out."""
    import warnings

    import numpy as np

    from servoelastic.aero.model import aerodynamics
    from servoelastic.aero.ranges import AeroRangeWarning
    from servoelastic.case.load import load_case
    from servoelastic.flight.envelope import envelope_grid, fixed_speed_crossings, matched_point
    from servoelastic.flight.envelope_fixed_point import exact_seeds
    from servoelastic.model.build import channel_models
    from servoelastic.structure.modes import free_free_modes
    from servoelastic.vehicle import Flight

    vehicle = load_case(None, overrides)
    modes = free_free_modes(vehicle.structure, vehicle.analysis.bending_modes, 2)
    compared = 0
    for mach in vehicle.analysis.envelope.mach:
        with warnings.catch_warnings():  # Mach 5.1 and 6: above supersonic linear theory
            warnings.simplefilter("ignore", AeroRangeWarning)
            aero = aerodynamics(
                vehicle.aerodynamics, Flight(mach=mach, speed=1.0), modes.cg_station
            )
        grid = envelope_grid(vehicle, mach)
        speed = matched_point(mach, float(np.median(grid))).speed
        start = replace(vehicle, flight=Flight(mach=mach, speed=speed))
        for name, model in channel_models(start, modes, aero).items():
            swept = fixed_speed_crossings(model, grid)
            exact = exact_seeds(model, grid)
            assert exact is not None and len(exact) == len(swept), (mach, name)
            for e, s in zip(exact, swept, strict=True):
                assert (e.kind, e.onset, e.branch) == (s.kind, s.onset, "")
                assert e.dynamic_pressure == pytest.approx(s.dynamic_pressure, rel=1e-8)
                assert e.frequency_hz == pytest.approx(s.frequency_hz, rel=1e-8, abs=1e-9)
                compared += 1
    assert compared >= 10


@pytest.mark.parametrize(
    "overrides", [[], ["control.pitch.gain=0.05"], ["analysis.bending_modes=3"]]
)
def test_envelope_is_the_same_with_sweep_seeds(overrides, monkeypatch):
    """The bundled envelope with exact seeds equals the one seeded by labelled sweeps (the
    path above ``EXACT_MAX_STATES``, forced here): every crossing, branch name and flag
    equal, values to 1e-9 relative (the fixed point's QBAR_RTOL; the sweep's crossings
    are refined to 1e-10, the local ones by Newton's method). The swept seeds are named,
    so each of their fixed points whose local iteration converges is the local one
    (``local_result``, no sweep: ``iterations`` 0); the others end on the same sweeps as
    the exact seeds' do. With ``local=False`` the iteration counts are equal too."""
    import importlib

    from servoelastic.case.load import load_case
    from servoelastic.flight.envelope import envelope_analysis
    from servoelastic.structure.modes import free_free_modes

    fixed_point = importlib.import_module("servoelastic.flight.envelope_fixed_point")
    vehicle = load_case(None, overrides)
    modes = free_free_modes(vehicle.structure, vehicle.analysis.bending_modes, 2)
    exact = envelope_analysis(vehicle, modes).to_list()
    monkeypatch.setattr(fixed_point, "exact_seeds", lambda model, grid: None)
    swept = envelope_analysis(vehicle, modes).to_list()
    _assert_same(exact, swept, skip={"iterations"})
    counts = [
        (a["iterations"], b["iterations"])
        for m, n in zip(exact, swept, strict=True)
        for c in m["channels"]
        for a, b in zip(
            m["channels"][c]["instabilities"], n["channels"][c]["instabilities"], strict=True
        )
    ]
    # where the local iteration does not converge both end on the same sweeps
    assert all(b in (0, a) for a, b in counts)
    assert sum(b == 0 for _, b in counts) >= 10
    full = fixed_point.matched_crossings
    monkeypatch.setattr(fixed_point, "matched_crossings", lambda *args: full(*args, local=False))
    _assert_same(exact, envelope_analysis(vehicle, modes).to_list())


def _assert_same(a, b, skip=frozenset()):
    if isinstance(a, dict):
        assert a.keys() == b.keys()
        for key in a:
            if key not in skip:
                _assert_same(a[key], b[key], skip)
    elif isinstance(a, list | tuple):
        assert len(a) == len(b)
        for x, y in zip(a, b, strict=True):
            _assert_same(x, y, skip)
    elif isinstance(a, float) and isinstance(b, float):
        assert a == pytest.approx(b, rel=1e-9, nan_ok=True)
    else:
        assert a == b

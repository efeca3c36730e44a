"""A continuation solves each factor of its loop once (``continuation.SolvedRoots``).

``continued_roots`` refines its shared path pass by pass (the unclear steps split at points
of the farthest row's lattice, every point kept), a row left unclear takes its own path and
then its whole lattice (the definition); every path of a loop's rows shares one
``SolvedRoots``, so a factor solved on one path is not solved again on another. Independent
computation: the same continuations with every path's roots solved afresh (no cache); the
starts are eigenvalues of the same nominal matrices, so they are compared exactly, on every
gain and phase row of the spinning channel's margin study on a small grid (whose whirls
are close in frequency, so that paths are refined), and the cache must save work.
"""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.margins import chains, continuation
from servoelastic.margins import crossing_roots as cr
from servoelastic.margins.frequency_response import open_loop
from servoelastic.margins.margins import loop_margins

SMALL = [
    "flight.roll_rate=20",
    "analysis.bending_modes=2",
    "analysis.dynamic_pressure={start=0.0, stop=3.0e5, points=61}",
]


def _coupled():
    from servoelastic.aero.model import aerodynamics
    from servoelastic.case.load import load_case
    from servoelastic.model.build import channel_models
    from servoelastic.structure.modes import free_free_modes

    vehicle = load_case(None, SMALL)
    modes = free_free_modes(vehicle.structure, 2, vehicle.analysis.torsion_modes)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    return vehicle, channel_models(vehicle, modes, aero)["pitch_yaw"]


def _starts(model, qs):
    out = []
    for q in qs:
        loop = open_loop(model, q)
        margins = loop_margins(loop)
        solved = continuation.SolvedRoots(loop)
        for factors, step, pairs in (
            (
                cr._gain_factors,
                cr.GAIN_STEP_DB,
                [(g.db, g.frequency) for g in margins.gain_margins],
            ),
            (
                cr._phase_factors,
                cr.PHASE_STEP_DEG,
                [(p.deg, p.frequency) for p in margins.phase_margins],
            ),
        ):
            spans, omegas = [s for s, _ in pairs], [w for _, w in pairs]
            out += continuation.continued_roots(loop, factors, spans, step, omegas, solved)
    return out


def test_cached_points_give_the_uncached_starts(monkeypatch: pytest.MonkeyPatch) -> None:
    vehicle, model = _coupled()
    qs = vehicle.analysis.dynamic_pressure.values()[4::8]
    solved = [0]
    real = chains._roots

    def counted(loop, factors):
        solved[0] += len(factors)
        return real(loop, factors)

    monkeypatch.setattr(chains, "_roots", counted)
    cached = _starts(model, qs)
    with_cache = solved[0]

    def afresh(self, factors):
        return chains._roots(self.loop, np.asarray(factors))

    solved[0] = 0
    monkeypatch.setattr(continuation.SolvedRoots, "roots", afresh)
    fresh = _starts(model, qs)
    assert len(cached) >= 20
    assert cached == fresh  # exact: the same eigenvalues of the same matrices
    assert with_cache < 0.9 * solved[0], (with_cache, solved[0])


def test_a_refined_path_reuses_its_points() -> None:
    """Solving a path, then the path with points added, solves only the added ones and
    returns what solving the longer path afresh returns; the same lattice is the same
    factors, bit for bit."""
    _, model = _coupled()
    loop = open_loop(model, 1.5e5)
    solved = continuation.SolvedRoots(loop)
    lattice = solved.lattice(cr._phase_factors, 90.0, 46)
    assert solved.lattice(cr._phase_factors, 90.0, 46) is lattice
    np.testing.assert_array_equal(lattice, cr._phase_factors(np.linspace(0.0, 90.0, 46)))
    coarse = lattice[::9]
    solved.roots(coarse)
    assert solved.solved == coarse.size
    finer = lattice[::3]
    np.testing.assert_array_equal(solved.roots(finer), chains._roots(loop, finer))
    assert solved.solved == finer.size  # lattice[::9] is in lattice[::3]: not solved again
    # a gain factor and a phase factor of the same value are different matrices (real and
    # complex): not the same entry
    solved.roots(np.array([1.0]))
    assert solved.solved == finer.size + 1


def test_the_fine_fallback_is_the_lattice_tracked() -> None:
    """``_fine_root`` (the definition a row left unclear falls back to) tracks the row's
    whole lattice, ``linspace(0, span, fine_points(span, step))``: the root of the old
    fine path, whatever the cache held before."""
    _, model = _coupled()
    loop = open_loop(model, 1.5e5)
    span, omega = -150.0, 20.0
    fine = continuation.fine_points(span, cr.PHASE_STEP_DEG)
    assert fine == 76
    tracked = continuation.tracked_roots(loop, cr._phase_factors(np.linspace(0.0, span, fine)))
    expected = complex(tracked[0, int(np.argmin(np.abs(tracked[-1] - 1j * omega)))])
    solved = continuation.SolvedRoots(loop)
    solved.roots(solved.lattice(cr._phase_factors, span, fine)[::5])
    got = continuation._fine_root(loop, cr._phase_factors, span, cr.PHASE_STEP_DEG, omega, solved)
    assert got == expected
    assert solved.solved == fine  # the 16 points solved first were not solved again


def test_a_step_is_unclear_when_it_nears_either_neighbour() -> None:
    """By hand, with ``CLEAR_RATIO = 1/4``: branch 0 steps 0 -> 0.1 while the other root
    goes 10 -> 0.3, so the new neighbour is 0.3 from the old root ("ahead") and the old one
    9.9 from the new root ("behind"). A step of 0.1 is not below 0.3/4 = 0.075: unclear;
    a step of 0.07 is clear; the nearer of the two decides, not the farther."""
    from servoelastic.margins.continuation import CLEAR_RATIO, unclear_steps

    assert CLEAR_RATIO == 0.25
    unclear = np.array([[0.0, 10.0], [0.1, 0.3]], dtype=complex)
    assert unclear_steps(unclear, 0).tolist() == [0]  # 0.1 >= 0.25 * min(0.3, 9.9)
    clear = np.array([[0.0, 10.0], [0.07, 0.3]], dtype=complex)
    assert unclear_steps(clear, 0).tolist() == []  # 0.07 < 0.075 (from the old root)
    # behind decides: the old neighbour 0.23 from the new root (0.3 from the old one), the
    # new neighbour far away
    behind = np.array([[0.0, 0.3], [0.07, 20.0]], dtype=complex)
    assert unclear_steps(behind, 0).tolist() == [0]  # 0.07 >= 0.25 * min(20, 0.23)

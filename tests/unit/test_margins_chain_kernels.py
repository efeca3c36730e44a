"""The continuation's per-pass kernels against their plain forms, exactly.

``nearest_chain`` reads each step's test from the path's distance array
(``chains._chain_unclear``) instead of reordering the roots and calling
``unclear_steps`` on the chain; a shared path gives its rows one ``argmin`` of the distances
(``nearest_old``); ``_inner`` splits a step in Python floats. Independent computation: the
chain put in column 0 by hand and ``unclear_steps`` on it, the chain walked back by hand,
and ``_inner``'s numpy form written out; random roots, clustered so that some steps are
unclear, and compared exactly (the same distances, the same test).
"""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.margins import chains, continuation
from servoelastic.margins.continuation import CLEAR_RATIO, SPLIT, nearest_chain, unclear_steps


def _dist(values: np.ndarray) -> np.ndarray:
    return np.abs(values[:-1, :, None] - values[1:, None, :])


def _by_hand(values: np.ndarray, omega: float) -> tuple[complex, np.ndarray]:
    k = values.shape[0]
    chain = [int(np.argmin(np.abs(values[-1] - 1j * omega)))]
    for s in range(k - 2, -1, -1):
        after = values[s + 1, chain[-1]]
        chain.append(int(np.argmin(np.abs(values[s] - after))))
    chain.reverse()
    # the chain in column 0, the other roots after it
    ordered = np.array([[values[s, chain[s]], *np.delete(values[s], chain[s])] for s in range(k)])
    return complex(values[0, chain[0]]), unclear_steps(ordered, 0)


@pytest.mark.parametrize("seed", range(40))
def test_the_chain_and_its_unclear_steps_are_those_by_hand(seed: int) -> None:
    rng = np.random.default_rng(seed)
    k, n = int(rng.integers(2, 12)), int(rng.integers(2, 7))
    # a few roots walking slowly, near one another (some steps unclear, some clear)
    base = rng.normal(size=n) + 1j * rng.normal(size=n)
    walk = np.cumsum(rng.normal(scale=0.15, size=(k, n)) * (1 + 1j), axis=0)
    values = base[None, :] + walk
    values = np.array([rng.permutation(row) for row in values])  # LAPACK's any order
    omega = float(rng.normal())
    start, unclear = nearest_chain(values, _dist(values), omega)
    expected_start, expected_unclear = _by_hand(values, omega)
    assert start == expected_start
    assert unclear.tolist() == expected_unclear.tolist()


def test_random_paths_hold_both_clear_and_unclear_steps() -> None:
    # the cases above test both outcomes of the quarter-distance rule
    counts = [0, 0]
    for seed in range(40):
        rng = np.random.default_rng(seed)
        k, n = int(rng.integers(2, 12)), int(rng.integers(2, 7))
        base = rng.normal(size=n) + 1j * rng.normal(size=n)
        walk = np.cumsum(rng.normal(scale=0.15, size=(k, n)) * (1 + 1j), axis=0)
        values = base[None, :] + walk
        _, unclear = _by_hand(values, float(rng.normal()))
        counts[0] += unclear.size
        counts[1] += k - 1 - unclear.size
    assert min(counts) > 20


def test_a_shared_argmin_of_a_longer_path_gives_each_prefix_its_chain() -> None:
    rng = np.random.default_rng(3)
    values = rng.normal(size=(15, 5)) + 1j * rng.normal(size=(15, 5))
    dist = _dist(values)
    nearest_old = np.argmin(dist, axis=1)
    for k in range(1, 15):
        for omega in (-1.0, 0.0, 0.7):
            shared = nearest_chain(values[: k + 1], dist[:k], omega, nearest_old)
            alone = nearest_chain(values[: k + 1], dist[:k], omega)
            assert shared[0] == alone[0] == _by_hand(values[: k + 1], omega)[0]
            assert shared[1].tolist() == alone[1].tolist()


def test_a_lone_root_has_no_unclear_step() -> None:
    values = np.array([[1.0], [1.5], [9.0]], dtype=complex)
    start, unclear = nearest_chain(values, _dist(values), 0.0)
    assert start == 1.0 and unclear.size == 0


def test_a_step_at_exactly_the_ratio_is_unclear() -> None:
    # move 0.25 = CLEAR_RATIO * 1.0 (the other root 1.0 away at both ends): not clear
    assert CLEAR_RATIO == 0.25
    values = np.array([[0.0, -0.75], [0.25, 1.0]], dtype=complex)
    assert nearest_chain(values, _dist(values), 0.0)[1].tolist() == [0]
    # move 0.24, the other root 0.99 behind and 1.0 ahead: clear
    values = np.array([[0.0, -0.75], [0.24, 1.0]], dtype=complex)
    assert nearest_chain(values, _dist(values), 0.0)[1].tolist() == []
    # the nearer of the two ends decides: 0.99 behind, 0.9 ahead (0.225 < 0.24)
    values = np.array([[0.0, -0.75], [0.24, 0.9]], dtype=complex)
    assert nearest_chain(values, _dist(values), 0.0)[1].tolist() == [0]


def _inner_numpy(a: float, b: float) -> list[int]:
    lo, hi = int(np.floor(a)) + 1, int(np.ceil(b)) - 1
    if lo > hi:
        return []
    cuts = a + (b - a) * np.arange(1, SPLIT) / SPLIT
    return sorted({min(max(int(np.round(c)), lo), hi) for c in cuts})


def test_inner_splits_as_numpy_does() -> None:
    rng = np.random.default_rng(5)
    ends = [(0.0, 32.0), (0.0, 1.0), (3.0, 5.0), (2.5, 3.5), (1.5, 4.5), (0.0, 3.0)]
    ends += [tuple(sorted(rng.uniform(0, 100, 2))) for _ in range(300)]
    ends += [(float(a), float(a) + d) for a in range(6) for d in (1.0, 2.0, 3.0, 5.0)]
    for a, b in ends:
        x = np.array([a, b])  # the path's positions are numpy floats
        assert chains._inner(x[0], x[1]) == _inner_numpy(x[0], x[1]), (a, b)
    # the halves: a step of 2 lattice steps is split at its middle point, 3 at the nearer-even
    assert chains._inner(np.float64(0.0), np.float64(2.0)) == [1]
    assert chains._inner(np.float64(0.0), np.float64(3.0)) == [2]  # 1.5 -> 2
    assert chains._inner(np.float64(1.0), np.float64(4.0)) == [2]  # 2.5 -> 2
    assert chains._inner(np.float64(4.0), np.float64(5.0)) == []


def _spinning_rows():
    from servoelastic.aero.model import aerodynamics
    from servoelastic.case.load import load_case
    from servoelastic.margins.frequency_response import open_loop
    from servoelastic.margins.margins import loop_margins
    from servoelastic.model.build import channel_models
    from servoelastic.structure.modes import free_free_modes

    vehicle = load_case(
        None,
        [
            "flight.roll_rate=20",
            "analysis.bending_modes=2",
            "analysis.dynamic_pressure={start=0.0, stop=3.0e5, points=61}",
        ],
    )
    modes = free_free_modes(vehicle.structure, 2, vehicle.analysis.torsion_modes)
    aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    model = channel_models(vehicle, modes, aero)["pitch_yaw"]
    for q in (6e4, 1.5e5, 2.4e5):
        loop = open_loop(model, q)
        yield loop, loop_margins(loop, label=False)


def test_a_shared_path_solves_lattice_points_and_row_ends_and_finds_the_definitions() -> None:
    """On the spinning channel's gain and phase rows: every factor a shared path solves is
    a point of the farthest row's lattice or a row's end, every row's end is solved, and
    each row's start is that of its definition (its whole lattice tracked, ``_fine_root``)."""
    from servoelastic.margins import crossing_roots as cr

    rows = 0
    for loop, margins in _spinning_rows():
        for factor_of, step, pairs in (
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
            spans = [t for t, _ in pairs if t >= 0.0]
            omegas = [w for t, w in pairs if t >= 0.0]
            if not spans:
                continue
            solved = continuation.SolvedRoots(loop)
            path: list[np.ndarray] = []
            plain = solved.roots

            def recorded(factors: np.ndarray, plain=plain, path=path) -> np.ndarray:
                path.append(np.array(factors))
                return plain(factors)

            solved.roots = recorded  # type: ignore[method-assign]
            out: list[complex | None] = [None] * len(spans)
            run = list(zip(spans, omegas, strict=True))
            continuation._shared_path(
                solved, factor_of, run, step, list(range(len(spans))), out, set()
            )
            far = max(spans)
            lattice = factor_of(np.linspace(0.0, far, continuation.fine_points(far, step)))
            ends = factor_of(np.array(spans))
            first = path[0]
            assert first[0] == lattice[0] and first[-1] == lattice[-1]
            allowed = {f.tobytes() for f in lattice} | {f.tobytes() for f in ends}
            held = {f.tobytes() for factors in path for f in factors}
            assert held <= allowed
            assert {f.tobytes() for f in ends} <= held
            for i, start in enumerate(out):
                if start is None:
                    continue
                rows += 1
                definition = continuation._fine_root(loop, factor_of, spans[i], step, omegas[i])
                assert start == definition, (spans[i], omegas[i])
    assert rows >= 10

"""Hypothesis properties of the stability core on random synthetic models."""

from __future__ import annotations

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

from servoelastic.stability import find_instabilities, sweep_roots
from servoelastic.stability.synthetic import permuted, random_model, with_held_integrator

GRID = np.linspace(0.0, 1.0, 41)

models = st.builds(
    random_model,
    seed=st.integers(0, 10_000),
    n_modes=st.integers(1, 4),
    unstable=st.booleans(),
)


def _sign_changes(roots: np.ndarray, band: np.ndarray, skip: np.ndarray) -> list:
    """Independent re-count: (branch, q_a, q_b, onset) for each change of side of the
    neutral band along each branch, plus leaving a starting band into Re > 0."""
    out = []
    for j in range(roots.shape[1]):
        if skip[j]:
            continue
        last = None
        for k in range(roots.shape[0]):
            re = roots[k, j].real
            side = 1 if re > band[k] else (-1 if re < -band[k] else 0)
            if side == 0:
                continue
            if last is None:
                if k > 0 and side > 0:
                    out.append((j, GRID[k - 1], GRID[k], True))
            elif side != last[1]:
                out.append((j, GRID[last[0]], GRID[k], side > 0))
            last = (k, side)
    return out


def _mixed(sweep: object, qa: float, qb: float) -> bool:
    """Some branch turns between real and complex across the bracket."""
    q = sweep.dynamic_pressure  # type: ignore[attr-defined]
    a, b = int(np.searchsorted(q, qa)), int(np.searchsorted(q, qb))
    band = sweep.zero_tolerance  # type: ignore[attr-defined]
    roots = sweep.roots  # type: ignore[attr-defined]
    real_a = np.abs(roots[a].imag) <= band[a]
    real_b = np.abs(roots[b].imag) <= band[b]
    return bool(np.any((real_a != real_b) & ~sweep.structural))  # type: ignore[attr-defined]


@settings(max_examples=40, deadline=None)
@given(models)
def test_every_sign_change_is_reported_once(model: object) -> None:
    """Each sign change of a branch's real part between grid points yields exactly one
    report inside its bracket: a real root one divergence, a conjugate pair (two branches
    changing together) one flutter. So the events are counted 1 per divergence and 2 per
    flutter, and each lies under a report of its direction.

    Where a pair meets the real axis inside the bracket, the net sign change of a branch
    can hide two crossings (the pair recovers, then one of its real roots diverges); the
    core sweeps such brackets again, so there every event must still be covered by a report
    of its direction, and the extra crossings found are allowed."""
    sweep = sweep_roots(model, GRID)  # type: ignore[arg-type]
    found = find_instabilities(model, sweep)  # type: ignore[arg-type]
    events = _sign_changes(sweep.roots, sweep.zero_tolerance, sweep.structural)
    mixed = [e for e in events if _mixed(sweep, e[1], e[2])]
    plain = [e for e in events if not _mixed(sweep, e[1], e[2])]
    in_mixed = [i for i in found if any(e[1] <= i.dynamic_pressure <= e[2] for e in mixed)]
    others = [i for i in found if i not in in_mixed]
    assert len(plain) == sum(1 if i.kind == "divergence" else 2 for i in others)
    for _, qa, qb, onset in events:
        assert any(qa <= i.dynamic_pressure <= qb and i.onset == onset for i in found), (
            qa,
            qb,
            onset,
            found,
        )


@settings(max_examples=30, deadline=None)
@given(models, st.randoms(use_true_random=False))
def test_state_order_does_not_change_the_results(model: object, rnd: object) -> None:
    """Reordering the states (a similarity by a permutation matrix) changes nothing that
    is reported: the same kinds, directions, branch names, critical dynamic pressures and
    frequencies (to 1e-7 relative: the eigenvalues differ by round-off only)."""
    order = list(range(model.n_states))  # type: ignore[attr-defined]
    rnd.shuffle(order)  # type: ignore[attr-defined]
    other = permuted(model, np.array(order))  # type: ignore[arg-type]
    a = find_instabilities(model, sweep_roots(model, GRID))  # type: ignore[arg-type]
    b = find_instabilities(other, sweep_roots(other, GRID))
    assert [(i.kind, i.onset, i.branch) for i in a] == [(i.kind, i.onset, i.branch) for i in b]
    for x, y in zip(a, b, strict=True):
        assert abs(x.dynamic_pressure - y.dynamic_pressure) <= 1e-7 * max(1.0, x.dynamic_pressure)
        assert abs(x.frequency_hz - y.frequency_hz) <= 1e-7 * max(1.0, x.frequency_hz)


@settings(max_examples=25, deadline=None)
@given(models, st.integers(0, 1000), st.floats(0.0, 0.3))
def test_structural_zeros_are_never_reported(model: object, seed: int, feedback: float) -> None:
    """With a held integrator and an unread angle (two structural zeros,
    docs/theory.md, "Structural zero roots") added at any coupling, both branches are flagged, stay
    exactly at zero, and no
    report is named after them."""
    held = with_held_integrator(model, seed=seed, feedback=feedback)  # type: ignore[arg-type]
    sweep = sweep_roots(held, GRID)
    assert int(np.sum(sweep.structural)) >= 2
    structural = {sweep.branch_labels[j] for j in np.flatnonzero(sweep.structural)}
    found = find_instabilities(held, sweep)
    assert all(i.branch not in structural for i in found)


@settings(max_examples=20, deadline=None)
@given(models, st.integers(0, 1000))
@example(model=random_model(seed=545, n_modes=4, unstable=False), seed=122)
def test_gain_study_agrees_with_full_analyses(model: object, seed: int) -> None:
    """On a random loop ``u = gain * C x`` into ``B`` around a random model, the gain
    study's cheap path (exact crossings, or eigenvalues only with the lowest brackets
    refined) gives, at every gain, the lowest onsets of ``find_instabilities`` on the model
    closed at that gain. Where the two differ, the grid has stepped over a pair that goes
    unstable and comes back within one interval (the exact path sees it; e.g. the random
    model of seed 545 with four modes and loop seed 122, at gain 0.5: flutter at 0.02096):
    then a 100 times finer sweep must agree with the gain study."""
    from dataclasses import replace

    from servoelastic.model.channel import LoopBreak
    from servoelastic.stability import gain_study

    rng = np.random.default_rng(seed)
    n = model.n_states  # type: ignore[attr-defined]
    loop = LoopBreak(
        model.A0,  # type: ignore[attr-defined]
        model.A1,  # type: ignore[attr-defined]
        rng.normal(size=(n, 1)),
        5.0 * rng.normal(size=(1, n)),
        0.0,
    )
    looped = replace(model, loop=loop)  # type: ignore[type-var]
    study = gain_study(looped, [0.0, 0.5, 1.0, 2.0], GRID)
    for point in study.points:
        closed = looped.with_gain(point.gain)
        onsets = [i for i in find_instabilities(closed, sweep_roots(closed, GRID)) if i.onset]
        for got, kind in [
            (point.flutter_dynamic_pressure, "flutter"),
            (point.divergence_dynamic_pressure, "divergence"),
        ]:
            want = min((i.dynamic_pressure for i in onsets if i.kind == kind), default=None)
            if want != got and (want is None or got is None or abs(got - want) > 1e-8):
                fine = np.linspace(GRID[0], GRID[-1], 100 * (GRID.size - 1) + 1)
                found = find_instabilities(closed, sweep_roots(closed, fine))
                fine_onsets = [i.dynamic_pressure for i in found if i.onset and i.kind == kind]
                want = min(fine_onsets, default=None)
            assert (got is None) == (want is None)
            if want is not None and got is not None:
                assert abs(got - want) <= 1e-8 * max(1.0, abs(want))

"""A margin row left unclear on its own path: the tracker's pairing at its unclear lattice
steps, from the four lattice points that decide each, instead of its whole lattice.

The definition of a row's start is its whole lattice tracked (``continuation._fine_root``).
The tracker's pairing of one lattice step is decided by the points two before it to the
one after it (``chains.DECIDING_POINTS``: a first pass on neighbours, two corrector passes
each predicting from the last one's pairing a step back), once the Hungarian algorithm's
choice between assignments of equal cost no longer depends on the order the branches came
in (``tracking._assign``). Independent check: the whole lattice tracked, step by step and
row by row. The case is the bundled example spinning at 20 rad/s (the coupled
``pitch_yaw`` loop, 32 states): its phase rows at 270 and 300 kPa are the ones the study
leaves unclear at a lattice step, where two whirl roots pass close; the gain lattice at
450 kPa holds two roots at zero to rounding, whose pairing is a tie at many steps.
"""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.margins import chains, continuation
from servoelastic.margins import crossing_roots as cr
from servoelastic.margins.frequency_response import open_loop
from servoelastic.stability.tracking import _assign, track

#: (qbar Pa, factor family, span, step, omega rad/s of the row there)
ROWS = (
    (2.7e5, cr._phase_factors, -164.6667379652895, cr.PHASE_STEP_DEG, 6.022043336235478),
    (3.0e5, cr._phase_factors, -165.5101233516282, cr.PHASE_STEP_DEG, 5.391687459448625),
)
LATTICES = (
    (2.7e5, cr._phase_factors, 164.6667379652895, cr.PHASE_STEP_DEG),
    (3.0e5, cr._phase_factors, -165.5101233516282, cr.PHASE_STEP_DEG),
    (4.5e5, cr._gain_factors, 30.0, cr.GAIN_STEP_DB),
)


@pytest.fixture(scope="module")
def loops():
    from servoelastic.case.load import load_case
    from servoelastic.cli.margins import build_loop_models

    model = build_loop_models(load_case(None, ["flight.roll_rate=20"]))["pitch_yaw"]
    return {q: open_loop(model, q) for q in {row[0] for row in ROWS + LATTICES}}


def _whole_lattice_pairings(values: np.ndarray) -> list[np.ndarray]:
    order = track(values)
    out = []
    for p in range(values.shape[0] - 1):
        pairing = np.empty(values.shape[1], dtype=np.intp)
        pairing[order[p + 1]] = order[p]
        out.append(pairing)
    return out


def _differing_steps(loop, factor_of, span, step) -> int:
    solved = chains.SolvedRoots(loop)
    lattice = solved.lattice(factor_of, span, chains.fine_points(span, step))
    whole = _whole_lattice_pairings(solved.roots(lattice))
    return sum(
        not np.array_equal(chains.lattice_step_pairing(solved, lattice, p), want)
        for p, want in enumerate(whole)
    )


@pytest.mark.parametrize("case", LATTICES, ids=["phase-270kPa", "phase-300kPa", "gain-450kPa"])
def test_a_lattice_steps_pairing_is_the_whole_lattices(loops, case) -> None:
    q, factor_of, span, step = case
    assert chains.DECIDING_POINTS == 2
    assert _differing_steps(loops[q], factor_of, span, step) == 0


def test_one_point_fewer_does_not_decide_the_pairing(loops, monkeypatch) -> None:
    """With one point before the step instead of two, the 300 kPa phase lattice's and the
    450 kPa gain lattice's pairings differ at some steps from the whole lattice's: the
    check above can fail."""
    monkeypatch.setattr(chains, "DECIDING_POINTS", 1)
    differing = [_differing_steps(loops[q], f, span, step) for q, f, span, step in LATTICES[1:]]
    assert all(d > 0 for d in differing), differing


def test_a_tie_goes_by_the_roots_not_by_the_branches_order() -> None:
    """Two rows of equal cost to both columns (two roots at zero to rounding): the rows
    given in either order, the root each column is paired with is the same."""
    cost = np.array([[[[1.0, 1.0, 5.0], [1.0, 1.0, 5.0], [5.0, 5.0, 0.0]]]])
    raw = np.array([[[0, 1, 2]]])
    straight = _assign(cost, raw)[0, 0]
    swapped = _assign(cost[:, :, [1, 0, 2]], raw[:, :, [1, 0, 2]])[0, 0]
    # by root: row r of the straight call is root r; row i of the swapped one is root raw[i]
    assert {0: straight[0], 1: straight[1]} == {1: swapped[0], 0: swapped[1]}
    assert straight[2] == swapped[2] == 2


@pytest.mark.parametrize("row", ROWS, ids=["lead-270kPa", "lead-300kPa"])
def test_an_unclear_row_starts_from_its_definitions_root(loops, row) -> None:
    """Its start is the definition's (the row's whole negative lattice tracked, afresh),
    bit for bit, from a fraction of the lattice's eigenproblems; its lag twin's too."""
    q, factor_of, span, step, omega = row
    loop = loops[q]
    fine = chains.fine_points(span, step)
    for t, w in ((span, omega), (-span, -omega)):
        solved = chains.SolvedRoots(loop)
        got = continuation.continued_root(loop, factor_of, t, step, w, solved, mirrored=True)
        assert got == continuation._fine_root(loop, factor_of, t, step, w)
        assert solved.solved <= fine // 3, (solved.solved, fine)

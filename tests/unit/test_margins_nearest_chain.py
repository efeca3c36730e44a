"""The chain of nearest roots a continuation checks instead of tracking every root
(``continuation.nearest_chain``), by hand: the roots at each point in any column order,
the chain from the root nearest ``j omega`` at the last point back to the first, and the
steps of it that are not clear (``unclear_steps``' quarter-distance test on the chain)."""

from __future__ import annotations

import numpy as np

from servoelastic.margins.continuation import nearest_chain


def _dist(values: np.ndarray) -> np.ndarray:
    return np.abs(values[:-1, :, None] - values[1:, None, :])


def test_the_chain_follows_distance_not_columns() -> None:
    # root "a" walks 1j -> 1.2j -> 1.4j, root "b" sits at -5; the columns swap at point 1
    values = np.array([[1j, -5.0], [-5.0, 1.2j], [1.4j, -5.0]], dtype=complex)
    start, unclear = nearest_chain(values, _dist(values), omega=1.4)
    assert start == 1j  # not -5 (what column 0, or column 1, would give)
    assert unclear.size == 0
    start, unclear = nearest_chain(values, _dist(values), omega=-100.0)  # nearest: -5
    assert start == -5.0 and unclear.size == 0


def test_a_step_near_another_root_is_unclear() -> None:
    # the chain ends at 0.4 (the root nearest 0 at the last point) and comes back through
    # 0.25 to 0; each of its steps (0.25, 0.15) is at least a quarter of the distance to the
    # other root (0.2 from 0 to 0.2 ahead; 0.2 from 0.2 to 0.4 behind): both unclear
    values = np.array([[0.0, 1.0], [0.2, 0.25], [1.0, 0.4]], dtype=complex)
    _, unclear = nearest_chain(values, _dist(values), omega=0.0)
    assert unclear.tolist() == [0, 1]
    # the same walk with the other root far away: clear
    far = np.array([[0.0, 9.0], [0.2, 9.0], [0.4, 9.0]], dtype=complex)
    start, unclear = nearest_chain(far, _dist(far), omega=0.0)
    assert start == 0.0 and unclear.size == 0


def test_coincident_roots_are_never_clear() -> None:
    values = np.array([[0.0, 0.0, 3.0], [0.0, 0.0, 3.1]], dtype=complex)
    _, unclear = nearest_chain(values, _dist(values), omega=0.0)
    assert unclear.tolist() == [0]


def test_one_point_is_its_own_start() -> None:
    values = np.array([[2.0j, -1.0]], dtype=complex)
    start, unclear = nearest_chain(values, _dist(values), omega=2.0)
    assert start == 2.0j and unclear.size == 0


def test_each_root_goes_back_to_its_own_nearest() -> None:
    """The chain goes back from a root to the root nearest *it* at the point before, which
    is not the root whose nearest it is: at the last point 0.5 is nearest 0.9 (0.4 away),
    while 0's nearest is 0.5 too (0.5 away). Both steps are unclear (0.4 is not below a
    quarter of 0.5)."""
    values = np.array([[0.0, 0.9, 10.0], [0.5, 10.0, 20.0]], dtype=complex)
    start, unclear = nearest_chain(values, _dist(values), omega=0.0)
    assert start == 0.9
    assert unclear.tolist() == [0]


def test_a_mirrored_start_is_the_conjugate_of_its_mirrors() -> None:
    """A phase lead is continued as the conjugate of a lag (``continuation._mirrored_start``):
    its start is the nominal root nearest the conjugate of the lag's start, not that start
    itself; where two nominal roots are about as near (coincident roots) it is not
    decided."""
    from servoelastic.margins.continuation import _mirrored_start

    nominal = np.array([-1.0 + 5.0j, -1.0 - 5.0j + 1e-15, -3.0], dtype=complex)
    assert _mirrored_start(nominal, -1.0 + 5.0j) == nominal[1]
    assert _mirrored_start(nominal, -3.0) == -3.0
    twins = np.array([1e-14 + 1e-15j, 1e-14 - 1e-15j, -3.0], dtype=complex)
    assert _mirrored_start(twins, 1e-14) is None  # 1e-15 from both

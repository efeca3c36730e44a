"""A spinning axisymmetric channel's sweep tracked on its half-size form.

``sweep_roots(..., half_size=True)`` solves every point after the first on ``M = A + i B``
(half the states) and, with eigenvectors, tracks the roots of ``M`` alone after the first
step, a branch on a conjugate root being the conjugate of its twin
(``DeflatedHalf.tracked``). Independent model: the real pencil solved and tracked at every
point of a grid four times finer (``half_size=False``: all ``2h`` roots and the real
eigenvectors, nothing of the form), read at the run's grid points. The two must give every
branch the same roots, in the same columns, to rounding: the form's roots are the real
pencil's to about 1e-13 of the spectral radius (docs/spin.md, "Half-size complex form"),
so a branch in another column, or a conjugate taken where the root is not, is off by the
distance between two roots and fails. The cases: the bundled example at 2, 5, 20 and 60
rad/s (the coupled ``pitch_yaw`` channel, 32 states), on the run's grid and in blocks of 7
points (the seams of ``track_in_blocks``). At 2 and 5 rad/s the real pencil tracked on the
run's grid itself puts the rigid whirls' branches on the other family's roots where they
near the real axis, from between 390 and 400 kPa on (its linear prediction overshoots a
root that slows down); the finer grid, and the form, do not.
"""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.stability.sweep import sweep_roots

RATES = (2.0, 5.0, 20.0, 60.0)
#: the reference grid: this many steps in each of the run's
FINER = 4


@pytest.fixture(scope="module", params=RATES, ids=lambda p: f"{p:g}rad/s")
def spinning(request):
    from servoelastic.analysis.models import build_channel_models
    from servoelastic.case.load import load_case

    vehicle = load_case(None, [f"flight.roll_rate={request.param}"])
    model = build_channel_models(vehicle, "run")["pitch_yaw"]
    return model, vehicle.analysis.dynamic_pressure.values()


def _offset(a: np.ndarray, b: np.ndarray) -> float:
    """Largest difference of two root arrays (nq, n), relative to each point's largest root."""
    scale = np.max(np.abs(b), axis=1, keepdims=True)
    return float(np.max(np.abs(a - b) / scale))


def _finer_real(model, q: np.ndarray) -> np.ndarray:
    """The real pencil's tracked roots on a grid :data:`FINER` times finer, at ``q``."""
    fine = np.interp(np.arange((q.size - 1) * FINER + 1) / FINER, np.arange(q.size), q)
    return sweep_roots(model, fine, half_size=False).roots[::FINER]


def test_the_half_sized_sweep_is_the_real_pencil_tracked_finer(spinning) -> None:
    model, q = spinning
    half = sweep_roots(model, q, half_size=True)
    assert half.roots.shape == (q.size, 32)
    assert _offset(half.roots, _finer_real(model, q)) < 1e-9
    real = sweep_roots(model, q, half_size=False)
    assert half.branch_labels == real.branch_labels  # the same first two points
    np.testing.assert_array_equal(half.roots[0], real.roots[0])  # the first point: real solve


def test_the_seams_of_short_blocks_change_nothing(spinning, monkeypatch) -> None:
    from servoelastic.stability import sweep

    model, q = spinning
    reference = _finer_real(model, q)
    monkeypatch.setattr(sweep, "block_points", lambda m, with_vectors: 7)
    assert _offset(sweep_roots(model, q, half_size=True).roots, reference) < 1e-9


def test_the_check_tells_a_branch_on_the_other_familys_root(spinning) -> None:
    """The check can fail: at 2 and 5 rad/s the real pencil tracked on the run's grid puts
    the rigid whirls (nutation and precession) on each other's conjugates from between 390
    and 400 kPa on (off by more than 1e-5 of the spectral radius); at 20 and 60 rad/s it is
    the finer grid's too."""
    model, q = spinning
    real = sweep_roots(model, q, half_size=False)
    finer = _finer_real(model, q)
    coarse = _offset(real.roots, finer)
    rate = model.roll_rate
    if abs(rate) >= 10.0:
        assert coarse < 1e-9, (rate, coarse)
        return
    assert coarse > 1e-5, (rate, coarse)
    off = np.abs(real.roots - finer) > 1e-5 * np.max(np.abs(finer), axis=1, keepdims=True)
    first = int(np.flatnonzero(off.any(axis=1))[0])
    assert 3.9e5 <= q[first] <= 4.0e5, q[first]
    names = {real.branch_labels[j].removesuffix(" (conj)") for j in np.flatnonzero(off.any(0))}
    assert names == {"nutation", "precession"}, names

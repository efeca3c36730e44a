"""Properties of the model assembly and the transfer-function blocks (Hypothesis)."""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).parents[1] / "unit"))
from test_model_support import seed_loop, tail_aero, uniform_vehicle

from servoelastic.aero.result import ControlInput, PiecewiseLinear, PointLift
from servoelastic.control.transfer import realise, series
from servoelastic.model.pitch import build_pitch_model
from servoelastic.model.roll import build_roll_model
from servoelastic.vehicle import Flight, TransferFunction

FLIGHT = Flight(mach=2.0, speed=600.0)
MODES = uniform_vehicle(3, torsion_modes=2)
AERO = tail_aero(MODES.cg_station)
coefficient = st.floats(-10.0, 10.0, allow_nan=False).filter(lambda c: abs(c) > 1e-3)


@st.composite
def transfer_functions(draw: st.DrawFn) -> TransferFunction:
    # stable denominators from random real roots, numerators of degree <= denominator
    n = draw(st.integers(0, 4))
    roots = draw(st.lists(st.floats(-50.0, -0.1), min_size=n, max_size=n))
    den = np.atleast_1d(np.poly(roots)) * draw(coefficient)
    m = draw(st.integers(0, n))
    num = draw(st.lists(coefficient, min_size=m + 1, max_size=m + 1))
    return TransferFunction(tuple(num), tuple(float(c) for c in den))


#: A biproper block's response is ``D + C (sI - A)^-1 B``: where it is much smaller than the
#: feedthrough ``D`` the sum cancels, and its round-off is a few ulps of ``|D|``, not of the
#: response. The absolute tolerance is therefore 100 ulps of ``|D|`` on top of 1e-12.
ULPS = 100.0 * np.finfo(float).eps


@settings(max_examples=40, deadline=None)
@given(transfer_functions(), transfer_functions())
@example(  # (s+50)^4 below, feedthrough 64 against a response of 7e-6 at 0.7 rad/s
    a=TransferFunction((2.0, 1.0, 1.0, 2.0, 1.0), (0.03125, 6.25, 468.75, 15625.0, 195312.5)),
    b=TransferFunction((2.0, 1.0, 1.0, 1.0, 1.0), (0.03125, 1.65625, 4.78125, 4.71875, 1.5625)),
)
def test_realisation_and_series_reproduce_the_response(
    a: TransferFunction, b: TransferFunction
) -> None:
    """The state-space blocks are the transfer functions: C (sI - A)^-1 B + D = num/den."""
    s = np.array([0.7j, 3.0 + 10j, 200j])

    def value(tf: TransferFunction) -> np.ndarray:
        return np.polyval(tf.numerator, s) / np.polyval(tf.denominator, s)

    block = realise(a)
    atol = 1e-12 + ULPS * abs(block.D)
    assert np.allclose(block.frequency_response(s), value(a), rtol=1e-8, atol=atol)
    chain = series(realise(a), realise(b))
    atol = 1e-12 + ULPS * abs(chain.D)
    assert np.allclose(chain.frequency_response(s), value(a) * value(b), rtol=1e-7, atol=atol)


def _matched(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``a`` and ``b`` (roots, 1/s) in the order of the pairing that makes them nearest
    (an assignment, ``scipy.optimize.linear_sum_assignment`` on ``|a_i - b_j|``). Sorting
    them instead (``np.sort_complex``, by real part first) puts roots whose real parts are
    round-off about zero in different orders: a near-zero pair at +-6e-7j against a
    real root at 1e-14 compares the pair's member with the root."""
    from scipy.optimize import linear_sum_assignment

    rows, cols = linear_sum_assignment(np.abs(a[:, None] - b[None, :]))
    return a[rows], b[cols]


@settings(max_examples=25, deadline=None)
@given(st.floats(0.05, 20.0), st.floats(0.0, 1e6), st.floats(-0.2, 0.2))
@example(scale=2.0, qbar=1e-8, gain=1e-8)  # near-zero roots that sort in different orders
def test_mode_shape_scaling_does_not_change_the_poles(
    scale: float, qbar: float, gain: float
) -> None:
    """The modal coordinates' normalisation is arbitrary: shapes times k, generalised masses
    times k^2 is a change of state scaling (similarity), so the poles are unchanged."""
    scaled = replace(
        MODES,
        bending_dofs=MODES.bending_dofs * scale,
        bending_generalized_mass=MODES.bending_generalized_mass * scale**2,
        torsion_dofs=MODES.torsion_dofs * scale,
        torsion_generalized_inertia=MODES.torsion_generalized_inertia * scale**2,
    )
    for build in (build_pitch_model, build_roll_model):
        loop = seed_loop("pitch" if build is build_pitch_model else "roll", gain=gain)
        a = np.linalg.eigvals(build(MODES, AERO, FLIGHT, loop).state_matrix(qbar))
        b = np.linalg.eigvals(build(scaled, AERO, FLIGHT, loop).state_matrix(qbar))
        assert np.allclose(*_matched(a, b), rtol=1e-7, atol=1e-6)


@settings(max_examples=25, deadline=None)
@given(st.floats(0.1, 10.0), st.floats(1e3, 1e6))
def test_aerodynamics_enter_only_as_qbar_times_l(factor: float, qbar: float) -> None:
    """Every aerodynamic term is linear in qbar at fixed speed: scaling l(s), the point
    lifts and the control effectiveness by c is the same as scaling qbar by c."""
    d = AERO.distributed
    scaled = replace(
        AERO,
        distributed=PiecewiseLinear(d.start, d.end, d.value_start * factor, d.value_end * factor),
        points=tuple(
            PointLift(p.name, p.station, p.normal_force_slope * factor) for p in AERO.points
        ),
        controls=tuple(
            ControlInput(c.name, c.channel, c.station, c.effectiveness * factor)
            for c in AERO.controls
        ),
    )
    loop = seed_loop()
    a = build_pitch_model(MODES, AERO, FLIGHT, loop).state_matrix(qbar * factor)
    b = build_pitch_model(MODES, scaled, FLIGHT, loop).state_matrix(qbar)
    assert np.allclose(a, b, rtol=1e-12, atol=1e-12 * np.abs(a).max())


@settings(max_examples=25, deadline=None)
@given(st.floats(-0.3, 0.3), st.floats(-0.3, 0.3), st.floats(0.0, 1e6))
def test_with_gain_is_the_model_built_at_that_gain(g1: float, g2: float, qbar: float) -> None:
    a = build_pitch_model(MODES, AERO, FLIGHT, seed_loop(gain=g1)).with_gain(g2)
    b = build_pitch_model(MODES, AERO, FLIGHT, seed_loop(gain=g2))
    assert np.allclose(a.state_matrix(qbar), b.state_matrix(qbar), rtol=1e-12, atol=1e-9)

"""The study's smallest gain margin is the smallest ``|GM|`` of the full margin analysis.

:func:`servoelastic.margins.crossovers.smallest_gain_margin_db` runs the same grid and the
same Brent refinement as :func:`servoelastic.margins.margins.loop_margins` without naming
the crossings, so the two must agree to the bit, at several dynamic pressures and gains of
the bundled loop (several phase crossovers, upward and downward).
"""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.case.load import load_case
from servoelastic.cli.margins import build_loop_models
from servoelastic.margins.crossovers import gain_margin_db, smallest_gain_margin_db
from servoelastic.margins.frequency_response import OpenLoop, open_loop
from servoelastic.margins.margins import loop_margins


@pytest.fixture(scope="module")
def pitch():
    vehicle = load_case(None, ["analysis.bending_modes=4", "analysis.torsion_modes=0"])
    return build_loop_models(vehicle)["pitch"]


@pytest.mark.parametrize("dynamic_pressure", [2.0e4, 6.0e4, 1.2e5])
def test_equal_to_the_full_analysis(pitch, dynamic_pressure: float) -> None:
    loop = open_loop(pitch, dynamic_pressure)
    full = loop_margins(loop)
    assert full.gain_margins, "the case must have a phase crossover"
    assert smallest_gain_margin_db(loop) == min(abs(g.db) for g in full.gain_margins)


def test_the_smallest_of_several_crossovers(pitch) -> None:
    # four times the gain: more than one phase crossover to take the smallest of
    loop = open_loop(pitch, 6.0e4).with_gain(4.0 * pitch.loop.gain)
    full = loop_margins(loop)
    assert len(full.gain_margins) >= 2
    assert smallest_gain_margin_db(loop) == min(abs(g.db) for g in full.gain_margins)


def test_no_phase_crossover_is_none() -> None:
    # L = k / (s + 1): phase between 0 and -90 deg, never on the negative real axis
    loop = OpenLoop(A=np.array([[-1.0]]), B=np.array([1.0]), C=np.array([-1.0]), gain=2.0)
    assert not loop_margins(loop).gain_margins
    assert smallest_gain_margin_db(loop) is None


def test_gain_margin_sign() -> None:
    assert gain_margin_db(-0.1 + 0j) == pytest.approx(20.0)
    assert gain_margin_db(-10.0 + 0j) == pytest.approx(-20.0)


def test_the_grid_and_its_evaluator_are_frequency_responses(pitch) -> None:
    # response_and_evaluator: frequency_response's grid and the Schur form it evaluated,
    # both to the bit, so the study refines on the grid's own evaluator
    from servoelastic.margins.frequency_response import (
        SchurLoop,
        frequency_response,
        response_and_evaluator,
    )

    loop = open_loop(pitch, 6.0e4)
    response, evaluate = response_and_evaluator(loop)
    plain = frequency_response(loop)
    assert np.array_equal(response.omega, plain.omega)
    assert np.array_equal(response.response, plain.response)
    fresh = SchurLoop.from_loop(loop)
    assert np.array_equal(evaluate.T, fresh.T) and np.array_equal(evaluate.b, fresh.b)
    assert np.array_equal(evaluate.c, fresh.c) and evaluate.gain == fresh.gain
    narrow = response_and_evaluator(loop, 1.0, 100.0)[0]
    assert np.array_equal(narrow.omega, frequency_response(loop, 1.0, 100.0).omega)


def test_one_frequency_at_is_the_array_call(pitch) -> None:
    from servoelastic.margins.frequency_response import SchurLoop

    evaluate = SchurLoop.from_loop(open_loop(pitch, 6.0e4))
    for w in np.geomspace(1e-3, 1e4, 97):
        assert evaluate.at(1j * w) == complex(evaluate(1j * w))
    pole = complex(evaluate.T[0, 0])  # exactly an open-loop pole: not finite, either way
    assert np.isnan(evaluate.at(pole)) == np.isnan(complex(evaluate(pole)))
    assert not np.isfinite(evaluate.at(pole))

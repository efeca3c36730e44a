"""The numerical guard ``case.guards.stage``: what it turns into one field-named line."""

from __future__ import annotations

import numpy as np
import pytest

from servoelastic.case import CaseError
from servoelastic.case.guards import stage


def _message(exc: BaseException, name: str = "sweep") -> str:
    with pytest.raises(CaseError) as raised, stage(name):
        raise exc
    return str(raised.value)


def test_numpy_wording_becomes_plain_words() -> None:
    message = _message(ValueError("array must not contain infs or NaNs"), "model")
    assert message.startswith("control: the linear model could not be built (a matrix came ")
    assert "infs or NaNs" not in message
    minor = _message(np.linalg.LinAlgError("1-th leading minor not positive definite"), "modes")
    assert "a mass or stiffness matrix is not positive definite" in minor
    assert "leading minor" not in minor


def test_overflow_wording_becomes_plain_words() -> None:
    overflow = _message(OverflowError(34, "Numerical result out of range"), "margins")
    assert "(a number overflowed)" in overflow and "34" not in overflow
    nan = _message(ValueError("cannot convert float NaN to integer"), "margins")
    assert "(a number came out NaN)" in nan


def test_a_solver_that_does_not_converge_is_a_field_named_line() -> None:
    # scipy's iterative solvers raise a bare RuntimeError
    message = _message(RuntimeError("Failed to converge after 100 iterations."))
    assert message.startswith("analysis.dynamic_pressure: the dynamic-pressure sweep could not")
    assert "an iterative solution did not converge" in message


def test_programming_errors_are_not_turned_into_input_errors() -> None:
    with pytest.raises(NotImplementedError), stage("sweep"):
        raise NotImplementedError("a bug, not bad input")
    with pytest.raises(KeyError), stage("sweep"):
        raise KeyError("a bug")


def test_envelope_and_trajectory_name_their_sections() -> None:
    assert _message(ZeroDivisionError("x"), "envelope").startswith("analysis.envelope: ")
    assert _message(OverflowError("x"), "trajectory").startswith("trajectory: ")

"""Gain and phase crossovers of a loop transfer ``L(j omega)``, located exactly.

Each crossing is bracketed on the grid of
:func:`~servoelastic.margins.frequency_response.frequency_response` and solved to machine
precision by Brent's method on the exact ``L(j omega)`` (in ``log omega``). Conventions as in
:mod:`~servoelastic.margins.margins`: a gain crossover is where ``|L| = 1``, a phase
crossover where ``L`` crosses the negative real axis. :func:`smallest_gain_margin_db` is
what a study needs of a loop: the smallest ``|GM|`` without naming the crossings.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.optimize

from servoelastic.margins.frequency_response import (
    ComplexArray,
    OpenLoop,
    SchurLoop,
    response_and_evaluator,
)
from servoelastic.vehicle import FloatArray


def _in_log_omega(function: Callable[[float], float]) -> Callable[[float], float]:
    """``function`` of ``log omega`` (crossings are found in ``log omega``: the grid is
    logarithmic and so is a root's scale), each value computed once."""
    seen: dict[float, float] = {}  # a root is a point evaluated: its residual is kept

    def f(log_w: float) -> float:
        value = seen.get(log_w)
        if value is None:
            value = seen[log_w] = float(function(float(np.exp(log_w))))
        return value

    return f


def _root_or_none(f: Callable[[float], float], root: float) -> float | None:
    """``exp(root)`` (rad/s) where ``f`` is a root there (``|f| <= 1e-6``), not a
    discontinuity (a zero or a pole of ``L`` on the axis, whose phase jumps by 180 deg
    without passing through a crossover); None otherwise."""
    residual = f(root)
    if not np.isfinite(residual) or abs(residual) > 1e-6:
        return None
    return float(np.exp(root))


def brent(function: Callable[[float], float], lo: float, hi: float) -> float | None:
    """The root (rad/s) of ``function`` between ``lo`` and ``hi``, or None when there is none.

    The grid saw a sign change in ``lo .. hi``; the exact evaluation is refined only where it
    changes sign too (the grid's response and the exact one can disagree in the last digits
    right at a crossing that sits on a grid point, or at a zero of ``L`` on the axis, where
    the phase jumps by 180 deg). A bracket without a sign change of the exact function is not
    a crossing, and neither is a jump: the refined point must be a root of ``function``
    (``|f| <= 1e-6``), not a discontinuity.
    """
    f = _in_log_omega(function)
    a, b = float(np.log(lo)), float(np.log(hi))
    fa, fb = f(a), f(b)
    if not (np.isfinite(fa) and np.isfinite(fb)) or fa * fb > 0.0:
        return None
    if fa == 0.0 or fb == 0.0:
        root = a if fa == 0.0 else b
    else:
        root = float(scipy.optimize.brentq(f, a, b, xtol=1e-13))
    return _root_or_none(f, root)


def interpolated(
    function: Callable[[float], float], lo: float, hi: float, near: float
) -> float | None:
    """The root (rad/s) of ``function`` in a narrow bracket ``lo .. hi`` around a close
    estimate ``near`` of it, by one linear interpolation in ``log omega``, or None where
    there is none (as :func:`brent`).

    The interpolation is across the half of the bracket, ``lo .. near`` or ``near .. hi``,
    where ``function`` changes sign. Its error is at most ``|r - near| |r - end|
    max|f''| / (2 min|f'|)`` for the root ``r`` and that half's far end: with ``near`` a
    zero of the loop's odd part (a few ``1e-14`` relative from the crossover) in a ``1e-8``
    bracket (:func:`servoelastic.margins.phase_zeros.phase_crossovers`), about ``1e-22``
    times ``|f''/f'|``. Four evaluations, ``near``'s shared with the caller: Brent's method
    in the same bracket took about one more to reach its ``1e-13`` (``python
    benchmarks/bench_study.py --sample-stages``: 19.54 -> 16.35 evaluations of ``L`` a
    study sample, 3.09 crossovers). Where ``function`` is not finite at ``near`` the whole
    bracket is interpolated.
    """
    f = _in_log_omega(function)
    a, m, b = float(np.log(lo)), float(np.log(near)), float(np.log(hi))
    fa, fm, fb = f(a), float(function(near)), f(b)  # at ``near`` itself, as the caller was
    if not (np.isfinite(fa) and np.isfinite(fb)) or fa * fb > 0.0:
        return None
    if fa == 0.0 or fb == 0.0 or fm == 0.0:
        root = a if fa == 0.0 else b if fb == 0.0 else m
    else:
        if np.isfinite(fm) and a < m < b:
            a, fa, b, fb = (a, fa, m, fm) if fa * fm < 0.0 else (m, fm, b, fb)
        root = a - fa * (b - a) / (fb - fa)
    return _root_or_none(f, root)


def side(values: np.ndarray) -> np.ndarray:
    """Sign of each value, 0 counted as +1: a crossing exactly on a grid point (value 0) is
    counted once, in the interval it ends or starts; NaN (L = 0 or inf) never brackets."""
    out = np.sign(values)
    out[out == 0] = 1.0
    return out


def gain_crossovers(evaluate: SchurLoop, omega: FloatArray, response: ComplexArray) -> list[float]:
    """Every gain crossover ``|L(j w)| = 1`` (rad/s) bracketed on ``omega``, ascending."""

    def log_gain(w: float) -> float:
        size = abs(complex(evaluate(1j * w)))
        return float(np.log(size)) if size > 0.0 else -np.inf

    finite = np.isfinite(response) & (response != 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        log_mag = np.log(np.where(finite, np.abs(response), np.nan))
    gain_side = side(log_mag)
    found = (
        brent(log_gain, omega[i], omega[i + 1])
        for i in np.flatnonzero(gain_side[:-1] * gain_side[1:] < 0)
    )
    return [w for w in found if w is not None]


def phase_crossovers(
    evaluate: SchurLoop, omega: FloatArray, response: ComplexArray
) -> list[tuple[float, complex]]:
    """Every phase crossover (rad/s) bracketed on ``omega``, ascending, with ``L`` there
    (real part negative)."""

    # SchurLoop.at: one frequency without the array handling (another evaluator: its call)
    at = getattr(evaluate, "at", None) or (lambda s: complex(evaluate(s)))
    sin_phase, value_at = sin_phase_of(at)

    finite = np.isfinite(response) & (response != 0)
    magnitude = np.where(finite, np.abs(response), np.nan)
    with np.errstate(divide="ignore", invalid="ignore"):
        sin_ph = response.imag / magnitude
    phase_side = side(sin_ph)
    out = []
    for i in np.flatnonzero(phase_side[:-1] * phase_side[1:] < 0):
        if not (response[i].real < 0.0 and response[i + 1].real < 0.0):
            continue
        w = brent(sin_phase, omega[i], omega[i + 1])
        if w is None:
            continue
        value = value_at(w)
        if value.real < 0.0:
            out.append((w, value))
    return out


def sin_phase_of(
    at: Callable[[complex], complex],
) -> tuple[Callable[[float], float], Callable[[float], complex]]:
    """``sin(phase)`` of ``L(j w)`` from ``at(s) = L(s)`` (NaN where ``L`` is 0 or not
    finite), and ``L(j w)``, each ``L`` evaluated once per ``w`` (rad/s): a crossover's
    value is taken where Brent's method left it."""
    values: dict[float, complex] = {}

    def value_at(w: float) -> complex:
        value = values.get(w)
        if value is None:
            value = values[w] = at(1j * w)
        return value

    def sin_phase(w: float) -> float:
        value = value_at(w)
        size = abs(value)
        return value.imag / size if size > 0.0 and np.isfinite(size) else np.nan

    return sin_phase, value_at


def gain_margin_db(value: complex) -> float:
    """The gain margin (dB) of a phase crossover where ``L = value``: ``-20 log10 |L|``."""
    return float(-20.0 * np.log10(abs(value)))


def smallest_gain_margin_db(
    loop: OpenLoop, omega_min: float | None = None, omega_max: float | None = None
) -> float | None:
    """The smallest ``|GM|`` (dB) of ``loop`` in ``omega_min .. omega_max`` (rad/s, default
    as :func:`~servoelastic.margins.frequency_response.frequency_response`), None without
    a phase crossover.

    The same crossings, to the bit, as
    :func:`~servoelastic.margins.margins.loop_margins`'s gain margins, without naming them,
    the phase margins or the modes' stabilisation.
    """
    # the grid's Schur form serves the refinement too (SchurLoop.from_loop of the same loop)
    response, evaluate = response_and_evaluator(loop, omega_min, omega_max)
    crossings = phase_crossovers(evaluate, response.omega, response.response)
    return min((abs(gain_margin_db(value)) for _, value in crossings), default=None)


__all__ = [
    "brent",
    "gain_crossovers",
    "gain_margin_db",
    "interpolated",
    "phase_crossovers",
    "side",
    "sin_phase_of",
    "smallest_gain_margin_db",
]

"""The local fixed point of one matched-envelope crossing: Newton's method on the root
instead of a sweep (:mod:`servoelastic.flight.envelope_fixed_point`).

:func:`local_start` runs the fixed point's steps on local crossings
(:func:`local_crossing_onset`: Newton's method on the root on the axis for flutter, the
nearest real generalised eigenvalue of ``(A0, -A1)`` for divergence), a few eigenproblems
per step instead of a sweep; :func:`local_result` keeps its converged crossing where the
seed is named and the crossing runs the seed's way, and otherwise the sweep-based fixed
point runs from there (docs/envelope.md, "Local fixed points").
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from servoelastic.flight.matched import (
    MAX_ITERATIONS,
    QBAR_RTOL,
    MatchedCrossing,
    matched_point,
)
from servoelastic.vehicle import FloatArray

if TYPE_CHECKING:
    from servoelastic.model.channel import ChannelModel
    from servoelastic.stability.crossings import Instability
    from servoelastic.stability.structural import Deflation

#: Newton passes (each at most :data:`servoelastic.stability.exact.NEWTON_STEPS` steps) of
#: a local flutter crossing; it stops earlier once a pass moves the crossing by less than
#: :data:`~servoelastic.stability.exact.STEP_RTOL` (the pass before converged and this one
#: moved it by rounding; under a threshold of 1e-13, below the rounding, 34 of the spinning
#: example's 53 local crossings ran all four passes, against 2 now:
#: ``python benchmarks/bench_eig_counts.py --newton --set flight.roll_rate=20``).
LOCAL_PASSES = 4


def secant_trial(history: list[tuple[float, float]], trial: float, grid: FloatArray) -> float:
    # a secant step on g(q) = q_c(u(q)) - q once two residuals are known, inside the grid
    if len(history) >= 2:
        (q0, g0), (q1, g1) = history[-2], history[-1]
        if g1 != g0:
            secant = q1 - g1 * (q1 - q0) / (g1 - g0)
            if grid[0] <= secant <= grid[-1]:
                return secant
    return trial


def local_start(
    build: Callable[[float], ChannelModel],
    seed: Instability,
    mach: float,
    grid: FloatArray,
    temperature_offset: float,
) -> tuple[float, int, tuple[Instability, float, bool | None] | None]:
    """A start for the fixed point of ``seed`` (Pa) from local crossings, the fixed-speed
    analyses it took, and where it converged the local fixed point: the crossing, the
    trial (Pa) whose matched speed's model gave it, and its direction
    (:func:`local_crossing_onset`).

    The fixed-point and secant steps of the sweep-based iteration, each ``q_c(u)``
    :func:`local_crossing` from the previous crossing; it stops at convergence
    (:data:`~servoelastic.flight.envelope.QBAR_RTOL`) or where the local crossing is lost
    (leaves the grid's range), returning the last trial it reached (and ``None``).
    """
    scale_floor = float(grid[-1]) * 1e-12
    crossing = seed
    trial = seed.dynamic_pressure
    history: list[tuple[float, float]] = []
    iterations = 0
    while iterations < MAX_ITERATIONS:
        speed = matched_point(mach, trial, temperature_offset).speed
        found = local_crossing_onset(build(speed), crossing)
        iterations += 1
        if found is None or not grid[0] <= found[0].dynamic_pressure <= grid[-1]:
            break
        crossing, onset = found
        residual = crossing.dynamic_pressure - trial
        if abs(residual) <= QBAR_RTOL * max(abs(crossing.dynamic_pressure), scale_floor):
            return crossing.dynamic_pressure, iterations, (crossing, trial, onset)
        history.append((trial, residual))
        trial = secant_trial(history, crossing.dynamic_pressure, grid)
    return trial, iterations, None


def local_result(
    seed: Instability,
    done: tuple[Instability, float, bool | None] | None,
    mach: float,
    temperature_offset: float,
) -> MatchedCrossing | None:
    """The local fixed point of a named ``seed`` as the envelope's crossing, or ``None``
    where a sweep must end it (``envelope_fixed_point._fixed_point``).

    ``done``: :func:`local_start`'s converged crossing, its trial (Pa) and its direction;
    ``None`` where it did not converge inside the grid. A seed a labelled sweep named
    (above :data:`~servoelastic.stability.exact.EXACT_MAX_STATES`) keeps its branch: the
    local crossing is its root continued from the seed in ``qbar`` and speed by Newton's
    method, which the converged speed's sweep would name as the seed's sweep did unless
    the two sweeps track their branches differently or the iteration went over to another
    root (that one :func:`~servoelastic.flight.envelope_fixed_point.matched_crossings`
    catches where the root is another seed's; the rest is not proven: on the twelve cases
    of ``benchmarks/envelope_table.py`` every crossing, its name and flags equal the full
    method's; docs/envelope.md, "Local fixed points"). Kept only where the crossing runs
    the seed's way (an onset where the seed is one), converged, with no sweep
    (``iterations`` 0); an unnamed seed (from the exact pencils) is named by a sweep.
    """
    if done is None or not seed.branch:
        return None
    crossing, trial, onset = done
    if onset is not seed.onset:
        return None
    return MatchedCrossing(
        kind=seed.kind,
        onset=seed.onset,
        dynamic_pressure=crossing.dynamic_pressure,
        frequency_hz=crossing.frequency_hz,
        branch=seed.branch,
        point=matched_point(mach, trial, temperature_offset),
        iterations=0,
        converged=True,
    )


def local_crossing(model: ChannelModel, previous: Instability) -> Instability | None:
    """The crossing of ``model`` of ``previous``'s kind nearest ``previous`` (Pa, Hz), found
    locally; ``None`` where there is none near (:func:`local_crossing_onset` without the
    direction)."""
    found = local_crossing_onset(model, previous)
    return None if found is None else found[0]


def local_crossing_onset(
    model: ChannelModel, previous: Instability
) -> tuple[Instability, bool | None] | None:
    """The crossing of ``model`` of ``previous``'s kind nearest ``previous`` (Pa, Hz), found
    locally, and whether its root moves into the right half-plane as ``qbar`` grows (an
    onset; ``None`` where the root is defective or its slope's real part zero); ``None``
    where there is no crossing near.

    Flutter: Newton's method on ``Re lambda(qbar) = 0`` from the root ``j 2 pi f`` at
    ``previous``'s dynamic pressure (:func:`servoelastic.stability.exact._newton`, the
    exact crossings' polish), kept when the root ends on the axis at a positive frequency;
    the direction is the sign of the real part of Newton's last slope ``d lambda / d qbar
    = (w^H A1 v) / (w^H v)`` (1/(s Pa); ``w``, ``v`` the root's left and right
    eigenvectors). Divergence: the real finite generalised eigenvalue of ``(A0, -A1)``
    nearest ``previous``, with the slope of the root through zero there
    (:func:`servoelastic.stability.real_crossings.pencil_roots`). The kind, direction
    flag and branch of the returned crossing are ``previous``'s.
    """
    from servoelastic.stability.exact import STEP_RTOL, _newton
    from servoelastic.stability.real_crossings import pencil_roots
    from servoelastic.stability.structural import ZERO_RTOL, deflate_structural

    deflation = deflate_structural(model.A0, model.A1)
    if deflation.A0.shape[0] == 0:
        return None
    q = previous.dynamic_pressure
    if previous.kind == "divergence":
        mu, slopes = pencil_roots(deflation.A0, deflation.A1)
        if mu.size == 0:
            return None
        k = int(np.argmin(np.abs(mu - q)))
        found = replace(previous, dynamic_pressure=float(mu[k]))
        return found, _direction(complex(slopes[k]))
    root = complex(0.0, 2.0 * np.pi * previous.frequency_hz)
    A0, A1 = _newton_pencil(model, deflation, q, root)
    slope: complex | None = None
    for _ in range(LOCAL_PASSES):
        moved, root, slope = _newton(A0, A1, q, root)
        if moved is None or not np.isfinite(moved):
            return None
        done = abs(moved - q) <= STEP_RTOL * max(abs(moved), 1.0)
        q = moved
        if done:
            break
    scale = float(np.max(np.abs(np.linalg.eigvals(A0 + q * A1))))
    if abs(root.real) > ZERO_RTOL * scale or root.imag <= ZERO_RTOL * scale:
        return None
    found = replace(previous, dynamic_pressure=q, frequency_hz=root.imag / (2.0 * np.pi))
    return found, None if slope is None else _direction(slope)


#: The half-size form is followed only where the root nearest the start is this much nearer
#: (relative) than the nearest root of the conjugate form: a forward and a backward whirl
#: close together (one in each form) are left to the real pencil, where Newton's method may
#: go over from one to the other as it did before the half-size form was used (what
#: ``envelope_fixed_point._shared`` catches).
HALF_CLEAR_RATIO = 0.25


def _newton_pencil(
    model: ChannelModel, deflation: Deflation, q: float, root: complex
) -> tuple[np.ndarray, np.ndarray]:
    """The pencil Newton's method follows ``root`` (1/s) on from ``q`` (Pa).

    The deflated real pencil, or for a spinning axisymmetric ``pitch_yaw`` model its
    half-size complex form ``H0 + qbar H1`` (:func:`servoelastic.stability.axisymmetric.
    model_half`; half the states, each eigenproblem about half the cost) or the conjugate
    of that form, whichever holds the root nearest ``root`` at ``q``, when that root is
    clear of the other form's (:data:`HALF_CLEAR_RATIO`). The real pencil's roots are those
    of ``H`` and their conjugates, so the root on the axis, its frequency and its slope are
    the real pencil's, to round-off."""
    from servoelastic.stability.axisymmetric import model_half

    half = model_half(model, deflation)
    if half is None:
        return deflation.A0, deflation.A1
    values = np.linalg.eigvals(half.H0 + q * half.H1)
    near, near_conj = np.min(np.abs(values - root)), np.min(np.abs(values.conj() - root))
    if near < HALF_CLEAR_RATIO * near_conj:
        return half.H0, half.H1
    if near_conj < HALF_CLEAR_RATIO * near:
        return half.H0.conj(), half.H1.conj()
    return deflation.A0, deflation.A1


def _direction(slope: complex) -> bool | None:
    # an onset where the root's real part grows with qbar; none where it does not move
    if not np.isfinite(slope.real) or slope.real == 0.0:
        return None
    return bool(slope.real > 0.0)


__all__ = [
    "HALF_CLEAR_RATIO",
    "LOCAL_PASSES",
    "local_crossing",
    "local_crossing_onset",
    "local_result",
    "local_start",
    "secant_trial",
]

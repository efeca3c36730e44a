"""The fixed point on the speed of one matched-envelope crossing
(:mod:`servoelastic.flight.envelope`).

A crossing of the matched sweep at one Mach solves ``q = q_c(u(q))``: ``q_c(u)`` the
crossing of the fixed-speed model ``A0 + qbar A1(u)``, ``u(q)`` the matched speed. Each
``q_c(u)`` the iteration accepts is a labelled sweep's (:func:`~servoelastic.flight.envelope.
fixed_speed_crossings` up to just past the crossing): its value refined by the stability
core and its branch named as a sweep names it.

The iteration is started close to its fixed point by a cheap local one
(:func:`local_start`): the same steps, each ``q_c(u)`` followed from the previous crossing
by Newton's method on the root on the axis (flutter) or taken from the real generalised
eigenvalues of ``(A0, -A1)`` nearest it (divergence), a few eigenproblems instead of a
sweep. The sweep-based iteration then runs from there exactly as from the seed, so its
first step usually meets :data:`~servoelastic.flight.envelope.QBAR_RTOL` at once: the reported
crossing is a sweep's at the converged speed, with one sweep per crossing instead of two
or more.

Where the seed is already named (a labelled sweep's, above
:data:`~servoelastic.stability.exact.EXACT_MAX_STATES`) and the local iteration converges
inside the grid with the seed's direction, that last sweep is skipped
(:func:`local_result`): the local fixed point is the crossing, with the seed's branch and
``iterations`` 0. Its value is the root on the axis to Newton's precision at the same
fixed-point tolerance, where the sweep's is refined to 1e-10; its name is the seed's,
which the sweep gives it too wherever it was checked (docs/envelope.md, "Local fixed
points"). ``matched_crossings(..., local=False)`` ends every crossing on a sweep.

The seeds themselves, the crossings of the first fixed-speed model, come from the exact
pencils (:func:`exact_seeds`) up to
:data:`~servoelastic.stability.exact.EXACT_MAX_STATES` deflated states: the crossings a
sweep reports, without the sweep. They are unnamed; the fixed point's sweep names each,
and a seed no sweep matched takes the name the first speed's sweep gives it.

The sweeps of one channel at one Mach are shared by speed and cut short where that cannot
change an answer (:mod:`servoelastic.flight.envelope_sweeps`): the fixed points run
longest sweep first, so that crossings at one speed (the isothermal layer, below sea
level) read their sweeps off one, and each sweep first stops a few points past the
expected crossing.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from servoelastic.flight.envelope_sweeps import SpeedSweeps, nearest, nearest_at_speed, short_stop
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

#: Newton passes (each :data:`servoelastic.stability.exact.NEWTON_STEPS` steps) of a local
#: flutter crossing; it stops earlier once the crossing moves by less than 1e-13 relative.
LOCAL_PASSES = 4


def matched_crossings(
    build: Callable[[float], ChannelModel],
    first: ChannelModel,
    mach: float,
    grid: FloatArray,
    temperature_offset: float = 0.0,
    *,
    local: bool = True,
) -> tuple[MatchedCrossing, ...]:
    """The crossings of one channel on the matched sweep at ``mach``, each a fixed point.

    Parameters
    ----------
    build : callable(speed) -> ChannelModel
        The channel's model at this Mach and a speed (m/s).
    first : ChannelModel
        ``build`` at a first speed; its crossings seed the iterations.
    mach : float
    grid : FloatArray
        Ascending dynamic pressures, Pa.
    temperature_offset : float
        K, the day of the atmosphere.
    local : bool
        Keep a named seed's local fixed point where it converges (:func:`local_result`)
        instead of ending on a sweep at its speed; ``False``: every crossing a sweep's
        (the full method, for the tests and benchmarks).
    """
    sweeps = SpeedSweeps(build, grid)
    exact = exact_seeds(first, grid)
    seeds = sweeps.crossings(first, grid.size) if exact is None else exact
    swept: tuple[Instability, ...] | None = None if exact is not None else seeds
    # each fixed point's local start, then its sweeps, the longest first: a shorter sweep
    # at a speed already swept is read off the longer one (the same numbers)
    locals_ = [local_start(sweeps.model, seed, mach, grid, temperature_offset) for seed in seeds]
    starts = [trial for trial, _, _ in locals_]
    found: list[MatchedCrossing | None] = [
        local_result(seed, done, mach, temperature_offset) if local else None
        for seed, (_, _, done) in zip(seeds, locals_, strict=True)
    ]
    swept_here = [i for i in range(len(seeds)) if found[i] is None]
    for i in sorted(swept_here, key=lambda i: -_first_stop(grid, seeds[i], starts[i])):
        found[i] = _fixed_point(sweeps, seeds[i], starts[i], mach, temperature_offset)
    out = []
    for seed, crossing in zip(seeds, found, strict=True):
        assert crossing is not None
        if not crossing.branch:
            # no sweep matched it (the fixed point left the range at once): the name a
            # sweep at the first speed gives it, as when the seeds were that sweep's
            swept = sweeps.crossings(first, grid.size) if swept is None else swept
            named = nearest(swept, seed)
            crossing = replace(crossing, branch="" if named is None else named.branch)
        out.append(crossing)
    return tuple(sorted(out, key=lambda c: (c.dynamic_pressure, c.branch)))


def exact_seeds(model: ChannelModel, grid: FloatArray) -> tuple[Instability, ...] | None:
    """The crossings a sweep of ``model`` over ``grid`` (Pa) reports, from the exact pencils
    (:func:`servoelastic.stability.exact.crossings_after_start`): kind, onset, dynamic
    pressure and frequency, unnamed (``branch`` ""; the fixed point's sweep names each).
    ``None`` above :data:`~servoelastic.stability.exact.EXACT_MAX_STATES` deflated states,
    where the pencils cost more than the sweep."""
    from servoelastic.stability import blas
    from servoelastic.stability.crossings import Instability
    from servoelastic.stability.exact import EXACT_MAX_STATES, crossings_after_start
    from servoelastic.stability.structural import deflate_structural

    deflation = deflate_structural(model.A0, model.A1)
    if deflation.A0.shape[0] > EXACT_MAX_STATES:
        return None
    with blas.one_thread():
        crossings = crossings_after_start(deflation, float(grid[0]), float(grid[-1]))
    return tuple(
        Instability(
            kind=c.kind,
            onset=bool(c.onset),
            dynamic_pressure=c.dynamic_pressure,
            frequency_hz=c.frequency / (2.0 * np.pi),
            branch="",
        )
        for c in crossings
    )


def _fixed_point(
    sweeps: SpeedSweeps,
    seed: Instability,
    start: float,
    mach: float,
    temperature_offset: float,
) -> MatchedCrossing:
    # Solve q = q_c(u(q)), q_c(u) the fixed-speed crossing at speed u, u(q) the matched
    # speed: plain fixed-point steps, then secant steps on g(q) = q_c(u(q)) - q once two
    # are known (the plain iteration is linear and slow where q_c depends strongly on u).
    # ``start``: the local start's trial near the fixed point (its local analyses are not
    # counted), so that the first sweep usually converges.
    grid = sweeps.grid
    scale_floor = float(grid[-1]) * 1e-12
    trial = start
    crossing, point = seed, matched_point(mach, trial, temperature_offset)
    history: list[tuple[float, float]] = []
    iterations, converged = 0, False
    while iterations < MAX_ITERATIONS:
        iterations += 1
        point = matched_point(mach, trial, temperature_offset)
        match = _crossing_at_speed(sweeps, sweeps.model(point.speed), crossing, trial)
        if match is None:
            break  # the crossing left the range at the matched speed: keep the last one
        crossing = match
        residual = crossing.dynamic_pressure - trial
        if abs(residual) <= QBAR_RTOL * max(abs(crossing.dynamic_pressure), scale_floor):
            converged = True
            break
        history.append((trial, residual))
        trial = crossing.dynamic_pressure
        trial = _secant(history, trial, grid)
    return MatchedCrossing(
        kind=crossing.kind,
        onset=crossing.onset,
        dynamic_pressure=crossing.dynamic_pressure,
        frequency_hz=crossing.frequency_hz,
        branch=crossing.branch,
        point=point,
        iterations=iterations,
        converged=converged,
    )


def _stop(grid: FloatArray, previous: Instability) -> int:
    # the sweep up to just past the crossing: the same start (and so the same branch
    # labels) at a fraction of the cost of the whole range
    return max(int(np.searchsorted(grid, previous.dynamic_pressure * 1.5)) + 2, 3)


def _first_stop(grid: FloatArray, seed: Instability, start: float) -> int:
    # the points of a fixed point's first sweep (seed: previous, start: expected)
    return min(_stop(grid, seed), short_stop(grid, seed.dynamic_pressure, start))


def _crossing_at_speed(
    sweeps: SpeedSweeps, model: ChannelModel, previous: Instability, expected: float
) -> Instability | None:
    grid = sweeps.grid
    stop = _stop(grid, previous)
    match = nearest_at_speed(sweeps, model, stop, previous, expected)
    if match is None and stop < grid.size:
        match = nearest(sweeps.crossings(model, grid.size), previous)
    return match


def _secant(history: list[tuple[float, float]], trial: float, grid: FloatArray) -> float:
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
        trial = _secant(history, crossing.dynamic_pressure, grid)
    return trial, iterations, None


def local_result(
    seed: Instability,
    done: tuple[Instability, float, bool | None] | None,
    mach: float,
    temperature_offset: float,
) -> MatchedCrossing | None:
    """The local fixed point of a named ``seed`` as the envelope's crossing, or ``None``
    where a sweep must end it (:func:`_fixed_point`).

    ``done``: :func:`local_start`'s converged crossing, its trial (Pa) and its direction;
    ``None`` where it did not converge inside the grid. A seed a labelled sweep named
    (above :data:`~servoelastic.stability.exact.EXACT_MAX_STATES`) keeps its branch: the
    local crossing is its root continued from the seed in ``qbar`` and speed by Newton's
    method, which the converged speed's sweep would name as the seed's sweep did unless
    the two sweeps track their branches differently (not proven; on the eight cases of
    ``benchmarks/envelope_table.py`` every such crossing, its name and flags equal the
    sweep-ended one's; docs/envelope.md, "Local fixed points"). Kept only where the
    crossing runs the seed's way (an onset where the seed is one), converged, with no
    sweep (``iterations`` 0); an unnamed seed (from the exact pencils) is named by a sweep.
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
    from servoelastic.stability.exact import _newton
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
    slope: complex | None = None
    for _ in range(LOCAL_PASSES):
        moved, root, slope = _newton(deflation.A0, deflation.A1, q, root)
        if moved is None or not np.isfinite(moved):
            return None
        done = abs(moved - q) <= 1e-13 * max(abs(moved), 1.0)
        q = moved
        if done:
            break
    scale = float(np.max(np.abs(np.linalg.eigvals(deflation.A0 + q * deflation.A1))))
    if abs(root.real) > ZERO_RTOL * scale or root.imag <= ZERO_RTOL * scale:
        return None
    found = replace(previous, dynamic_pressure=q, frequency_hz=root.imag / (2.0 * np.pi))
    return found, None if slope is None else _direction(slope)


def _direction(slope: complex) -> bool | None:
    # an onset where the root's real part grows with qbar; none where it does not move
    if not np.isfinite(slope.real) or slope.real == 0.0:
        return None
    return bool(slope.real > 0.0)


__all__ = [
    "LOCAL_PASSES",
    "exact_seeds",
    "local_crossing",
    "local_crossing_onset",
    "local_result",
    "local_start",
    "matched_crossings",
]

"""The fixed point on the speed of one matched-envelope crossing
(:mod:`servoelastic.flight.envelope`).

A crossing of the matched sweep at one Mach solves ``q = q_c(u(q))``: ``q_c(u)`` the
crossing of the fixed-speed model ``A0 + qbar A1(u)``, ``u(q)`` the matched speed. Each
``q_c(u)`` the iteration accepts is a labelled sweep's (:func:`~servoelastic.flight.envelope.
fixed_speed_crossings` up to just past the crossing): its value refined by the stability
core and its branch named as a sweep names it.

The iteration is started close to its fixed point by a cheap local one
(:func:`~servoelastic.flight.envelope_local.local_start`): the same steps, each ``q_c(u)``
followed from the previous crossing by Newton's method on the root on the axis (flutter)
or taken from the real generalised eigenvalues of ``(A0, -A1)`` nearest it (divergence),
a few eigenproblems instead of a sweep. The sweep-based iteration then runs from there
exactly as from the seed, so its first step usually meets
:data:`~servoelastic.flight.envelope.QBAR_RTOL` at once: the reported crossing is a
sweep's at the converged speed, with one sweep per crossing instead of two or more.

Where the seed is already named (a labelled sweep's, above
:data:`~servoelastic.stability.exact.EXACT_MAX_STATES`) and the local iteration converges
inside the grid with the seed's direction, that last sweep is skipped
(:func:`~servoelastic.flight.envelope_local.local_result`): the local fixed point is the
crossing, with the seed's branch and ``iterations`` 0. Its value is the root on the axis
to Newton's precision at the same fixed-point tolerance, where the sweep's is refined to
1e-10; its name is the seed's, which the sweep gives it too wherever it was checked. A
local fixed point on the same crossing as another seed's (:func:`_shared`: its Newton
iteration went over to a root another seed continues) is ended on a sweep after all, as
are the others there (docs/envelope.md, "Local fixed points").
``matched_crossings(..., local=False)`` ends every crossing on a sweep.

The seeds themselves, the crossings of the first fixed-speed model, come from the exact
pencils (:func:`exact_seeds`) up to
:data:`~servoelastic.stability.exact.EXACT_MAX_STATES` deflated states: the crossings a
sweep reports, without the sweep. They are unnamed; the fixed point's sweep names each,
and a seed no sweep matched takes the name the first speed's sweep gives it. Two whose
fixed points end on one crossing are named so and run again (:func:`_repeated`): one of
them had taken another branch's crossing, which a named seed never does
(:func:`~servoelastic.flight.envelope_sweeps.nearest`; docs/envelope.md, point 5).

The sweeps of one channel at one Mach are shared by speed and cut short where that cannot
change an answer (:mod:`servoelastic.flight.envelope_sweeps`): the fixed points run
longest sweep first, so that crossings at one speed (the isothermal layer, below sea
level) read their sweeps off one, and each sweep first stops a few points past the
expected crossing.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from servoelastic.flight.envelope_local import local_result, local_start, secant_trial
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
        Keep a named seed's local fixed point where it converges
        (:func:`~servoelastic.flight.envelope_local.local_result`) and shares its crossing
        with no other seed, instead of ending on a sweep at its speed; ``False``: every
        crossing a sweep's (the full method, for the tests and benchmarks).
    """
    sweeps = SpeedSweeps(build, grid)
    exact = exact_seeds(first, grid)
    seeds = list(sweeps.crossings(first, grid.size) if exact is None else exact)
    swept: tuple[Instability, ...] | None = None if exact is not None else tuple(seeds)
    # each fixed point's local start, then its sweeps, the longest first: a shorter sweep
    # at a speed already swept is read off the longer one (the same numbers)
    locals_ = [local_start(sweeps.model, seed, mach, grid, temperature_offset) for seed in seeds]
    starts = [trial for trial, _, _ in locals_]
    found: list[MatchedCrossing | None] = [
        local_result(seed, done, mach, temperature_offset) if local else None
        for seed, (_, _, done) in zip(seeds, locals_, strict=True)
    ]
    kept = [c is not None for c in found]
    swept_here = [i for i in range(len(seeds)) if not kept[i]]
    while swept_here:
        for i in sorted(swept_here, key=lambda i: -_first_stop(grid, seeds[i], starts[i])):
            found[i] = _fixed_point(sweeps, seeds[i], starts[i], mach, temperature_offset)
            kept[i] = False
        # a local fixed point on another one's crossing (its Newton iteration went over to
        # a root another seed continues): the sweeps decide, as without the local ones
        swept_here = _shared(found, kept)

    def first_name(seed: Instability) -> str:
        # the name the first speed's sweep gives a seed (its crossing there), as when the
        # seeds are that sweep's; the sweep solved once, where a name is asked for
        nonlocal swept
        swept = sweeps.crossings(first, grid.size) if swept is None else swept
        named = nearest(swept, seed)
        return "" if named is None else named.branch

    for i in _repeated(seeds, found):
        # unnamed seeds (the exact pencils') whose fixed points end on one crossing: one of
        # them took another branch's crossing at its matched speed. Named as the first
        # speed's sweep names them (as swept seeds are), each runs again on its own branch,
        # and one whose branch has no such crossing there stops, unconverged
        name = first_name(seeds[i])
        if name:
            seeds[i] = replace(seeds[i], branch=name)
            found[i] = _fixed_point(sweeps, seeds[i], starts[i], mach, temperature_offset)
    out = []
    for seed, crossing in zip(seeds, found, strict=True):
        assert crossing is not None
        if not crossing.branch:
            # no sweep matched it (the fixed point left the range at once)
            crossing = replace(crossing, branch=first_name(seed))
        out.append(crossing)
    return tuple(sorted(out, key=lambda c: (c.dynamic_pressure, c.branch)))


#: Two crossings of one kind and direction this close (relative) are the same crossing.
SAME_RTOL = 1e-8


def _shared(found: list[MatchedCrossing | None], kept: list[bool]) -> list[int]:
    """The local fixed points (``kept``) on the same crossing as another of ``found``: of
    its kind and direction, ``qbar`` within :data:`SAME_RTOL` relative."""
    return [i for i in range(len(found)) if kept[i] and _on_another(found, i, by_branch=False)]


def _repeated(seeds: Sequence[Instability], found: list[MatchedCrossing | None]) -> list[int]:
    """The unnamed seeds whose fixed points end on the same crossing as another seed's
    (kind, direction and branch, ``qbar`` within :data:`SAME_RTOL` relative)."""
    return [
        i
        for i, seed in enumerate(seeds)
        if not seed.branch and _on_another(found, i, by_branch=True)
    ]


def _on_another(found: list[MatchedCrossing | None], i: int, *, by_branch: bool) -> bool:
    """``found[i]`` is the crossing of another of ``found``: of its kind and direction (and
    branch, ``by_branch``), ``qbar`` within :data:`SAME_RTOL` relative."""
    a = found[i]
    if a is None:
        return False
    return any(
        j != i
        and b is not None
        and (a.kind, a.onset) == (b.kind, b.onset)
        and (not by_branch or a.branch == b.branch)
        and abs(a.dynamic_pressure - b.dynamic_pressure)
        <= SAME_RTOL * max(abs(a.dynamic_pressure), abs(b.dynamic_pressure))
        for j, b in enumerate(found)
    )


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
        trial = secant_trial(history, trial, grid)
    if not converged:
        # where the iteration stopped depends on its path (the local start's trial, the
        # last step): reported at the matched point of the crossing it keeps, so that the
        # row's qbar, altitude and speed are one point of the matched line
        point = matched_point(mach, crossing.dynamic_pressure, temperature_offset)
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
        crossings, names = sweeps.crossings_and_names(model, grid.size)
        match = nearest(crossings, previous, names)
    return match


__all__ = ["SAME_RTOL", "exact_seeds", "matched_crossings"]

"""One channel's fixed-speed models and labelled sweeps at one Mach, shared by speed.

Every crossing's fixed point on the speed (:mod:`servoelastic.flight.envelope_fixed_point`)
ends on a labelled sweep of the fixed-speed model at its converged speed, from the grid's
first point to just past the crossing. Crossings whose matched speeds are the same float
sweep the same model: all those in the isothermal layer (11 to 20 km, where the speed of
sound is constant), all those below sea level (held at the sea-level speed) or above the
model's top, and the seeds' own sweep when the grid's median lies there too. Such a sweep
is solved once, over the longest range asked for at that speed, and a shorter one is read
off it (:func:`prefix_sweep`): the same numbers a sweep of the shorter range computes, so
the crossings, their values and their names do not change.

The models are built once per speed as well (:meth:`SpeedSweeps.model`): the local start
and the fixed point ask for the same speed several times where the speed does not move.
"""

from __future__ import annotations

from collections.abc import Callable, Collection
from typing import TYPE_CHECKING

import numpy as np

from servoelastic.vehicle import FloatArray

if TYPE_CHECKING:
    from servoelastic.model.channel import ChannelModel
    from servoelastic.stability.crossings import Instability
    from servoelastic.stability.sweep import RootSweep


def prefix_sweep(sweep: RootSweep, stop: int) -> RootSweep | None:
    """The sweep of the first ``stop`` points of ``sweep``'s grid, read off ``sweep``;
    ``None`` where it cannot be (then sweep the shorter range itself).

    Equal, field by field, to :func:`servoelastic.stability.sweep.sweep_roots` of the same
    model on ``sweep.dynamic_pressure[:stop]``:

    - the tracked roots: the tracking (:func:`servoelastic.stability.tracking.track_in_blocks`)
      decides each step from the points up to it, in every pass, and its blocks start at
      the same grid points, so the roots of a prefix are the prefix of the roots;
    - the neutral band is per point;
    - the structural backstop (a branch inside the band at every point) is taken over the
      prefix again; where it differs from ``sweep``'s (a branch neutral over the prefix that
      leaves the band later), ``None``: the branch names depend on it;
    - otherwise the branch names, which depend only on the first two points, the
      eigenvectors at the first one and those flags, are ``sweep``'s.

    Parameters
    ----------
    sweep : RootSweep
        A labelled sweep (:func:`~servoelastic.stability.sweep.sweep_roots`).
    stop : int
        Points kept, ``2 <= stop <= len(sweep.dynamic_pressure)``.
    """
    from servoelastic.stability.structural import zero_tolerance
    from servoelastic.stability.sweep import RootSweep

    if not 2 <= stop <= sweep.dynamic_pressure.size:
        return None
    roots = sweep.roots[:stop]
    # as sweep_roots' with_structural: the deflated zeros (exact zeros) are inside the band
    tol = zero_tolerance(roots)
    structural = np.all(np.abs(roots) <= tol[:, None], axis=0)
    if not np.array_equal(structural, sweep.structural):
        return None
    return RootSweep(
        channel=sweep.channel,
        gain=sweep.gain,
        dynamic_pressure=sweep.dynamic_pressure[:stop],
        roots=roots,
        branch_labels=sweep.branch_labels,
        structural=structural,
        zero_tolerance=tol,
    )


class SpeedSweeps:
    """One channel's models and labelled sweeps at one Mach over ``grid`` (Pa), by speed.

    Holds at most one model and one sweep (the longest asked for) per speed, m/s; the
    crossings it returns are those of
    :func:`servoelastic.flight.matched.fixed_speed_crossings` of the same model and range.
    Lives for one channel at one Mach (:func:`~.envelope_fixed_point.matched_crossings`).

    Parameters
    ----------
    build : callable(speed) -> ChannelModel
        The channel's model at this Mach and a speed (m/s).
    grid : FloatArray
        Ascending dynamic pressures, Pa.
    """

    def __init__(self, build: Callable[[float], ChannelModel], grid: FloatArray) -> None:
        self._build = build
        self.grid = grid
        self._models: dict[float, ChannelModel] = {}
        self._sweeps: dict[float, tuple[ChannelModel, RootSweep]] = {}
        #: sweeps solved, and sweeps read off a longer one (for the tests and benchmarks)
        self.solved = 0
        self.reused = 0

    def model(self, speed: float) -> ChannelModel:
        """``build(speed)``, built once per speed (m/s)."""
        if speed not in self._models:
            self._models[speed] = self._build(speed)
        return self._models[speed]

    def covers(self, model: ChannelModel, stop: int) -> bool:
        """A sweep of ``model`` over at least ``stop`` points is kept (so a sweep of the
        first ``stop`` points costs no eigenproblem, unless its flags differ)."""
        kept = self._sweeps.get(model.speed)
        return kept is not None and kept[1].dynamic_pressure.size >= stop and _same(kept[0], model)

    def sweep(self, model: ChannelModel, stop: int) -> RootSweep:
        """:func:`~servoelastic.stability.sweep.sweep_roots` of ``model`` (at its speed)
        over the first ``stop`` grid points."""
        from servoelastic.stability.sweep import sweep_roots

        if self.covers(model, stop):
            prefix = prefix_sweep(self._sweeps[model.speed][1], stop)
            if prefix is not None:
                self.reused += 1
                return prefix
        kept = self._sweeps.get(model.speed)
        sweep = sweep_roots(model, self.grid[:stop], half_size=True)
        self.solved += 1
        if kept is None or kept[1].dynamic_pressure.size < stop:
            self._sweeps[model.speed] = (model, sweep)  # the longest kept
        return sweep

    def crossings(self, model: ChannelModel, stop: int) -> tuple[Instability, ...]:
        """The crossings of ``model`` (at its speed) over the first ``stop`` grid points."""
        return self.crossings_and_names(model, stop)[0]

    def crossings_and_names(
        self, model: ChannelModel, stop: int
    ) -> tuple[tuple[Instability, ...], frozenset[str]]:
        """:meth:`crossings`, and the names of the sweep's branches (:func:`branch_names`)."""
        from servoelastic.stability.crossings import find_instabilities

        sweep = self.sweep(model, stop)
        return find_instabilities(model, sweep), branch_names(sweep)


def branch_names(sweep: RootSweep) -> frozenset[str]:
    """The names of a sweep's branches, a pair's two members under one name
    (:func:`~servoelastic.stability.names.mode_name`): the names its crossings carry."""
    from servoelastic.stability.names import mode_name

    return frozenset(mode_name(label) for label in sweep.branch_labels)


def nearest(
    candidates: tuple[Instability, ...],
    previous: Instability,
    names: Collection[str] = frozenset(),
) -> Instability | None:
    """The crossing of ``candidates`` that continues ``previous``: of its kind and direction,
    of its branch if any is, nearest its dynamic pressure (Pa); ``None`` if none is of its
    kind and direction.

    ``names``: the branch names of the sweep the candidates come from
    (:func:`branch_names`). Where one of them is ``previous``'s branch and none of the
    candidates is of it, that branch has no such crossing in the range at this speed: the
    crossing left the range (``None``), and the nearest crossing of another branch is not
    taken for it (it would report that branch's crossing twice, under another seed). A
    crossing of another branch is taken only where no branch bears ``previous``'s name
    (an unnamed seed, or names that changed with the speed)."""
    same = [c for c in candidates if c.kind == previous.kind and c.onset == previous.onset]
    labelled = [c for c in same if c.branch == previous.branch]
    if not labelled and previous.branch and previous.branch in names:
        return None
    return min(
        labelled or same,
        key=lambda c: abs(c.dynamic_pressure - previous.dynamic_pressure),
        default=None,
    )


#: A short sweep reaches this many times the distance from the previous crossing to the
#: expected one past the previous crossing (and at least past the expected one), plus
#: :data:`SHORT_MARGIN` grid points.
SHORT_REACH = 1.25
SHORT_MARGIN = 3


def short_stop(grid: FloatArray, previous: float, expected: float) -> int:
    """Points of the short sweep (:func:`nearest_at_speed`) from ``previous`` to
    ``expected`` (Pa)."""
    reach = max(previous + SHORT_REACH * abs(expected - previous), expected)
    return int(np.searchsorted(grid, reach)) + SHORT_MARGIN


def nearest_at_speed(
    sweeps: SpeedSweeps,
    model: ChannelModel,
    stop: int,
    previous: Instability,
    expected: float,
) -> Instability | None:
    """``nearest(sweeps.crossings(model, stop), previous)``, from a shorter sweep where that
    cannot differ.

    Unless the range is already swept at this speed, the sweep first stops a few points
    past ``expected`` (Pa, where the crossing should be: :func:`short_stop`). Its crossings
    are the longer sweep's with brackets inside it (the tracked roots of a prefix are the
    prefix of the roots, :func:`prefix_sweep`); its answer is the longer one's when
    (:func:`_settled`) no crossing beyond it can be nearer ``previous`` or be of
    ``previous``'s branch where the answer is not, and its branch names and structural
    flags are the longer sweep's. Otherwise the range ``stop`` is swept as before.
    """
    grid = sweeps.grid
    stop = min(stop, grid.size)
    if not sweeps.covers(model, stop):
        short = max(short_stop(grid, previous.dynamic_pressure, expected), 3)
        if short < stop:
            from servoelastic.stability.crossings import find_instabilities

            sweep = sweeps.sweep(model, short)
            match = nearest(find_instabilities(model, sweep), previous, branch_names(sweep))
            if match is not None and _settled(model, sweep, previous, match):
                return match
    crossings, names = sweeps.crossings_and_names(model, stop)
    return nearest(crossings, previous, names)


def _settled(
    model: ChannelModel, sweep: RootSweep, previous: Instability, match: Instability
) -> bool:
    """A longer sweep from the same start gives ``match`` too. A crossing it adds has its
    bracket's end past this sweep; with every moving branch off the neutral band at this
    sweep's last point, its bracket starts there or later, so it lies at or above the
    last point: farther from ``previous`` than ``match`` if ``match`` is nearer than that
    point. The structural flags are only the deflated zeros (the backstop flags none), so
    the longer sweep's are the same, and so are the branch names; then the longer sweep
    prefers ``previous``'s branch only where this one does (``match`` is of it, or no
    branch of the sweep has its name)."""
    from servoelastic.stability.structural import deflate_structural

    q = sweep.dynamic_pressure
    q0 = previous.dynamic_pressure
    if not abs(match.dynamic_pressure - q0) < float(q[-1]) - q0:
        return False
    if np.count_nonzero(sweep.structural) != deflate_structural(model.A0, model.A1).n_structural:
        return False
    moving = ~sweep.structural
    if not np.all(np.abs(sweep.roots[-1, moving].real) > sweep.zero_tolerance[-1]):
        return False
    return match.branch == previous.branch or previous.branch not in branch_names(sweep)


def _same(a: ChannelModel, b: ChannelModel) -> bool:
    # what a sweep and its crossings read of the model
    gain = (None if a.loop is None else a.loop.gain, None if b.loop is None else b.loop.gain)
    return bool(
        a.channel == b.channel
        and gain[0] == gain[1]
        and a.roll_rate == b.roll_rate
        and a.state_labels == b.state_labels
        and np.array_equal(a.A0, b.A0)
        and np.array_equal(a.A1, b.A1)
    )


__all__ = [
    "SHORT_MARGIN",
    "SHORT_REACH",
    "SpeedSweeps",
    "branch_names",
    "nearest",
    "nearest_at_speed",
    "prefix_sweep",
    "short_stop",
]

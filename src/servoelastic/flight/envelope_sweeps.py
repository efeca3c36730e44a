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

from collections.abc import Callable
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

    def crossings(self, model: ChannelModel, stop: int) -> tuple[Instability, ...]:
        """The crossings of ``model`` (at its speed) over the first ``stop`` grid points."""
        from servoelastic.stability.crossings import find_instabilities
        from servoelastic.stability.sweep import sweep_roots

        kept = self._sweeps.get(model.speed)
        if kept is not None and kept[1].dynamic_pressure.size >= stop and _same(kept[0], model):
            prefix = prefix_sweep(kept[1], stop)
            if prefix is not None:
                self.reused += 1
                return find_instabilities(model, prefix)
        sweep = sweep_roots(model, self.grid[:stop])
        self.solved += 1
        if kept is None or kept[1].dynamic_pressure.size < stop:
            self._sweeps[model.speed] = (model, sweep)
        return find_instabilities(model, sweep)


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


__all__ = ["SpeedSweeps", "prefix_sweep"]

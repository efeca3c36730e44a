"""Everything the stability core says about one channel, in one object."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from servoelastic.model.channel import ChannelModel
from servoelastic.stability.convergence import ModeConvergence, mode_convergence
from servoelastic.stability.crossings import Instability, find_instabilities
from servoelastic.stability.gain_study import GainStudy, ProgressCallback, gain_study
from servoelastic.stability.restrained import restrained_divergence
from servoelastic.stability.sweep import RootSweep, sweep_roots
from servoelastic.vehicle import FloatArray


@dataclass(frozen=True)
class ChannelStability:
    """Sweep, crossings, restrained divergence, gain study and mode convergence of a channel.

    Attributes
    ----------
    channel : str
    sweep : RootSweep
        Tracked roots at the nominal gain.
    instabilities : tuple of Instability
        Every crossing in the range, by dynamic pressure.
    restrained_divergence_dynamic_pressure : float or None
        Pa (docs/theory.md, "The two divergences").
    gain_study : GainStudy or None
    mode_convergence : ModeConvergence or None
    """

    channel: str
    sweep: RootSweep
    instabilities: tuple[Instability, ...]
    restrained_divergence_dynamic_pressure: float | None
    gain_study: GainStudy | None = None
    mode_convergence: ModeConvergence | None = None

    @property
    def flutter_onset(self) -> Instability | None:
        """The lowest flutter onset, or None."""
        onsets = [i for i in self.instabilities if i.kind == "flutter" and i.onset]
        return min(onsets, key=lambda i: i.dynamic_pressure, default=None)

    @property
    def divergence_onset(self) -> Instability | None:
        """The lowest free-flight divergence onset, or None."""
        onsets = [i for i in self.instabilities if i.kind == "divergence" and i.onset]
        return min(onsets, key=lambda i: i.dynamic_pressure, default=None)

    def to_dict(self) -> dict[str, object]:
        """JSON-ready dict: ``instabilities``, ``unstable_at_start`` (the branches already
        unstable at the first grid point, :attr:`RootSweep.unstable_at_start`; ``[]`` when
        none), ``restrained_divergence_dynamic_pressure``,
        ``gain_study`` (``[]`` when not studied), ``mode_convergence`` (``[]`` when not
        studied), plus ``channel``, ``gain`` and the lowest onsets for summaries
        (``flutter_dynamic_pressure``, ``flutter_frequency_hz``,
        ``divergence_dynamic_pressure``; null when none in range)."""
        flutter = self.flutter_onset
        divergence = self.divergence_onset
        return {
            "channel": self.channel,
            "gain": self.sweep.gain,
            "instabilities": [i.to_dict() for i in self.instabilities],
            "unstable_at_start": list(self.sweep.unstable_at_start),
            "restrained_divergence_dynamic_pressure": self.restrained_divergence_dynamic_pressure,
            "flutter_dynamic_pressure": None if flutter is None else flutter.dynamic_pressure,
            "flutter_frequency_hz": None if flutter is None else flutter.frequency_hz,
            "divergence_dynamic_pressure": None
            if divergence is None
            else divergence.dynamic_pressure,
            "gain_study": [] if self.gain_study is None else self.gain_study.to_dict(),
            "mode_convergence": []
            if self.mode_convergence is None
            else self.mode_convergence.to_dict(),
        }


def analyse_channel(
    model: ChannelModel,
    dynamic_pressure: FloatArray,
    gains: Sequence[float] | FloatArray | None = None,
    build_for_modes: Callable[[int], ChannelModel] | None = None,
    mode_counts: Sequence[int] = (),
    keep_roots: bool = False,
    progress: ProgressCallback | None = None,
    sweep: RootSweep | None = None,
) -> ChannelStability:
    """Sweep, find every crossing, restrained divergence, optional gain study and convergence.

    Parameters
    ----------
    model : ChannelModel
        The channel at its nominal gain.
    dynamic_pressure : array_like, shape (nq,)
        Ascending grid, Pa.
    gains : sequence of float, optional
        Gain study values (needs ``model.loop``).
    build_for_modes : callable(int) -> ChannelModel, optional
        Builder for the mode-convergence study, with ``mode_counts`` counts.
    keep_roots : bool
        Keep the gain study's root cube.
    progress : callable(done, total), optional
        Progress over the gain study and the convergence study together.
    sweep : RootSweep, optional
        ``sweep_roots(model, dynamic_pressure)`` already made (the run's, from the
        eigenpairs its margin study names its rows with); swept here when not given.
    """
    q = np.asarray(dynamic_pressure, dtype=float)
    if sweep is None:
        sweep = sweep_roots(model, q)
    instabilities = find_instabilities(model, sweep)
    n_gains = 0 if gains is None else len(gains)
    counts = tuple(mode_counts) if build_for_modes is not None else ()
    total = n_gains + len(counts)

    def gains_done(done: int, _: int) -> None:
        if progress is not None:
            progress(done, total)

    def counts_done(done: int, _: int) -> None:
        if progress is not None:
            progress(n_gains + done, total)

    study = None
    if gains is not None and n_gains:
        study = gain_study(
            model,
            gains,
            q,
            keep_roots=keep_roots,
            progress=gains_done,
            branch_order=sweep.branch_labels,
        )
    convergence = None
    if build_for_modes is not None and counts:
        convergence = mode_convergence(build_for_modes, counts, q, progress=counts_done)
    return ChannelStability(
        channel=model.channel,
        sweep=sweep,
        instabilities=instabilities,
        restrained_divergence_dynamic_pressure=restrained_divergence(model),
        gain_study=study,
        mode_convergence=convergence,
    )


__all__ = ["ChannelStability", "analyse_channel"]

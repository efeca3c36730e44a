"""What ``servoelastic run`` returns: per-channel results and the whole run, as frozen data.

Split from :mod:`servoelastic.pipeline` (which re-exports every name here), so that the
orchestration, the per-channel runner (:mod:`servoelastic.run_channel`) and the results
are one idea each.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

from servoelastic.vehicle import FloatArray, Vehicle

if TYPE_CHECKING:
    from servoelastic.aero.result import AeroResult
    from servoelastic.envelope import Envelope
    from servoelastic.margins.study import MarginStudy
    from servoelastic.model.channel import ChannelModel
    from servoelastic.spin import SpinVerdict
    from servoelastic.stability.analysis import ChannelStability
    from servoelastic.stability.crossings import Instability
    from servoelastic.stability.sweep import RootSweep
    from servoelastic.structure.modes import ModalResult
    from servoelastic.trajectory_result import TrajectoryResult

#: ``progress(task, done, total)``: ``task`` names the work (e.g. ``"pitch: gain study"``),
#: ``done`` of ``total`` steps are finished. The CLI draws a progress bar from it.
Progress = Callable[[str, int, int], None]


@dataclass(frozen=True)
class ChannelRun:
    """One channel's results.

    Attributes
    ----------
    channel : str
        ``"pitch"``, ``"yaw"`` or ``"roll"``.
    model : ChannelModel
        The linear model at the nominal gain (closed loop when the channel has a loop).
    stability : ChannelStability
        Sweep, instabilities, restrained divergence, gain study, mode convergence.
    margins : MarginStudy or None
        Loop margins versus dynamic pressure; ``None`` without a loop.
    mirrored_from : str or None
        ``"pitch"`` when the channel's results are reused from the pitch plane (same
        matrices by symmetry), ``None`` when computed for this channel.
    loop_margins : mapping of str to MarginStudy or None
        ``pitch_yaw`` only: the margins of each loop (``"pitch"``, ``"yaw"``) broken with
        the other closed (``margins`` is the one ``model.loop`` breaks).
    """

    channel: str
    model: ChannelModel
    stability: ChannelStability
    margins: MarginStudy | None
    mirrored_from: str | None = None
    loop_margins: Mapping[str, MarginStudy] | None = None

    @property
    def has_loop(self) -> bool:
        """Whether the channel has a closed control loop."""
        return self.model.loop is not None

    @property
    def gain(self) -> float | None:
        """Nominal loop gain, or ``None`` without a loop."""
        return None if self.model.loop is None else float(self.model.loop.gain)

    @property
    def sweep(self) -> RootSweep:
        """The tracked roots over the dynamic-pressure grid at the nominal gain."""
        return self.stability.sweep

    @property
    def instabilities(self) -> tuple[Instability, ...]:
        """Every crossing of the imaginary axis in the sweep, by dynamic pressure."""
        return self.stability.instabilities

    @property
    def lowest_flutter(self) -> Instability | None:
        """The lowest flutter onset of the sweep, or ``None`` (none in the range)."""
        return self.stability.flutter_onset

    @property
    def lowest_divergence(self) -> Instability | None:
        """The lowest free-flight divergence onset of the sweep, or ``None``."""
        return self.stability.divergence_onset


@dataclass(frozen=True)
class RunResult:
    """Everything ``servoelastic run`` computes for one case.

    Attributes
    ----------
    vehicle : Vehicle
        The validated input.
    modes : ModalResult
        Free-free modes with the case's mode counts.
    aero : AeroResult
        Aerodynamics per unit dynamic pressure about the CG.
    dynamic_pressure : ndarray
        The sweep grid, Pa.
    channels : mapping of str to ChannelRun
        Per channel, in the order pitch, yaw, roll (those the vehicle has).
    gain_study_channel : str or None
        The channel whose gain was swept; ``None`` when no gain study ran.
    notes : tuple of str
        Plain-language remarks for the report (skipped studies and why, and every entry
        of ``warnings`` prefixed ``"aerodynamic validity: "``).
    warnings : tuple of str
        The aerodynamic-validity warnings raised while computing ``aero`` (a method used
        outside its range, :class:`~servoelastic.aero.ranges.AeroRangeWarning`), each once,
        then the spin warnings (:meth:`servoelastic.spin.SpinVerdict.warnings`).
    envelope : Envelope or None
        The matched-point envelope when the case has ``[analysis.envelope]``.
    trajectory : TrajectoryResult or None
        The analysis along the case's ``[trajectory]`` (``servoelastic.trajectory``).
    spin : SpinVerdict or None
        Gyroscopic stability, roll resonance, whirl onsets (non-zero ``flight.roll_rate``).
    """

    vehicle: Vehicle
    modes: ModalResult
    aero: AeroResult
    dynamic_pressure: FloatArray
    channels: Mapping[str, ChannelRun]
    gain_study_channel: str | None
    notes: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()
    envelope: Envelope | None = None
    trajectory: TrajectoryResult | None = None
    spin: SpinVerdict | None = None


__all__ = ["ChannelRun", "Progress", "RunResult"]

"""What ``servoelastic run`` returns for the whole case, as frozen data.

Split from :mod:`servoelastic.job.pipeline` (which re-exports every name here); the
per-channel results are :class:`servoelastic.analysis.channel_result.ChannelRun`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

from servoelastic.analysis.channel_result import ChannelRun
from servoelastic.vehicle import FloatArray, Vehicle

if TYPE_CHECKING:
    from servoelastic.aero.result import AeroResult
    from servoelastic.analysis.fins import FinSetAnalysis
    from servoelastic.analysis.response import ResponseAnalysis, TurbulenceAnalysis
    from servoelastic.flight.envelope import Envelope
    from servoelastic.flight.spin import SpinVerdict
    from servoelastic.flight.trajectory_result import TrajectoryResult
    from servoelastic.response.wind import WindLoads
    from servoelastic.structure.modes import ModalResult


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
        then the spin warnings (:meth:`servoelastic.flight.spin.SpinVerdict.warnings`).
    envelope : Envelope or None
        The matched-point envelope when the case has ``[analysis.envelope]``.
    trajectory : TrajectoryResult or None
        The analysis along the case's ``[trajectory]`` (``servoelastic.flight.trajectory``).
    spin : SpinVerdict or None
        Gyroscopic stability, roll resonance, whirl onsets (non-zero ``flight.roll_rate``).
    fins : tuple of FinSetAnalysis
        Each flexible fin set (a fin set with a plate) on its own at the ``[flight]`` Mach
        number and speed: modes, isolated flutter and divergence, TN 4197 (docs/fins.md);
        empty when every fin is rigid.
    response : ResponseAnalysis or None
        The time responses to the case's ``[[response.gust]]`` and ``[[response.command]]``
        with their loads (docs/loads.md); None without any.
    turbulence : TurbulenceAnalysis or None
        PSDs and rms values in the case's ``[response.turbulence]``; None without it.
    wind : WindLoads or None
        The quasi-steady wind (q-alpha) loads of ``[response.wind]`` along the trajectory
        (docs/loads.md, "Wind along the trajectory"); None without it.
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
    fins: tuple[FinSetAnalysis, ...] = ()
    response: ResponseAnalysis | None = None
    turbulence: TurbulenceAnalysis | None = None
    wind: WindLoads | None = None


__all__ = ["RunResult"]

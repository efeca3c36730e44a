"""Does the vehicle pass? The run's results judged against ``[requirements]``.

A channel passes when

- its lowest free-flight flutter onset and its lowest free-flight divergence onset (the
  eigenvalue sweep at the nominal gain, :class:`~servoelastic.stability.crossings.Instability`)
  lie above ``factor * limit`` dynamic pressure (``factor`` is
  ``requirements.stability_factor_on_limit_dynamic_pressure``, default ``1.3225 = 1.15^2``:
  15 % on speed), and the sweep reaches that dynamic pressure (an onset beyond the sweep
  is not known to be absent);
- no root is already unstable at the first dynamic pressure of the sweep;
- every clearance row of its loop margins passes (operating and limit rigid/aeroelastic
  rows, stability at ``factor * limit``; :mod:`servoelastic.margins.clearance`);
- with a matched-point envelope (``[analysis.envelope]``, docs/envelope.md), no flutter or
  divergence onset at any of its Mach numbers lies at or below ``factor * limit`` either;
- with a ``[trajectory]`` (docs/trajectory.md), no closed-loop root is unstable at the
  flight's own dynamic pressure at any analysed time, and the margin
  ``qbar_crit(t) / qbar(t)`` is above ``factor`` at every analysed time (the same factor:
  at or below it fails, as for the fixed condition's onsets);
- every flexible fin set passes on its own (:mod:`servoelastic.job.verdict_fins`: its
  isolated flutter and divergence above ``factor * limit`` at the fixed condition and over
  the envelope, its margin above ``factor`` along the trajectory); a fin set not analysed
  (Mach below 1.2) is not judged and gets a note;
- with a response (``[[response.gust]]``, ``[[response.command]]``) and ``[structure]
  bending_capacity``, every station's margin of safety ``C / (FS |M|peak) - 1`` is not
  negative, and in ``[response.turbulence]`` the rate of exceeding its
  ``bending_moment_level`` is at most ``[requirements] turbulence_exceedance_rate`` when one
  is given (:mod:`servoelastic.job.verdict_loads`); with ``[response.wind]`` the same
  margin at every station for the q-alpha loads' peak along the trajectory and, with its
  ``gust = true``, the wind-plus-gust peak at max ``q alpha``
  (:mod:`servoelastic.job.verdict_wind`).

The restrained elastic divergence (elastic modes alone at fixed incidence, see
``docs/theory.md``, "the two divergences") is reported as a ratio too but not judged: the
free vehicle's divergence is the free-flight one. Aerodynamic-validity warnings are carried
along (a result outside a method's range needs an engineer's look) but do not decide the
verdict. Without ``[requirements]`` there is nothing to judge against: ``passed`` is
``None``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from servoelastic.flight.envelope import Envelope, MatchedCrossing
from servoelastic.flight.trajectory_result import TrajectoryResult
from servoelastic.job.pipeline import ChannelRun, RunResult
from servoelastic.job.verdict_fins import FinSetVerdict, fin_set_verdict, stopped_words
from servoelastic.job.verdict_loads import LoadsVerdict, loads_verdict
from servoelastic.job.verdict_trajectory import (
    TrajectoryChannelVerdict,
    trajectory_channel_verdict,
    trajectory_reasons,
)
from servoelastic.margins.clearance import ClearanceRow
from servoelastic.vehicle import Requirements


@dataclass(frozen=True)
class ChannelVerdict:
    """One channel judged against the requirements.

    Attributes
    ----------
    channel : str
    mirrored_from : str or None
        ``"pitch"`` for a yaw channel reused from pitch by symmetry.
    passed : bool or None
        ``None`` without requirements.
    flutter_dynamic_pressure, divergence_dynamic_pressure : float or None
        Lowest free-flight onsets, Pa (``None``: none in the sweep).
    flutter_frequency_hz : float or None
        Frequency of the lowest flutter onset, Hz.
    flutter_branch, divergence_branch : str or None
        The branches of those onsets.
    restrained_divergence_dynamic_pressure : float or None
        Pa, reported, not judged.
    limit_dynamic_pressure : float or None
        Pa, from ``[requirements]``.
    required_ratio : float or None
        The stability factor on the limit dynamic pressure (1.3225 by default).
    sweep_stop : float
        The last dynamic pressure of the sweep, Pa.
    failing_rows : tuple of ClearanceRow
        The clearance rows of the loop margins that fail.
    envelope_flutter, envelope_divergence : MatchedCrossing or None
        The lowest matched-point onsets over the envelope (``None``: no envelope, or
        none found), with their Mach number in ``envelope_flutter_mach`` etc.
    reasons : tuple of str
        Why the channel fails, one plain sentence each (empty when it passes).
    trajectory : TrajectoryChannelVerdict or None
        The channel along the case's trajectory (``None``: no trajectory).
    """

    channel: str
    mirrored_from: str | None
    passed: bool | None
    flutter_dynamic_pressure: float | None
    flutter_frequency_hz: float | None
    flutter_branch: str | None
    divergence_dynamic_pressure: float | None
    divergence_branch: str | None
    restrained_divergence_dynamic_pressure: float | None
    limit_dynamic_pressure: float | None
    required_ratio: float | None
    sweep_stop: float
    failing_rows: tuple[ClearanceRow, ...] = ()
    reasons: tuple[str, ...] = ()
    envelope_flutter: MatchedCrossing | None = None
    envelope_flutter_mach: float | None = None
    envelope_divergence: MatchedCrossing | None = None
    envelope_divergence_mach: float | None = None
    trajectory: TrajectoryChannelVerdict | None = None

    def ratio(self, dynamic_pressure: float | None) -> float | None:
        """``dynamic_pressure / limit`` (``None`` when either is unknown)."""
        if dynamic_pressure is None or self.limit_dynamic_pressure is None:
            return None
        return dynamic_pressure / self.limit_dynamic_pressure

    @property
    def flutter_ratio(self) -> float | None:
        """Lowest flutter onset over the limit dynamic pressure."""
        return self.ratio(self.flutter_dynamic_pressure)

    @property
    def divergence_ratio(self) -> float | None:
        """Lowest free-flight divergence onset over the limit dynamic pressure."""
        return self.ratio(self.divergence_dynamic_pressure)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready entry of ``results.json["verdict"]["channels"]`` (Pa, Hz)."""
        return {
            "channel": self.channel,
            "mirrored_from": self.mirrored_from,
            "pass": self.passed,
            "flutter_dynamic_pressure": self.flutter_dynamic_pressure,
            "flutter_frequency_hz": self.flutter_frequency_hz,
            "flutter_branch": self.flutter_branch,
            "flutter_ratio_to_limit": self.flutter_ratio,
            "divergence_dynamic_pressure": self.divergence_dynamic_pressure,
            "divergence_branch": self.divergence_branch,
            "divergence_ratio_to_limit": self.divergence_ratio,
            "restrained_divergence_dynamic_pressure": self.restrained_divergence_dynamic_pressure,
            "restrained_divergence_ratio_to_limit": self.ratio(
                self.restrained_divergence_dynamic_pressure
            ),
            "limit_dynamic_pressure": self.limit_dynamic_pressure,
            "required_ratio_to_limit": self.required_ratio,
            "sweep_stop": self.sweep_stop,
            "failing_margin_rows": [row.to_dict() for row in self.failing_rows],
            "reasons": list(self.reasons),
            "envelope_flutter": _matched(self.envelope_flutter, self.envelope_flutter_mach),
            "envelope_divergence": _matched(
                self.envelope_divergence, self.envelope_divergence_mach
            ),
            "trajectory": None if self.trajectory is None else self.trajectory.to_dict(),
        }


def _matched(crossing: MatchedCrossing | None, mach: float | None) -> dict[str, Any] | None:
    return None if crossing is None else {**crossing.to_dict(), "mach": mach}


@dataclass(frozen=True)
class Verdict:
    """The whole vehicle: every channel passes (``None`` without requirements).

    Attributes
    ----------
    passed : bool or None
    channels : tuple of ChannelVerdict
        In the run's channel order.
    warnings : tuple of str
        Aerodynamic-validity warnings of the run (they do not decide ``passed``), and the
        notes on each fin set where nothing is analysed.
    fins : tuple of FinSetVerdict
        Each flexible fin set (:mod:`servoelastic.job.verdict_fins`): one that fails fails
        the vehicle; one not analysed (Mach below 1.2) is not judged, with a note.
    loads : LoadsVerdict or None
        The response's and the wind's loads against the capacity
        (:mod:`servoelastic.job.verdict_loads`); ``None`` without requirements or without a
        response or wind loads.
    """

    passed: bool | None
    channels: tuple[ChannelVerdict, ...]
    warnings: tuple[str, ...] = ()
    fins: tuple[FinSetVerdict, ...] = ()
    loads: LoadsVerdict | None = None

    def __getitem__(self, channel: str) -> ChannelVerdict:
        for item in self.channels:
            if item.channel == channel:
                return item
        raise KeyError(channel)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready ``results.json["verdict"]``."""
        return {
            "pass": self.passed,
            "channels": {item.channel: item.to_dict() for item in self.channels},
            "warnings": list(self.warnings),
            "fins": [item.to_dict() for item in self.fins],
            "loads": None if self.loads is None else self.loads.to_dict(),
        }


def verdict(result: RunResult) -> Verdict:
    """Judge a run against its vehicle's ``[requirements]`` (see the module docstring)."""
    requirements = result.vehicle.requirements
    channels = tuple(
        channel_verdict(run, requirements, result.envelope, result.trajectory)
        for run in result.channels.values()
    )
    histories = {} if result.trajectory is None else {h.name: h for h in result.trajectory.fins}
    fins = tuple(
        fin_set_verdict(a, requirements, histories.get(a.fin_set.name), result.envelope)
        for a in result.fins
    )
    loads = None
    if requirements is None:
        passed = None
    else:
        loads = loads_verdict(result.response, result.turbulence, requirements, result.wind)
        passed = (
            all(item.passed for item in channels)
            and not any(item.passed is False for item in fins)
            and (loads is None or loads.passed is not False)
        )
    # the envelope's own remarks (a Mach outside a method's range, an unconverged fixed
    # point) need the same engineer's look as the nominal condition's
    envelope_notes = tuple(
        f"envelope at Mach {point.mach:g}: {note}"
        for point in (() if result.envelope is None else result.envelope.points)
        for note in point.warnings
    )
    # roll resonance and gyroscopic stability in time (servoelastic.flight.trajectory_spin)
    spin = None if result.trajectory is None else result.trajectory.spin()
    spin_notes = () if spin is None else tuple(f"trajectory: {w}" for w in spin.warnings())
    # the aerodynamics at each analysed point of the flight (a transonic point, Mach > 5)
    flight_notes = (
        ()
        if result.trajectory is None
        else tuple(f"trajectory {w}" for w in result.trajectory.aero_warnings())
    )
    fin_notes = tuple(note for item in fins for note in item.notes)
    notes = result.warnings + envelope_notes + flight_notes + spin_notes + fin_notes
    return Verdict(passed, channels, notes, fins, loads)


def channel_verdict(
    run: ChannelRun,
    requirements: Requirements | None,
    envelope: Envelope | None = None,
    trajectory: TrajectoryResult | None = None,
) -> ChannelVerdict:
    """One channel's verdict (``passed`` is ``None`` when ``requirements`` is ``None``)."""
    stability = run.stability
    sweep = stability.sweep
    flutter, divergence = stability.flutter_onset, stability.divergence_onset
    stop = float(sweep.dynamic_pressure[-1])
    restrained = stability.restrained_divergence_dynamic_pressure
    if restrained is not None and not np.isfinite(restrained):
        restrained = None
    failing = tuple(row for row in run.margins.clearance if not row.passed) if run.margins else ()
    lowest = _envelope_lowest(envelope, run.channel)
    along = None if trajectory is None else trajectory_channel_verdict(trajectory, run.channel)
    limit = factor = None
    reasons: list[str] = []
    passed: bool | None = None
    if requirements is not None:
        limit = requirements.limit_dynamic_pressure
        factor = requirements.stability_factor_on_limit_dynamic_pressure
        required = factor * limit
        for onset in (flutter, divergence):
            if onset is not None and onset.dynamic_pressure <= required:
                reasons.append(
                    f"{onset.kind} onset of {onset.branch} at "
                    f"{onset.dynamic_pressure / 1e3:.4g} kPa = "
                    f"{onset.dynamic_pressure / limit:.3g} x limit, at or below the "
                    f"required {factor:.4g} x limit ({required / 1e3:.4g} kPa)"
                )
        if stop < required:
            reasons.append(
                f"the sweep stops at {stop / 1e3:.4g} kPa, below the required "
                f"{factor:.4g} x limit ({required / 1e3:.4g} kPa): stability there is unknown"
            )
        for kind in ("flutter", "divergence"):
            matched = lowest.get(kind)
            if matched is not None and matched[1].dynamic_pressure <= required:
                mach, crossing = matched
                where = (
                    "below sea level"
                    if crossing.point.below_sea_level or crossing.point.altitude is None
                    else f"at {crossing.point.altitude / 1e3:.3g} km"
                )
                near, unconverged = stopped_words(crossing)
                reasons.append(
                    f"envelope: {kind} onset of {crossing.branch} at Mach {mach:.3g}, "
                    f"{near}{crossing.dynamic_pressure / 1e3:.4g} kPa ({where}) = "
                    f"{crossing.dynamic_pressure / limit:.3g} x limit, at or below the "
                    f"required {factor:.4g} x limit ({required / 1e3:.4g} kPa){unconverged}"
                )
        start = sweep.unstable_at_start
        if start:
            reasons.append(
                f"unstable at the first dynamic pressure of the sweep "
                f"({float(sweep.dynamic_pressure[0]) / 1e3:.4g} kPa): {', '.join(start)}"
            )
        for row in failing:
            reasons.append(
                f"margin row {row.condition} {row.requirement} at "
                f"{row.dynamic_pressure / 1e3:.4g} kPa fails"
            )
        if along is not None and trajectory is not None:
            reasons += trajectory_reasons(along, factor, stop, trajectory)
        passed = not reasons
    return ChannelVerdict(
        channel=run.channel,
        mirrored_from=run.mirrored_from,
        passed=passed,
        flutter_dynamic_pressure=None if flutter is None else flutter.dynamic_pressure,
        flutter_frequency_hz=None if flutter is None else flutter.frequency_hz,
        flutter_branch=None if flutter is None else flutter.branch,
        divergence_dynamic_pressure=None if divergence is None else divergence.dynamic_pressure,
        divergence_branch=None if divergence is None else divergence.branch,
        restrained_divergence_dynamic_pressure=restrained,
        limit_dynamic_pressure=limit,
        required_ratio=factor,
        sweep_stop=stop,
        failing_rows=failing,
        reasons=tuple(reasons),
        envelope_flutter=lowest["flutter"][1] if "flutter" in lowest else None,
        envelope_flutter_mach=lowest["flutter"][0] if "flutter" in lowest else None,
        envelope_divergence=lowest["divergence"][1] if "divergence" in lowest else None,
        envelope_divergence_mach=lowest["divergence"][0] if "divergence" in lowest else None,
        trajectory=along,
    )


def _envelope_lowest(
    envelope: Envelope | None, channel: str
) -> dict[str, tuple[float, MatchedCrossing]]:
    # the lowest onset of each kind over every Mach of the envelope, with its Mach
    lowest: dict[str, tuple[float, MatchedCrossing]] = {}
    for point in () if envelope is None else envelope.points:
        for crossing in point.channels.get(channel, ()):
            best = lowest.get(crossing.kind)
            if crossing.onset and (
                best is None or crossing.dynamic_pressure < best[1].dynamic_pressure
            ):
                lowest[crossing.kind] = (point.mach, crossing)
    return lowest


__all__ = [
    "ChannelVerdict",
    "FinSetVerdict",
    "LoadsVerdict",
    "TrajectoryChannelVerdict",
    "Verdict",
    "channel_verdict",
    "trajectory_channel_verdict",
    "verdict",
]

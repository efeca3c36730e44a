"""The verdict on each flexible fin set: its isolated flutter and divergence against the
required dynamic pressure, at the fixed condition, along the trajectory and over the envelope.

A fin set fails when

- its isolated flutter or divergence onset at the ``[flight]`` Mach number and speed
  (:func:`servoelastic.analysis.fins.analyse_fin_sets`) lies at or below ``factor x limit``
  (``factor`` is ``requirements.stability_factor_on_limit_dynamic_pressure``, default
  1.3225 = 1.15^2, ``limit`` is ``requirements.limit_dynamic_pressure``), the same rule as
  the channels' onsets (:mod:`servoelastic.job.verdict`);
- along a ``[trajectory]``, its margin ``qbar_crit(t) / qbar(t)`` (``qbar_crit`` the lower
  of its flutter and divergence onsets at that time's Mach number and speed) is at or below
  ``factor`` at some analysed time;
- over a matched-point envelope, a fin flutter or divergence onset at some Mach number
  lies at or below ``factor x limit``.

Where nothing is analysed (Mach below 1.2: no subsonic or transonic fin aerodynamics yet,
docs/fins.md) there is a note, never a pass: a fin set not analysed at the ``[flight]``
condition has ``passed`` None ("not judged") unless something else fails it, and each
trajectory time or envelope Mach left out is named in ``notes``. Plain data, no I/O.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from servoelastic.analysis.fins import FinSetAnalysis
    from servoelastic.flight.envelope import Envelope
    from servoelastic.flight.matched import MatchedCrossing
    from servoelastic.flight.trajectory_fins import FinSetHistory
    from servoelastic.vehicle import Requirements


@dataclass(frozen=True)
class FinSetVerdict:
    """One flexible fin set judged against the requirements.

    Attributes
    ----------
    name : str
        The fin set.
    passed : bool or None
        False when a reason fails it; None without requirements or when the fin set is not
        analysed at the ``[flight]`` Mach number (a note says why); True otherwise.
    analysed : bool
        Whether the ``[flight]`` Mach number has a fin method (``M >= 1.2``).
    mach : float
        The ``[flight]`` Mach number.
    flutter_dynamic_pressure, divergence_dynamic_pressure : float or None
        The isolated onsets at the ``[flight]`` condition, Pa (None: none in the sweep, or
        not analysed).
    flutter_frequency_hz : float or None
        Hz.
    flutter_branch, divergence_branch : str or None
        The fin mode that goes unstable (``tail-bending-1``).
    limit_dynamic_pressure, required_ratio : float or None
        ``requirements.limit_dynamic_pressure`` (Pa) and the stability factor.
    trajectory_min_margin : float or None
        Smallest ``qbar_crit(t) / qbar(t)`` along the trajectory (None: no trajectory, or no
        onset in range at any analysed time).
    trajectory_time_of_min_margin : float or None
        Its time, s.
    trajectory_critical : str or None
        ``"tail-bending-1 flutter"`` or ``"<branch> divergence"`` there.
    envelope_flutter, envelope_divergence : (float, MatchedCrossing) or None
        The lowest matched-point onsets over the envelope with their Mach numbers.
    reasons : tuple of str
        Why the fin set fails, one sentence each, each naming the fin set.
    notes : tuple of str
        What was not analysed (Mach below 1.2), each naming the fin set.
    """

    name: str
    passed: bool | None
    analysed: bool
    mach: float
    flutter_dynamic_pressure: float | None
    flutter_frequency_hz: float | None
    flutter_branch: str | None
    divergence_dynamic_pressure: float | None
    divergence_branch: str | None
    limit_dynamic_pressure: float | None
    required_ratio: float | None
    trajectory_min_margin: float | None = None
    trajectory_time_of_min_margin: float | None = None
    trajectory_critical: str | None = None
    envelope_flutter: tuple[float, MatchedCrossing] | None = None
    envelope_divergence: tuple[float, MatchedCrossing] | None = None
    reasons: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()

    def ratio(self, dynamic_pressure: float | None) -> float | None:
        """``dynamic_pressure / limit`` (None when either is unknown)."""
        if dynamic_pressure is None or self.limit_dynamic_pressure is None:
            return None
        return dynamic_pressure / self.limit_dynamic_pressure

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready entry of ``results.json["verdict"]["fins"]`` (Pa, Hz, s)."""
        return {
            "name": self.name,
            "pass": self.passed,
            "analysed": self.analysed,
            "mach": self.mach,
            "flutter_dynamic_pressure": self.flutter_dynamic_pressure,
            "flutter_frequency_hz": self.flutter_frequency_hz,
            "flutter_branch": self.flutter_branch,
            "flutter_ratio_to_limit": self.ratio(self.flutter_dynamic_pressure),
            "divergence_dynamic_pressure": self.divergence_dynamic_pressure,
            "divergence_branch": self.divergence_branch,
            "divergence_ratio_to_limit": self.ratio(self.divergence_dynamic_pressure),
            "limit_dynamic_pressure": self.limit_dynamic_pressure,
            "required_ratio_to_limit": self.required_ratio,
            "trajectory_min_margin": self.trajectory_min_margin,
            "trajectory_time_of_min_margin": self.trajectory_time_of_min_margin,
            "trajectory_critical": self.trajectory_critical,
            "envelope_flutter": _matched(self.envelope_flutter),
            "envelope_divergence": _matched(self.envelope_divergence),
            "reasons": list(self.reasons),
            "notes": list(self.notes),
        }


def _matched(found: tuple[float, MatchedCrossing] | None) -> dict[str, Any] | None:
    return None if found is None else {**found[1].to_dict(), "mach": found[0]}


def stopped_words(crossing: MatchedCrossing) -> tuple[str, str]:
    """What a verdict's reason says of an envelope crossing whose fixed point did not
    converge (judged where it stopped, docs/envelope.md): ``"near "`` before its ``qbar``
    and ``"; its fixed point did not converge"`` after the reason; empty for a converged
    one."""
    if crossing.converged:
        return "", ""
    return "near ", "; its fixed point did not converge"


def _kpa(value: float) -> str:
    return f"{value / 1e3:.4g} kPa"


def fin_set_verdict(
    analysis: FinSetAnalysis,
    requirements: Requirements | None,
    history: FinSetHistory | None = None,
    envelope: Envelope | None = None,
) -> FinSetVerdict:
    """One fin set's verdict (module notes); ``history`` its trajectory (None: none),
    ``envelope`` the run's matched-point envelope (None: none)."""
    name = analysis.fin_set.name
    flutter = analysis.flutter
    label = f"fin set {name!r}"
    notes: list[str] = []
    if not flutter.analysed:
        notes.append(
            f"{label}: not analysed at the flight condition (Mach {flutter.mach:.4g}; fin "
            "flutter needs Mach >= 1.2 until the subsonic method lands): not judged there"
        )
    smallest = None if history is None else history.smallest_margin()
    if history is not None:
        notes += history.not_analysed_notes(label)
    lowest = {} if envelope is None else _envelope_lowest(envelope, name)
    for point in () if envelope is None else envelope.points:
        if point.fins.get(name, ()) is None:
            notes.append(f"{label}: not analysed in the envelope at Mach {point.mach:.4g}")
    reasons: list[str] = []
    limit = factor = None
    passed: bool | None = None
    if requirements is not None:
        limit = requirements.limit_dynamic_pressure
        factor = requirements.stability_factor_on_limit_dynamic_pressure
        reasons = _reasons(label, analysis, factor, limit, smallest, lowest)
        passed = False if reasons else (True if flutter.analysed else None)
    onset, diverge = flutter.flutter, flutter.divergence
    return FinSetVerdict(
        name=name,
        passed=passed,
        analysed=flutter.analysed,
        mach=flutter.mach,
        flutter_dynamic_pressure=None if onset is None else onset.dynamic_pressure,
        flutter_frequency_hz=None if onset is None else onset.frequency_hz,
        flutter_branch=None if onset is None else onset.branch,
        divergence_dynamic_pressure=None if diverge is None else diverge.dynamic_pressure,
        divergence_branch=None if diverge is None else diverge.branch,
        limit_dynamic_pressure=limit,
        required_ratio=factor,
        trajectory_min_margin=None if smallest is None else smallest[0],
        trajectory_time_of_min_margin=None if smallest is None else smallest[1],
        trajectory_critical=None if smallest is None else smallest[2],
        envelope_flutter=lowest.get("flutter"),
        envelope_divergence=lowest.get("divergence"),
        reasons=tuple(reasons),
        notes=tuple(notes),
    )


def _reasons(
    label: str,
    analysis: FinSetAnalysis,
    factor: float,
    limit: float,
    smallest: tuple[float, float, str] | None,
    lowest: dict[str, tuple[float, MatchedCrossing]],
) -> list[str]:
    required = factor * limit
    against = f"{factor:.5g} x the limit {_kpa(limit)} = {_kpa(required)}"
    reasons = []
    for onset in (analysis.flutter.flutter, analysis.flutter.divergence):
        if onset is not None and onset.dynamic_pressure <= required:
            what = (
                f"{onset.branch}, {onset.frequency_hz:.3g} Hz"
                if onset.kind == "flutter"
                else onset.branch
            )
            reasons.append(
                f"{label}: isolated {onset.kind} at {_kpa(onset.dynamic_pressure)} ({what}) "
                f"at or below {against}"
            )
    if smallest is not None and smallest[0] <= factor:
        reasons.append(
            f"{label}: along the trajectory, margin qbar_crit/qbar = {smallest[0]:.3g} at "
            f"t = {smallest[1]:.4g} s ({smallest[2]}), at or below the required {factor:.5g}"
        )
    for kind in ("flutter", "divergence"):
        found = lowest.get(kind)
        if found is not None and found[1].dynamic_pressure <= required:
            mach, crossing = found
            near, unconverged = stopped_words(crossing)
            reasons.append(
                f"{label}: envelope {kind} of {crossing.branch} at Mach {mach:.3g}, "
                f"{near}{_kpa(crossing.dynamic_pressure)}, at or below {against}{unconverged}"
            )
    return reasons


def _envelope_lowest(envelope: Envelope, name: str) -> dict[str, tuple[float, MatchedCrossing]]:
    lowest: dict[str, tuple[float, MatchedCrossing]] = {}
    for point in envelope.points:
        for crossing in point.fins.get(name) or ():
            best = lowest.get(crossing.kind)
            if crossing.onset and (
                best is None or crossing.dynamic_pressure < best[1].dynamic_pressure
            ):
                lowest[crossing.kind] = (point.mach, crossing)
    return lowest


__all__ = ["FinSetVerdict", "fin_set_verdict", "stopped_words"]

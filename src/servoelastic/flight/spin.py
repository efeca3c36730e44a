"""Verdicts for a spinning vehicle: gyroscopic stability, whirl onset, roll resonance.

All from the coupled ``pitch_yaw`` channel (:mod:`servoelastic.model.pitch_yaw`; theory in
docs/theory.md, section "Spin", and docs/spin.md). Pure functions of the model, SI units.

* Gyroscopic stability factor of the rigid body ``s_g = P^2 / (4 M_a)`` with
  ``P = I_x p / I_y`` (rad/s) and ``M_a = qbar M_alpha / I_y`` (1/s^2, positive for a
  statically unstable body, which then needs ``s_g > 1``; McCoy, *Modern Exterior
  Ballistics*, ch. 10). ``M_alpha / I_y`` is the rigid ``q'``-per-``alpha`` entry of ``A1``.
* Whirl onset: the smallest spin rate (same sense as the case's) at which the forward whirl
  of a bending mode goes unstable, searched in ``p`` with everything else fixed.
* Roll resonance: the aerodynamic pitch frequency ``w_a = sqrt(-qbar M_alpha / I_y)`` of a
  statically stable body against ``|p|``; a warning when ``|p| / w_a`` lies within
  :data:`RESONANCE_BAND` of 1 (an asymmetry's trim angle is amplified by
  ``1 / |1 - (p / w_a)^2|``, about 2.8 at the band's edges, more inside).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from servoelastic.flight.spin_whirl import (
    WHIRL_SEARCH_FACTOR,
    WHIRL_SEARCH_POINTS,
    WhirlOnset,
    forward_whirl_root,
    whirl_onset,
)
from servoelastic.model.channel import ChannelModel
from servoelastic.structure.modes import ModalResult
from servoelastic.vehicle import FloatArray, Vehicle

#: Relative band around ``|p| = w_a`` in which roll resonance is flagged (0.2: 0.8..1.2).
RESONANCE_BAND = 0.2


@dataclass(frozen=True)
class SpinVerdict:
    """Gyroscopic stability, roll resonance and whirl onsets at one dynamic pressure.

    Attributes
    ----------
    roll_rate : float
        rad/s.
    gyroscopic_ratio : float
        ``P = I_x p / I_y``, rad/s.
    dynamic_pressure : float
        Pa; ``dynamic_pressure_source`` names where it comes from.
    moment_slope : float
        ``M_alpha / I_y`` per unit dynamic pressure, 1/(Pa s^2) (positive: unstable).
    whirl : tuple of WhirlOnset
        At zero dynamic pressure and at ``dynamic_pressure``, per bending mode.
    """

    roll_rate: float
    gyroscopic_ratio: float
    dynamic_pressure: float
    dynamic_pressure_source: str
    moment_slope: float
    whirl: tuple[WhirlOnset, ...] = ()

    @property
    def static_moment(self) -> float:
        """``M_a = qbar M_alpha / I_y``, 1/s^2."""
        return self.dynamic_pressure * self.moment_slope

    @property
    def gyroscopic_stability_factor(self) -> float | None:
        """``s_g = P^2 / (4 M_a)``; ``None`` when ``M_a <= 0`` (statically stable or neutral:
        no gyroscopic requirement)."""
        if not self.static_moment > 0.0:
            return None
        return self.gyroscopic_ratio**2 / (4.0 * self.static_moment)

    @property
    def gyroscopic_limit_dynamic_pressure(self) -> float | None:
        """Pa at which ``s_g`` falls to 1 (``None`` for a statically stable body)."""
        if not self.moment_slope > 0.0:
            return None
        return self.gyroscopic_ratio**2 / (4.0 * self.moment_slope)

    @property
    def aerodynamic_pitch_frequency(self) -> float | None:
        """``w_a = sqrt(-M_a)``, rad/s (``None`` unless statically stable)."""
        if not self.static_moment < 0.0:
            return None
        return math.sqrt(-self.static_moment)

    @property
    def resonance_ratio(self) -> float | None:
        """``|p| / w_a`` (``None`` without an aerodynamic pitch frequency)."""
        w_a = self.aerodynamic_pitch_frequency
        return None if w_a is None else abs(self.roll_rate) / w_a

    @property
    def resonance_dynamic_pressure(self) -> float | None:
        """Pa at which ``w_a = |p|`` (``None`` for a statically unstable body)."""
        if not self.moment_slope < 0.0:
            return None
        return self.roll_rate**2 / -self.moment_slope

    @property
    def roll_resonance(self) -> bool:
        """Whether ``|p| / w_a`` lies within :data:`RESONANCE_BAND` of 1."""
        ratio = self.resonance_ratio
        return ratio is not None and abs(ratio - 1.0) <= RESONANCE_BAND

    def warnings(self) -> tuple[str, ...]:
        """Plain-language warnings for the report (units in every figure)."""
        out = []
        s_g = self.gyroscopic_stability_factor
        if s_g is not None and s_g <= 1.0:
            out.append(
                f"gyroscopically unstable: s_g = {s_g:.3g} <= 1 at {self.dynamic_pressure:.6g} Pa "
                f"(roll rate {self.roll_rate:.6g} rad/s, statically unstable body)"
            )
        if self.roll_resonance:
            w_a = self.aerodynamic_pitch_frequency
            assert w_a is not None
            out.append(
                f"roll resonance: roll rate {abs(self.roll_rate):.6g} rad/s is within "
                f"{RESONANCE_BAND:.0%} of the aerodynamic pitch frequency {w_a:.6g} rad/s at "
                f"{self.dynamic_pressure:.6g} Pa"
            )
        for onset in self.whirl:
            if onset.roll_rate is not None and abs(onset.roll_rate) <= abs(self.roll_rate):
                out.append(
                    f"{onset.mode} forward whirl unstable: roll rate {abs(self.roll_rate):.6g} "
                    f"rad/s is above its onset {abs(onset.roll_rate):.6g} rad/s at "
                    f"{onset.dynamic_pressure:.6g} Pa"
                )
        return tuple(out)

    def to_dict(self) -> dict[str, object]:
        """JSON-ready (``results.json["spin"]``; see docs/spin.md)."""
        return {
            "roll_rate": self.roll_rate,
            "gyroscopic_ratio": self.gyroscopic_ratio,
            "dynamic_pressure": self.dynamic_pressure,
            "dynamic_pressure_source": self.dynamic_pressure_source,
            "moment_slope": self.moment_slope,
            "static_moment": self.static_moment,
            "gyroscopic_stability_factor": self.gyroscopic_stability_factor,
            "gyroscopic_limit_dynamic_pressure": self.gyroscopic_limit_dynamic_pressure,
            "aerodynamic_pitch_frequency": self.aerodynamic_pitch_frequency,
            "resonance_ratio": self.resonance_ratio,
            "resonance_band": RESONANCE_BAND,
            "resonance_dynamic_pressure": self.resonance_dynamic_pressure,
            "roll_resonance": self.roll_resonance,
            "whirl": [w.to_dict() for w in self.whirl],
            "warnings": list(self.warnings()),
        }


def whirl_sense(vector: np.ndarray, pitch_index: int, yaw_index: int, roll_rate: float) -> str:
    """``"forward"`` (with the spin) or ``"backward"`` for an eigenvector of a root with
    positive imaginary part, from its pitch and yaw components of one coordinate.

    In the complex coordinate ``c = pitch + i yaw`` spin ``p > 0`` turns as ``exp(-i p t)``;
    a root ``s = sigma + i w`` (``w > 0``) turns that way when ``yaw = +i pitch``.
    """
    a, b = complex(vector[pitch_index]), complex(vector[yaw_index])
    with_negative = abs(a - 1j * b)  # large when b = i a: c turns as exp(-i w t)
    with_positive = abs(a + 1j * b)
    negative = with_negative >= with_positive
    return "forward" if negative == (roll_rate >= 0.0) else "backward"


def spin_verdict(
    model: ChannelModel,
    spin_part: FloatArray,
    roll_rate: float,
    gyroscopic_ratio: float,
    bending_frequency: FloatArray,
    dynamic_pressure: float,
    dynamic_pressure_source: str,
) -> SpinVerdict:
    """All spin verdicts of a ``pitch_yaw`` channel at ``dynamic_pressure`` (Pa).

    ``model.A1[q, alpha]`` is ``M_alpha / I_y`` per unit dynamic pressure (the rigid body's
    static moment; the loop adds none at zero frequency to the airframe rows).
    """
    names = model.state_names
    moment_slope = float(model.A1[names.index("q"), names.index("alpha")])
    whirl = []
    for q in dict.fromkeys((0.0, float(dynamic_pressure))):
        for i, w in enumerate(np.asarray(bending_frequency, dtype=float), start=1):
            whirl.append(whirl_onset(model, spin_part, roll_rate, i, float(w), q))
    return SpinVerdict(
        roll_rate=float(roll_rate),
        gyroscopic_ratio=float(gyroscopic_ratio),
        dynamic_pressure=float(dynamic_pressure),
        dynamic_pressure_source=dynamic_pressure_source,
        moment_slope=moment_slope,
        whirl=tuple(whirl),
    )


__all__ = [
    "RESONANCE_BAND",
    "WHIRL_SEARCH_FACTOR",
    "WHIRL_SEARCH_POINTS",
    "SpinVerdict",
    "WhirlOnset",
    "forward_whirl_root",
    "spin_verdict",
    "vehicle_spin_verdict",
    "whirl_onset",
    "whirl_sense",
]


def vehicle_spin_verdict(vehicle: Vehicle, modes: ModalResult, model: ChannelModel) -> SpinVerdict:
    """:func:`spin_verdict` of a case's ``pitch_yaw`` channel, at the operating dynamic
    pressure of ``[requirements]`` (else the end of the sweep range, Pa)."""
    from servoelastic.model.pitch_yaw import gyroscopic_ratio, spin_coupling

    assert vehicle.flight is not None
    roll_rate = vehicle.flight.roll_rate
    if vehicle.requirements is not None:
        q, source = (
            vehicle.requirements.operating_dynamic_pressure,
            "requirements.operating_dynamic_pressure",
        )
    else:
        assert vehicle.analysis.dynamic_pressure is not None
        q, source = vehicle.analysis.dynamic_pressure.stop, "analysis.dynamic_pressure.stop"
    return spin_verdict(
        model,
        spin_coupling(modes, roll_rate),
        roll_rate,
        gyroscopic_ratio(modes, roll_rate),
        modes.bending_frequency,
        q,
        source,
    )

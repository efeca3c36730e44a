"""Poles of a channel model, each named by the states it lives in."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from servoelastic.model.channel import ChannelModel


@dataclass(frozen=True)
class Pole:
    """One eigenvalue of ``A0 + qbar*A1``.

    Attributes
    ----------
    real, imag : float
        rad/s.
    label : str
        The state label (``rigid``, ``bending-1``, ``actuator``, ...) with the largest
        summed participation factor.
    participation : dict
        Summed participation per label (sums to 1).
    """

    real: float
    imag: float
    label: str
    participation: dict[str, float]

    @property
    def frequency_hz(self) -> float:
        """Damped frequency ``|Im lambda| / 2 pi``, Hz: 0 for a real root.

        The one definition of a root's frequency in every output (``roots.csv``,
        ``results.json``, the crossings, ``servoelastic model``): see docs/results.md.
        """
        return float(abs(self.imag) / (2.0 * np.pi))

    @property
    def damping_ratio(self) -> float:
        """``-Re(lambda)/|lambda|`` (NaN for a pole exactly at the origin: undefined)."""
        magnitude = float(np.hypot(self.real, self.imag))
        return float(-self.real / magnitude) if magnitude > 0.0 else float("nan")


def participation_factors(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues and the participation matrix ``|w_k v_k| / sum`` (states x poles).

    Participation factors (Perez-Arriaga et al., 1982) are dimensionless and do not depend
    on the scaling of the states, which mix radians, rad/s and modal coordinates. Where the
    left and right eigenvectors are near-orthogonal (defective roots), the normalised
    right-eigenvector magnitudes are used instead.
    """
    values, left, right = scipy.linalg.eig(A, left=True, right=True)
    weights = np.abs(np.conj(left) * right)
    totals = weights.sum(axis=0)
    magnitude = np.abs(right) ** 2
    for k in range(values.size):
        vnorm = np.linalg.norm(right[:, k]) * np.linalg.norm(left[:, k])
        if totals[k] <= 1e-8 * vnorm or not np.isfinite(totals[k]):
            weights[:, k] = magnitude[:, k]
            totals[k] = magnitude[:, k].sum()
    return values, weights / totals


def channel_poles(model: ChannelModel, dynamic_pressure: float) -> list[Pole]:
    """The poles of ``model`` at ``dynamic_pressure`` (Pa), ascending ``|lambda|``.

    Complex pairs are both listed (``imag`` positive first).
    """
    values, share = participation_factors(model.state_matrix(dynamic_pressure))
    # roots at the origin (rigid roots at qbar = 0, the loop's fixed root,
    # docs/theory.md, "Structural zero roots")
    # come out as +-1e-15: report them as exactly 0, whose damping ratio is undefined, rather
    # than as a spurious "damping -1"; 1e-10 of the spectral radius is far below any
    # physical root and far above rounding of the eigenvalue solver (~1e-16 relative)
    neutral = np.abs(values) <= 1e-10 * max(float(np.abs(values).max()), 1.0)
    values = np.where(neutral, 0.0, values)
    labels = list(dict.fromkeys(model.state_labels))
    label_index = np.array([labels.index(lab) for lab in model.state_labels])
    poles = []
    for k, lam in enumerate(values):
        per_label = np.zeros(len(labels))
        np.add.at(per_label, label_index, share[:, k])
        poles.append(
            Pole(
                real=float(lam.real),
                imag=float(lam.imag),
                label=labels[int(np.argmax(per_label))],
                participation={lab: float(v) for lab, v in zip(labels, per_label, strict=True)},
            )
        )
    poles.sort(key=lambda p: (round(np.hypot(p.real, p.imag), 9), -p.imag))
    return poles


__all__ = ["Pole", "channel_poles", "participation_factors"]

"""Nyquist encirclements of ``-1`` from the frequency response, and the closed-loop verdict.

The contour runs up the imaginary axis and closes through the right half plane. ``L`` is
strictly proper (the loop break has no feedthrough), so the large arc maps to ``L = 0``
and adds nothing. Open-loop poles *on* the imaginary axis (the paper's actuator integrator
``1/s``, a rigid pole at the origin, an undamped mode at ``qbar = 0``) are passed on the
right by a small semicircle of radius ``eps``; they are then outside the contour, so the
open-loop count ``P`` counts only poles with ``Re p > 0`` and the closed-loop count is

    Z = N + P,        N = clockwise encirclements of -1 by L = -(winding of 1 + L) / (2 pi).

By conjugate symmetry the winding along ``omega < 0`` equals that along ``omega > 0`` (the
indentation at the origin splits at ``s = eps``), so only the upper half is traced, on a
path refined until no step turns ``1 + L`` by more than 0.3 rad.

Fixed modes: ``1 + L = det(sI - A_cl)/det(sI - A)`` exactly, so a pole the loop cannot move
(uncontrollable or unobservable, docs/theory.md, "Structural zero roots": the actuator
integrator behind the rate gyro's zero at ``s = 0``) cancels out of ``1 + L`` and is a root
of both. Nyquist says nothing about it; the eigenvalue verdict treats a closed-loop root on
the axis that equals an open-loop axis pole as such a fixed mode, not as an instability.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from servoelastic.margins.frequency_response import OpenLoop, SchurLoop

ComplexArray = np.ndarray

#: a root with |Re| below this fraction of the loop's root scale (the largest |root|) lies
#: on the axis; a root within ORIGIN_TOLERANCE of zero is at the origin (a defective cluster
#: there, e.g. the rigid double root at qbar = 0, scatters by sqrt(eps), not eps)
AXIS_TOLERANCE = 1e-9
ORIGIN_TOLERANCE = 1e-7


@dataclass(frozen=True)
class NyquistResult:
    """The Nyquist count and the eigenvalue count of one loop.

    Attributes
    ----------
    encirclements : int
        ``N``, clockwise encirclements of ``-1`` (negative: counter-clockwise).
    open_loop_unstable_poles : int
        ``P``, open-loop poles with ``Re > 0``.
    closed_loop_unstable_poles : int
        ``Z = N + P`` (Nyquist).
    imaginary_axis_poles : tuple of float
        Frequencies (rad/s, ``>= 0``) of the open-loop poles indented around.
    marginal : bool
        The Nyquist path passes within rounding of ``-1`` (a closed-loop root on the axis).
    winding : float
        The measured ``N`` before rounding (an integer to rounding when the path is resolved).
    eigen_unstable_poles : int
        Closed-loop eigenvalues with ``Re > 0`` (not on the axis).
    eigen_axis_roots : int
        Closed-loop eigenvalues on the imaginary axis that are not fixed open-loop poles.
    """

    encirclements: int
    open_loop_unstable_poles: int
    closed_loop_unstable_poles: int
    imaginary_axis_poles: tuple[float, ...]
    marginal: bool
    winding: float
    eigen_unstable_poles: int
    eigen_axis_roots: int

    @property
    def stable(self) -> bool:
        """Nyquist verdict: no closed-loop root in the right half plane or on the axis."""
        return self.closed_loop_unstable_poles == 0 and not self.marginal

    @property
    def eigen_stable(self) -> bool:
        """Eigenvalue verdict on ``A + gain B C`` (fixed modes excused)."""
        return self.eigen_unstable_poles == 0 and self.eigen_axis_roots == 0

    @property
    def agree(self) -> bool:
        return self.stable == self.eigen_stable

    def to_dict(self) -> dict[str, object]:
        return {
            "encirclements": self.encirclements,
            "open_loop_rhp_poles": self.open_loop_unstable_poles,
            "closed_loop_rhp_poles": self.closed_loop_unstable_poles,
            "imaginary_axis_poles_rad_s": list(self.imaginary_axis_poles),
            "marginal": self.marginal,
            "closed_loop_stable": self.stable,
            "eigenvalue_closed_loop_stable": self.eigen_stable,
            "eigenvalue_closed_loop_rhp_poles": self.eigen_unstable_poles,
        }


def root_scale(*roots: ComplexArray) -> float:
    """The largest root modulus (1/s), at least 1: the scale of every tolerance here.

    Not the matrix norm: a torsion mode at 2000 rad/s puts ``|A|`` near 4e6 while the roots
    that decide stability lie within a few rad/s of the origin.
    """
    return max([1.0] + [float(np.max(np.abs(r))) for r in roots if r.size])


def on_axis(roots: ComplexArray, scale: float) -> np.ndarray:
    """Mask of the roots on the imaginary axis (or at the origin) at ``scale``."""
    return (np.abs(roots.real) <= AXIS_TOLERANCE * scale) | (
        np.abs(roots) <= ORIGIN_TOLERANCE * scale
    )


def axis_poles(poles: ComplexArray, scale: float) -> ComplexArray:
    """The poles on the imaginary axis with ``Im >= 0`` (origin cluster included)."""
    return poles[on_axis(poles, scale) & (poles.imag >= -ORIGIN_TOLERANCE * scale)]


def eigen_counts(loop: OpenLoop, gain_factor: float = 1.0) -> tuple[int, int]:
    """(closed-loop roots with ``Re > 0``, axis roots that are not fixed open-loop poles)."""
    closed = np.linalg.eigvals(loop.closed_loop_matrix(gain_factor))
    return _counts(closed, np.linalg.eigvals(loop.A))


def _counts(closed: ComplexArray, open_poles: ComplexArray) -> tuple[int, int]:
    """:func:`eigen_counts` of the closed-loop roots and open-loop poles (1/s) solved."""
    scale = root_scale(open_poles, closed)
    axis = on_axis(closed, scale)
    unstable = int(np.sum((closed.real > 0.0) & ~axis))
    open_axis = list(open_poles[on_axis(open_poles, scale)])
    free_axis = 0
    for root in closed[axis]:
        # a fixed mode is a root of both det(sI - A) and det(sI - A_cl); match by multiplicity
        match = [
            i for i, p in enumerate(open_axis) if abs(p - root) <= 10 * ORIGIN_TOLERANCE * scale
        ]
        if match:
            open_axis.pop(match[0])
        else:
            free_axis += 1
    return unstable, free_axis


def nyquist(
    loop: OpenLoop, gain_factor: float = 1.0, *, evaluate: SchurLoop | None = None
) -> NyquistResult:
    """Encirclement count and closed-loop verdict of ``loop`` at ``gain_factor * gain``.

    Parameters
    ----------
    loop : OpenLoop
    gain_factor : float
        Factor on the loop gain (1: the loop as it is).
    evaluate : SchurLoop, optional
        ``SchurLoop.from_loop(loop)`` already computed (the margins' own, reused at
        ``gain_factor = 1``; another factor forms its own).

    Returns
    -------
    NyquistResult
        Both the Nyquist and the eigenvalue verdicts (they must agree; tests check it).
    """
    scaled = loop.with_gain(loop.gain * gain_factor)
    if evaluate is None or scaled.gain != loop.gain:
        evaluate = SchurLoop.from_loop(scaled)
    poles = np.linalg.eigvals(loop.A)
    closed = np.linalg.eigvals(scaled.closed_loop_matrix())
    scale = root_scale(poles, closed)
    P = int(np.sum((poles.real > 0.0) & ~on_axis(poles, scale)))
    axis = axis_poles(poles, scale)
    frequencies = np.where(np.abs(axis) <= ORIGIN_TOLERANCE * scale, 0.0, np.abs(axis.imag))
    grain = ORIGIN_TOLERANCE * scale
    centres = np.unique(np.round(frequencies / grain) * grain)
    # the indentation must pass inside every other open-loop pole and every closed-loop root
    # (a closed-loop root inside it would be miscounted); the poles indented around and the
    # fixed modes that coincide with them are skipped
    others = np.concatenate([poles, closed])
    radii = []
    for w0 in centres:
        d = np.abs(others - 1j * w0)
        d = d[d > 10 * grain]
        reach = float(d.min()) if d.size else scale
        # wider than the scatter of the poles indented around, inside every other root
        radius = max(1e-3 * min(reach, w0 if w0 > 0 else reach), 3 * grain)
        radii.append(min(radius, 0.5 * reach))
    magnitudes = np.abs(poles[np.abs(poles) > 0])
    top = 1e3 * float(magnitudes.max()) if magnitudes.size else 1e3
    top = max(top, 10.0 * (float(centres.max()) + max(radii, default=0.0)) if centres.size else 0)
    while abs(complex(evaluate(1j * top))) > 1e-4 and top < 1e9 * scale:
        top *= 10.0

    def one_plus_l(s: ComplexArray) -> ComplexArray:
        return 1.0 + evaluate(s)

    # 1 + L turns fast only near its poles (open-loop) and zeros (closed-loop roots) close to
    # the axis; seeding the axis samples across each one's band keeps a lightly damped
    # resonance from slipping between two samples (a full turn looks like no turn)
    total = 0.0
    closest = np.inf
    start = 0.0
    for w0, eps in zip(centres, radii, strict=True):
        if w0 == 0.0:
            arc = _arc(0.0, eps, 0.0, np.pi / 2)
        else:
            turn, near = _axis_winding(start, w0 - eps, one_plus_l, others, scale)
            total, closest = total + turn, min(closest, near)
            arc = _arc(w0, eps, -np.pi / 2, np.pi / 2)
        turn, near = _winding(arc, one_plus_l)
        total, closest = total + turn, min(closest, near)
        start = w0 + eps
    turn, near = _axis_winding(start, top, one_plus_l, others, scale)
    total, closest = total + turn, min(closest, near)
    winding = -total / np.pi  # twice the upper half, over 2 pi, clockwise positive
    N = round(winding)
    # eigen_counts(scaled): the same two solves as above
    unstable, free_axis = _counts(closed, poles)
    # a closed-loop root inside an indentation is a root (of 1 + L) on the contour unless it
    # is a fixed mode the loop cannot move; the count is then undefined, as at -1 itself
    inside = sum(
        int(np.sum(np.abs(closed - 1j * w0) < eps)) for w0, eps in zip(centres, radii, strict=True)
    )
    fixed = int(np.sum(on_axis(closed, scale))) - free_axis
    marginal = closest < 1e-9 or abs(winding - N) > 0.25 or inside > fixed
    return NyquistResult(
        encirclements=int(N),
        open_loop_unstable_poles=P,
        closed_loop_unstable_poles=int(N) + P,
        imaginary_axis_poles=tuple(float(c) for c in centres),
        marginal=bool(marginal),
        winding=float(winding),
        eigen_unstable_poles=unstable,
        eigen_axis_roots=free_axis,
    )


Path = Callable[[np.ndarray], ComplexArray]

#: The samples across a root's band, in units of its half-width (``sinh`` of 71 points
#: from -7 to 7: dense at the root, reaching 548 half-widths), the same for every root.
_BAND = np.sinh(np.linspace(-7.0, 7.0, 71))


def _axis_winding(
    lo: float,
    hi: float,
    f: Callable[[ComplexArray], ComplexArray],
    roots: ComplexArray,
    scale: float,
) -> tuple[float, float]:
    """Change of ``arg f(j omega)`` for ``omega`` from ``lo`` to ``hi`` (rad/s), and min ``|f|``.

    Samples: a log grid (from ``lo = 0``: the origin, then a log grid from ``1e-9 scale``),
    a cluster across every root's band ``|Im r| +- |Re r|``, then bisection of every step
    that turns ``f`` by more than 0.3 rad or changes ``|f|`` by more than a factor 1.6.
    """
    floor = max(lo, 1e-9 * scale)
    omega = [np.geomspace(floor, hi, 400)] if hi > floor else [np.array([hi])]
    if lo == 0.0:
        omega.append(np.array([0.0]))
    for r in roots:
        centre, width = abs(r.imag), max(abs(r.real), 1e-9 * scale)
        if lo < centre < hi:
            cluster = centre + width * _BAND
            omega.append(cluster[(cluster > lo) & (cluster < hi)])
    w = np.unique(np.concatenate([np.array([lo, hi]), *omega]))
    values = f(1j * w)
    for _ in range(40):
        ratio = values[1:] / values[:-1]
        coarse = (np.abs(np.angle(ratio)) > 0.3) | (np.abs(np.log(np.abs(ratio))) > 0.5)
        coarse &= np.diff(w) > 1e-14 * np.maximum(w[1:], 1.0)
        index = np.flatnonzero(coarse)
        if index.size == 0 or w.size > 400000:
            break
        a, b = w[index], w[index + 1]
        mid = np.where(a > 0.0, np.sqrt(a * b), 0.5 * (a + b))
        w = np.concatenate([w, mid])
        values = np.concatenate([values, f(1j * mid)])
        order = np.argsort(w)
        w, values = w[order], values[order]
    turn = float(np.sum(np.angle(values[1:] / values[:-1])))
    return turn, float(np.min(np.abs(values)))


def _arc(w0: float, eps: float, theta0: float, theta1: float) -> Path:
    return lambda t: 1j * w0 + eps * np.exp(1j * (theta0 + (theta1 - theta0) * t))


def _winding(path: Path, f: Callable[[ComplexArray], ComplexArray]) -> tuple[float, float]:
    """Total change of ``arg f`` along ``path(t), t in [0, 1]`` and the smallest ``|f|``."""
    t = np.linspace(0.0, 1.0, 257)
    values = f(path(t))
    for _ in range(40):
        step = np.abs(np.angle(values[1:] / values[:-1]))
        coarse = np.flatnonzero((step > 0.3) & (np.diff(t) > 1e-15))
        if coarse.size == 0 or t.size > 200000:
            break
        mid = 0.5 * (t[coarse] + t[coarse + 1])
        t = np.concatenate([t, mid])
        values = np.concatenate([values, f(path(mid))])
        order = np.argsort(t)
        t, values = t[order], values[order]
    turn = float(np.sum(np.angle(values[1:] / values[:-1])))
    return turn, float(np.min(np.abs(values)))


__all__ = ["AXIS_TOLERANCE", "NyquistResult", "axis_poles", "eigen_counts", "nyquist"]

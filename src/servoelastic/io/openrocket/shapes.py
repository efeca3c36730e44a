"""OpenRocket's nose-cone and transition profiles, and the fin planforms.

The profile formulas follow OpenRocket's ``Transition.Shape.getRadius(x, radius, length,
param)`` (its shapes: conical, ogive, ellipsoid, power, parabolic, haack, each with its shape
parameter); a transition from radius ``r1`` to ``r2`` adds the nose profile of height
``|r2 - r1|`` to the smaller radius, from the end the smaller radius sits at.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from servoelastic.errors import CaseError

FloatArray = NDArray[np.float64]

SHAPES = ("conical", "ogive", "ellipsoid", "power", "parabolic", "haack")


def nose_radius(shape: str, param: float, x: FloatArray, length: float, r: float) -> FloatArray:
    """Radius (m) of a nose of base radius ``r`` and ``length`` (m) at ``x`` from its tip."""
    x = np.clip(np.asarray(x, dtype=float), 0.0, length)
    u = x / length
    if shape == "conical" or (shape == "ogive" and param < 1e-3):
        return r * u
    if shape == "ogive":
        big = math.sqrt(
            (length**2 + r**2)
            * (((2 - param) * length) ** 2 + (param * r) ** 2)
            / (4 * (param * r) ** 2)
        )
        arm = length / param
        y0 = math.sqrt(max(big**2 - arm**2, 0.0))
        return np.sqrt(np.maximum(big**2 - (arm - x) ** 2, 0.0)) - y0
    if shape == "ellipsoid":
        xs = x * r / length
        return np.sqrt(np.maximum(2 * r * xs - xs**2, 0.0))
    if shape == "power":
        if param <= 1e-5:
            return np.where(x > 0, r, 0.0)
        return r * u**param
    if shape == "parabolic":
        return r * (2 * u - param * u**2) / (2 - param)
    if shape == "haack":
        theta = np.arccos(np.clip(1 - 2 * u, -1.0, 1.0))
        inside = theta - np.sin(2 * theta) / 2 + param * np.sin(theta) ** 3
        return r * np.sqrt(np.maximum(inside, 0.0) / math.pi)
    raise CaseError(f"shape = {shape!r}: expected one of {', '.join(SHAPES)}")


def transition_radius(
    shape: str, param: float, x: FloatArray, length: float, fore: float, aft: float
) -> FloatArray:
    """Outline radius (m) at ``x`` (m from the front) from ``fore`` to ``aft`` radius."""
    if length <= 0:
        return np.full_like(np.asarray(x, dtype=float), max(fore, aft))
    if aft >= fore:
        return fore + nose_radius(shape, param, x, length, aft - fore)
    return aft + nose_radius(shape, param, length - np.asarray(x, dtype=float), length, fore - aft)


def trapezoid(root: float, tip: float, span: float, sweep: float) -> tuple[float, float, float]:
    """Area (m^2) and centroid (x from the root leading edge, y from the root; m)."""
    area = (root + tip) * span / 2
    if root + tip <= 0:
        return 0.0, 0.0, 0.0
    x = (sweep * (root + 2 * tip) + root**2 + root * tip + tip**2) / (3 * (root + tip))
    y = span * (root + 2 * tip) / (3 * (root + tip))
    return area, x, y


def polygon(points: list[tuple[float, float]]) -> tuple[float, float, float]:
    """Area (m^2) and centroid (m) of a fin outline (OpenRocket's ``finpoints``, root on y=0)."""
    xs = np.array([p[0] for p in points] + [points[0][0]])
    ys = np.array([p[1] for p in points] + [points[0][1]])
    cross = xs[:-1] * ys[1:] - xs[1:] * ys[:-1]
    signed = cross.sum() / 2
    if abs(signed) < 1e-300:
        return 0.0, 0.0, 0.0
    cx = ((xs[:-1] + xs[1:]) * cross).sum() / (6 * signed)
    cy = ((ys[:-1] + ys[1:]) * cross).sum() / (6 * signed)
    return abs(signed), float(cx), float(cy)


def span_second_moment(
    root: float, tip: float, span: float, points: list[tuple[float, float]] | None = None
) -> float:
    """``int y^2 dA`` (m^4) of one fin panel about its root chord (``y`` outward).

    A trapezoid: ``span^3 (root + 3 tip) / 12``; with ``points`` (a freeform outline, root on
    ``y = 0``) the polygon's own, ``sum (x_i y_i+1 - x_i+1 y_i)(y_i^2 + y_i y_i+1 + y_i+1^2)
    / 12``. With the centroid's ``y`` it gives the panel's spread about its own centroid,
    which a roll inertia taken at the centroid's radius alone leaves out.
    """
    if points is None:
        return span**3 * (root + 3.0 * tip) / 12.0
    xs = np.array([p[0] for p in points] + [points[0][0]])
    ys = np.array([p[1] for p in points] + [points[0][1]])
    cross = xs[:-1] * ys[1:] - xs[1:] * ys[:-1]
    moment = (cross * (ys[:-1] ** 2 + ys[:-1] * ys[1:] + ys[1:] ** 2)).sum() / 12.0
    return float(abs(moment))


def chord_spread(
    root: float,
    tip: float,
    span: float,
    sweep: float,
    centroid_x: float,
    points: list[tuple[float, float]] | None = None,
) -> float:
    """``int (x - x_c)^2 dA`` (m^4) of one fin panel about its centroid's station ``x_c``
    (``x`` aft from the root leading edge, as ``centroid_x``).

    A trapezoid (leading edge ``sweep y / span``): ``int [(x_te - x_c)^3 - (x_le -
    x_c)^3] / 3 dy``, a cubic in ``y`` integrated by a 2-point Gauss rule (exact); with
    ``points`` (root on ``y = 0``, ``x`` from its first point) the polygon's ``sum (x_i
    y_i+1 - x_i+1 y_i)(x_i^2 + x_i x_i+1 + x_i+1^2) / 12 - A x_c^2``.
    """
    if points is None:
        t, w = np.polynomial.legendre.leggauss(2)
        y = 0.5 * span * (t + 1.0)
        lead = sweep * y / span - centroid_x
        trail = lead + root + (tip - root) * y / span
        return float(0.5 * span * np.sum(w * (trail**3 - lead**3) / 3.0))
    xs = np.array([p[0] for p in points] + [points[0][0]]) - points[0][0]
    ys = np.array([p[1] for p in points] + [points[0][1]])
    cross = xs[:-1] * ys[1:] - xs[1:] * ys[:-1]
    sign = 1.0 if cross.sum() >= 0 else -1.0
    second = sign * (cross * (xs[:-1] ** 2 + xs[:-1] * xs[1:] + xs[1:] ** 2)).sum() / 12.0
    area = abs(cross.sum()) / 2.0
    return float(second - area * centroid_x**2)


def equivalent_trapezoid(
    area: float, root: float, span: float, centroid_x: float
) -> tuple[float, float]:
    """Tip chord and sweep length (m) of the trapezoid with the same area, root chord, span
    and centroid station as a non-trapezoidal fin (tip chord at least 0)."""
    tip = max(2 * area / span - root, 0.0)
    sweep = (3 * centroid_x * (root + tip) - (root**2 + root * tip + tip**2)) / (root + 2 * tip)
    return tip, sweep

"""Small parts of an OpenRocket design as point masses, and fin sets (mass and planform).

Rings, bulkheads, engine blocks, launch lugs, rail buttons, parachutes, streamers, shock cords,
mass components and fins: each a :class:`Lump` at its centre of mass with its own pitch and roll
inertia (kg m^2), per instance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from servoelastic.errors import CaseError
from servoelastic.io.openrocket.design import Part
from servoelastic.io.openrocket.shapes import (
    chord_spread,
    equivalent_trapezoid,
    polygon,
    span_second_moment,
    trapezoid,
)
from servoelastic.io.openrocket.xml_tree import is_auto, number


@dataclass(frozen=True)
class Segment:
    """Mass spread uniformly over ``start .. end`` (m); inertia and stiffness over the span."""

    owner: str
    start: float
    end: float
    mass: float  # kg
    roll_inertia: float  # kg m^2 about the axis, whole segment
    bending: float = 0.0  # EI, N m^2
    torsion: float = 0.0  # GJ, N m^2


@dataclass(frozen=True)
class Lump:
    """A point mass (kg) at ``station`` (m) with its own pitch and roll inertia (kg m^2)."""

    owner: str
    station: float
    mass: float
    pitch_inertia: float = 0.0
    roll_inertia: float = 0.0


@dataclass(frozen=True)
class FinGeometry:
    """A fin set as the aerodynamics sees it (trapezoid, m), with its panel count."""

    name: str
    panels: int
    root_leading_edge: float
    root_chord: float
    tip_chord: float
    span: float
    sweep: float
    #: Angle of the first panel about the body axis, degrees (OpenRocket's ``angleoffset``).
    angle: float = 0.0
    thickness: float = 0.0  # m, of the panels
    density: float = 0.0  # kg/m^3, of their material
    plate: dict[str, Any] | None = None  # the case's plate = {...} (io/openrocket/fin_plate.py)


def density(part: Part, tag: str = "material") -> float:
    """Density of the ``tag`` material: kg/m^3 (bulk), kg/m^2 (surface), kg/m (line); 0 if none."""
    element = part.element.find(tag)
    if element is None:
        return 0.0
    try:
        return max(float(element.get("density", "0")), 0.0)
    except ValueError:
        raise CaseError(
            f"{part.path}.{tag} density = {element.get('density')!r}: not a number"
        ) from None


def instances(part: Part) -> list[float]:
    """Front stations (m) of each instance of a ring, lug or button."""
    count = int(number(part.element, "instancecount", part.path, default=1.0))
    gap = number(part.element, "instanceseparation", part.path, default=0.0)
    return [part.top + i * gap for i in range(max(count, 1))]


def ring(part: Part, siblings: tuple[Part, ...]) -> list[Lump]:
    """A centering ring, bulkhead or engine block (an annulus, auto radii from the parent and
    the inner tube it overlaps) per instance, at its middle."""
    e = part.element
    ro = part.inner_radius if is_auto(e, "outerradius") else number(e, "outerradius", part.path)
    if part.kind == "engineblock":
        ri = max(ro - number(e, "thickness", part.path, default=0.0), 0.0)
    elif part.kind == "bulkhead":
        ri = 0.0
    elif is_auto(e, "innerradius"):
        overlapping = [
            s.outer_radius
            for s in siblings
            if s.kind == "innertube" and s.top < part.bottom and s.bottom > part.top
        ]
        ri = max(overlapping, default=0.0)
    else:
        ri = number(e, "innerradius", part.path)
    if ri > ro:
        raise CaseError(f"component {part.path}: inner radius {ri:g} m > outer radius {ro:g} m")
    mass = density(part) * math.pi * (ro**2 - ri**2) * part.length
    pitch = mass * ((ro**2 + ri**2) / 4 + part.length**2 / 12)
    return [
        Lump(part.path, top + part.length / 2, mass, pitch, mass * (ro**2 + ri**2) / 2)
        for top in instances(part)
    ]


def lug(part: Part) -> list[Lump]:
    """A launch lug (a tube of the lug radius, on the body surface) per instance, at its middle."""
    e = part.element
    r_lug = part.inner_radius
    ri = max(r_lug - number(e, "thickness", part.path, default=0.0), 0.0)
    mass = density(part) * math.pi * (r_lug**2 - ri**2) * part.length
    arm = part.outer_radius + r_lug
    return [
        Lump(part.path, top + part.length / 2, mass, mass * part.length**2 / 12, mass * arm**2)
        for top in instances(part)
    ]


def button(part: Part) -> list[Lump]:
    """Base and flange discs of the outer diameter, a post of the inner diameter between
    them (``height`` is the total), and the screw head as a half ellipsoid of the outer
    diameter and ``screwheight``."""
    e = part.element
    outer = number(e, "outerdiameter", part.path, default=0.0)
    inner = number(e, "innerdiameter", part.path, default=0.0)
    height = number(e, "height", part.path, default=0.0)
    flange = number(e, "baseheight", part.path, default=0.0) + number(
        e, "flangeheight", part.path, default=0.0
    )
    screw = number(e, "screwheight", part.path, default=0.0)
    volume = math.pi / 4 * (outer**2 * flange + inner**2 * max(height - flange, 0.0))
    volume += 2 / 3 * math.pi * (outer / 2) ** 2 * screw
    mass = density(part) * volume
    arm = part.outer_radius + height / 2
    return [
        Lump(part.path, top + part.length / 2, mass, mass * outer**2 / 16, mass * arm**2)
        for top in instances(part)
    ]


def packed(part: Part) -> list[Lump]:
    """A mass component, parachute (canopy + lines), streamer or shock cord as a packed
    solid cylinder at the middle of its packed length."""
    e = part.element
    if part.kind == "masscomponent":
        mass = number(e, "mass", part.path, default=0.0)
    elif part.kind == "parachute":
        d = number(e, "diameter", part.path, default=0.0)
        lines = number(e, "linecount", part.path, default=0.0) * number(
            e, "linelength", part.path, default=0.0
        )
        mass = density(part) * math.pi * d**2 / 4 + lines * density(part, "linematerial")
    elif part.kind == "streamer":
        mass = (
            density(part)
            * number(e, "striplength", part.path, default=0.0)
            * number(e, "stripwidth", part.path, default=0.0)
        )
    else:  # shock cord
        mass = density(part) * number(e, "cordlength", part.path, default=0.0)
    r = part.inner_radius if is_auto(e, "packedradius") else number(e, "packedradius", part.path)
    return [
        Lump(
            part.path,
            part.top + part.length / 2,
            mass,
            mass * (3 * r**2 + part.length**2) / 12,
            mass * r**2 / 2,
        )
    ]


def fins(part: Part, notes: list[str], found: list[FinGeometry]) -> list[Lump]:
    """A fin set's panels (and tabs) as lumps; its trapezoid (or equivalent) into ``found``."""
    e = part.element
    count = int(
        number(e, "fincount", part.path, default=number(e, "instancecount", part.path, default=3.0))
    )
    t = number(e, "thickness", part.path, default=0.0)
    if part.kind == "trapezoidfinset":
        root = number(e, "rootchord", part.path)
        tip = number(e, "tipchord", part.path, default=0.0)
        span = number(e, "height", part.path)
        sweep = number(e, "sweeplength", part.path, default=0.0, minimum=-math.inf)
        area, cx, cy = trapezoid(root, tip, span, sweep)
        second = span_second_moment(root, tip, span)
        spread = chord_spread(root, tip, span, sweep, cx)
    else:
        if part.kind == "ellipticalfinset":
            root, span = number(e, "rootchord", part.path), number(e, "height", part.path)
            area, cx, cy = math.pi * root * span / 4, root / 2, 4 * span / (3 * math.pi)
            second = math.pi * root * span**3 / 16  # int y^2 root sqrt(1 - (y/b)^2) dy
            spread = math.pi * root**3 * span / 64  # int c(y)^3 / 12 dy, chord about root/2
        else:
            points = [(float(p.get("x", "0")), float(p.get("y", "0"))) for p in e.iter("point")]
            if len(points) < 3:
                raise CaseError(f"component {part.path}: a freeform fin needs 3 finpoints or more")
            x0 = points[0][0]  # the root leading edge
            area, cx, cy = polygon(points)
            second = span_second_moment(0.0, 0.0, 0.0, points)
            cx -= x0
            spread = chord_spread(0.0, 0.0, 0.0, 0.0, cx, points)
            root, span = part.length, max(p[1] for p in points)
        tip, sweep = equivalent_trapezoid(area, root, span, cx) if span > 0 else (0.0, 0.0)
        notes.append(
            f"warning: {part.path} ({part.kind}) is an equivalent trapezoid for the "
            f"aerodynamics: same root chord {root:.4g} m, span {span:.4g} m, area "
            f"{area:.4g} m^2 and centroid station; tip chord {tip:.4g} m, sweep {sweep:.4g} m"
        )
    rho = density(part)
    lumps = []
    if span > 0 and root > 0:
        tag = "angleoffset" if e.find("angleoffset") is not None else "rotation"  # degrees
        angle = number(e, tag, part.path, default=0.0, minimum=-math.inf)
        found.append(FinGeometry(part.path, count, part.top, root, tip, span, sweep, angle, t, rho))
        mass = count * rho * area * t
        # about the axis: int (R + y)^2 dA = R^2 A + 2 R A y_c + int y^2 dA (the panels' spread
        # in span, not only their centroid's radius: the plates' roll inertia, docs/fins.md)
        r = part.outer_radius
        radial = rho * t * (r**2 * area + 2.0 * r * area * cy + second)  # one panel
        # about a lateral axis through the centroid: the chordwise spread, and the panels'
        # reach off the plane, sum sin^2 = N/2 (the mean of pitch and yaw for a pair)
        pitch = count * rho * t * spread + 0.5 * count * radial
        lumps.append(Lump(part.path, part.top + cx, mass, pitch, count * radial))
    tab_h = number(e, "tabheight", part.path, default=0.0)
    tab_l = number(e, "tablength", part.path, default=0.0)
    if tab_h > 0 and tab_l > 0:
        tab = e.find("tabposition")
        where = (tab.get("relativeto", "front") if tab is not None else "front").lower()
        shift = number(e, "tabposition", part.path, default=0.0, minimum=-math.inf)
        start = {
            "front": 0.0,
            "top": 0.0,
            "center": root / 2 - tab_l / 2,
            "middle": root / 2 - tab_l / 2,
            "end": root - tab_l,
            "bottom": root - tab_l,
        }.get(where, 0.0)
        mass = count * rho * tab_h * tab_l * t
        lumps.append(
            Lump(
                part.path,
                part.top + start + shift + tab_l / 2,
                mass,
                mass * tab_l**2 / 12,
                mass * (part.outer_radius - tab_h / 2) ** 2,
            )
        )
    fillet = number(e, "filletradius", part.path, default=0.0)
    if fillet > 0 and root > 0:
        lumps.append(_fillets(part, fillet, root, count, notes))
    return lumps


def fillet_area(fillet: float, body: float) -> float:
    """Cross-section (m^2) of one fin's two root fillets, concave arcs of radius ``fillet``
    (m) tangent to the fin and to a body of radius ``body`` (m), as OpenRocket's
    ``FinSet.calculateFilletCrossSection``: the triangle between the body's centre, the
    fillet's centre and its tangent point on the fin, less the fillet's and the body's
    sectors inside it, twice."""
    hypotenuse = fillet + body
    inner, outer = math.asin(fillet / hypotenuse), math.acos(fillet / hypotenuse)
    one = math.tan(outer) * fillet**2 / 2 - outer * fillet**2 / 2 - inner * body**2 / 2
    return 2 * max(one, 0.0)


def _fillets(part: Part, fillet: float, root: float, count: int, notes: list[str]) -> Lump:
    """The fin set's root fillets: ``count`` times the cross-section along the root chord (a
    straight root on a body of the fin set's radius), of the ``filletmaterial`` density, at
    the root's middle and ``body + fillet / 5`` from the axis (OpenRocket's centroid)."""
    rho = density(part, "filletmaterial")
    if part.element.find("filletmaterial") is None:
        rho = density(part)
        notes.append(f"note: {part.path}: no fillet material: its fins' density is used")
    body = part.outer_radius
    mass = count * rho * fillet_area(fillet, body) * root
    arm = body + fillet / 5
    return Lump(part.path, part.top + root / 2, mass, mass * root**2 / 12, mass * arm**2)

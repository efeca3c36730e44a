"""Checks of the aerodynamics and the envelope that need other sections (the body's stations,
the flight's Mach number), run after the schema validates (each raises CaseError)."""

from __future__ import annotations

from functools import cache
from typing import TYPE_CHECKING

import numpy as np

from servoelastic.case.aerodynamics import FinSetSection
from servoelastic.case.base import MAX_LIFT_SLOPE
from servoelastic.case.stations import check_on_body
from servoelastic.errors import field_error, field_warning

if TYPE_CHECKING:
    from servoelastic.aero.panel_geometry import PanelGeometry
    from servoelastic.case.schema import CaseFile

#: Relative tolerance on the body table's ends against the structural stations.
_STATION_TOLERANCE = 1e-9


def check_body_table(case: CaseFile) -> None:
    """The body outline starts at the nose tip (the structure's first station) and ends
    on the body: slender-body lift ``2 dS/ds`` needs the whole nose, from ``S(tip)``."""

    aero = case.aerodynamics
    if aero is None or aero.body is None:
        return
    first, last = case.structure.station[0], case.structure.station[-1]
    tol = _STATION_TOLERANCE * max(abs(first), abs(last), last - first)
    station = aero.body.station
    if abs(station[0] - first) > tol:
        raise field_error(
            "aerodynamics.body.station[0]",
            station[0],
            f"the body table must start at the nose tip, the first structural station "
            f"structure.station[0] = {first!r} m",
        )
    if station[-1] > last + tol:
        raise field_error(
            f"aerodynamics.body.station[{len(station) - 1}]",
            station[-1],
            f"the body table runs past the aft end of the structure ({last!r} m)",
        )


def check_aero_stations(case: CaseFile) -> None:
    """Fin roots, user points, tables and control surfaces lie on the body."""

    aero = case.aerodynamics
    if aero is None:
        return
    body_end = None if aero.body is None else aero.body.station[-1]
    for i, fin in enumerate(aero.fin_set):
        path = f"aerodynamics.fin_set[{i}]"
        check_on_body(f"{path}.root_leading_edge", fin.root_leading_edge, case)
        trailing = fin.root_leading_edge + fin.root_chord
        end = (
            case.structure.station[-1]
            if body_end is None
            else min(body_end, case.structure.station[-1])
        )
        if trailing > end:
            raise field_error(
                f"{path}.root_chord",
                fin.root_chord,
                f"the root chord ends at {trailing:.6g} m, aft of the body's end at {end:g} m "
                "(structure.station, aerodynamics.body.station): the root lies off the body",
            )
        _check_tip_on_body(path, fin, case.structure.station[0], end)
    for i, point in enumerate(aero.point):
        check_on_body(f"aerodynamics.point[{i}].station", point.station, case)
    for i, surface in enumerate(aero.control_surface):
        check_on_body(f"aerodynamics.control_surface[{i}].station", surface.station, case)
    for i, table in enumerate(aero.distributed):
        path = f"aerodynamics.distributed[{i}].station"
        check_on_body(f"{path}[0]", table.station[0], case)
        check_on_body(f"{path}[{len(table.station) - 1}]", table.station[-1], case)


def _check_tip_on_body(path: str, fin: FinSetSection, first: float, end: float) -> None:
    # the panel's lift acts at a station between its root and its tip, and the mode shapes
    # are known only along the body: the planform's area centroid must lie over the body (a
    # swept tip may overhang the aft end, as many rocket fins do; a centre of pressure that
    # still falls off the body is reported by the aerodynamics stage)

    root, tip, offset = fin.root_chord, fin.tip_chord, fin.tip_leading_edge_offset
    centroid = fin.root_leading_edge + (
        root * root + root * tip + tip * tip + offset * (root + 2.0 * tip)
    ) / (3.0 * (root + tip))
    if not first <= centroid <= end:
        # the tip's chord and leading-edge offset place it together: name both
        raise field_error(
            f"{path}.tip_chord",
            tip,
            f"with {path}.tip_leading_edge_offset = {offset:g} m the panel's area centroid "
            f"lies at {centroid:.6g} m, off the body ({first:g} .. {end:g} m); the panel's "
            "lift acts along the body's stations",
        )


#: Tolerance on the implied speed of sound, relative: 1 % for a rounded speed, plus a Mach
#: number rounded to two decimals (+-0.005, so 0.005 / M relative: an imported Mach 0.29
#: at 100 m/s implies 344.8 m/s, 1.3 % above sea level's 340.3 m/s).
_SOUND_TOLERANCE = 0.01
_MACH_ROUNDING = 0.005
#: Beyond this factor outside the atmosphere's range of the speed of sound the flight is
#: refused: air at twice the sea-level value would be at four times its temperature
#: (1150 K), at half the coldest value at a quarter of it (47 K): no atmosphere this
#: package models, and the mark of a unit slip (a speed in km/h or km/s).
_SOUND_IMPOSSIBLE = 2.0


@cache
def speed_of_sound_range(temperature_offset: float) -> tuple[float, float]:
    """Lowest and highest speed of sound, m/s, of the U.S. Standard Atmosphere 1976 over
    0 .. 86 km on a day ``temperature_offset`` (K) hotter; 274.1 .. 340.3 m/s at 0 K.
    Cached per offset (a pure function; 0.12 ms of every case load, each study sample's
    included)."""
    from servoelastic.atmosphere import MAX_ALTITUDE, MIN_ALTITUDE, standard_atmosphere

    # a 100 m grid holds both extremes (sea level, 86 km) and every layer base to 100 m
    altitude = np.linspace(MIN_ALTITUDE, MAX_ALTITUDE, 861)
    sound = np.asarray(standard_atmosphere(altitude, temperature_offset).speed_of_sound)
    return float(sound.min()), float(sound.max())


def check_flight_speed_of_sound(case: CaseFile) -> None:
    """With both ``flight.mach`` and ``flight.speed`` given, the speed of sound they imply
    (``speed / mach``, m/s) lies in the atmosphere's range on the case's day: a warning
    outside it (tolerance 1 % + 0.005 / mach), an error beyond a factor 2 outside it."""
    flight = case.flight
    if flight is None or flight.mach is None or flight.speed is None:
        return
    offset = 0.0 if case.atmosphere is None else case.atmosphere.temperature_offset
    low, high = speed_of_sound_range(offset)
    implied = flight.speed / flight.mach
    day = "" if offset == 0.0 else f" with [atmosphere] temperature_offset = {offset:g} K"
    band = (
        f"the U.S. Standard Atmosphere 1976{day} gives {low:.1f} .. {high:.1f} m/s over 0 .. 86 km"
    )
    what = (
        f"with flight.mach = {flight.mach:g} the implied speed of sound is {implied:.4g} m/s "
        f"(speed / mach); {band}"
    )
    if not low / _SOUND_IMPOSSIBLE <= implied <= high * _SOUND_IMPOSSIBLE:
        raise field_error(
            "flight.speed",
            flight.speed,
            f"{what}: no atmosphere gives it (is the speed in m/s?); give the speed in m/s, "
            "or flight.altitude (m) with one of the two",
        )
    tolerance = _SOUND_TOLERANCE + _MACH_ROUNDING / flight.mach
    if not low * (1.0 - tolerance) <= implied <= high * (1.0 + tolerance):
        field_warning(
            "flight.speed",
            flight.speed,
            f"{what}: Mach number and speed (m/s) do not match any altitude; the model "
            "uses both as given",
        )


#: A fin panel longer in span than this many body radii at its root is warned about:
#: beyond it the vehicle is no longer a slender body with fins (rocket and missile fins
#: span 1 to 4 radii) and the body-interference factors of NACA Report 1307 are near 1.
_SPAN_RADII = 10.0


def check_fin_spans(case: CaseFile) -> None:
    """A fin panel's span (m) is no longer than the body (an error: the vehicle would not be
    slender, and slender-body theory and the beam model assume it is), and, with a body
    outline, at most ``_SPAN_RADII`` body radii at its root (a warning)."""
    aero = case.aerodynamics
    if aero is None:
        return
    length = case.structure.station[-1] - case.structure.station[0]
    for i, fin in enumerate(aero.fin_set):
        path = f"aerodynamics.fin_set[{i}].span"
        if fin.span > length:
            raise field_error(
                path,
                fin.span,
                f"the panel spans more than the body is long ({length:g} m, structure.station): "
                "the vehicle is not a slender body with fins, which the slender-body "
                "aerodynamics and the beam model assume (is the span in m?)",
            )
        if aero.body is None:
            continue
        root = fin.root_leading_edge + 0.5 * fin.root_chord
        radius = float(np.interp(root, aero.body.station, aero.body.radius))
        if radius > 0.0 and fin.span > _SPAN_RADII * radius:
            field_warning(
                path,
                fin.span,
                f"{fin.span / radius:.3g} body radii (the radius at the root is {radius:g} m): "
                f"rocket and missile fins span 1 to 4; beyond {_SPAN_RADII:g} the vehicle is "
                "hardly a slender body with fins (is the span in m?)",
            )


def check_lift_sizes(case: CaseFile) -> None:
    """User normal-force slopes and control effectiveness are of a size the body can carry:
    ``|value| <= MAX_LIFT_SLOPE L^n`` with ``L`` the body's length (m) and ``n = 2`` for a
    slope (m^2/rad: a coefficient per rad times a lifting area, and no area exceeds
    ``L^2``), 3 for a roll effectiveness (m^3/rad: times an arm, at most ``L``), 1 for a
    slope per length (m^2/(m rad))."""
    aero = case.aerodynamics
    if aero is None:
        return
    length = case.structure.station[-1] - case.structure.station[0]

    def check(path: str, value: float, power: int, unit: str) -> None:
        bound = MAX_LIFT_SLOPE * length**power
        if abs(value) > bound:
            raise field_error(
                path,
                value,
                f"|value| above {bound:.6g} {unit}, {MAX_LIFT_SLOPE:g} per rad times the "
                f"body's length ({length:g} m) to the power {power}: no lifting surface of "
                "this body gives it (a unit slip?)",
            )

    for i, table in enumerate(aero.distributed):
        for k, value in enumerate(table.normal_force_slope_per_length):
            path = f"aerodynamics.distributed[{i}].normal_force_slope_per_length[{k}]"
            check(path, value, 1, "m^2/(m rad)")
    for i, point in enumerate(aero.point):
        check(f"aerodynamics.point[{i}].normal_force_slope", point.normal_force_slope, 2, "m^2/rad")
    for i, surface in enumerate(aero.control_surface):
        path = f"aerodynamics.control_surface[{i}].effectiveness"
        if any(channel != "roll" for channel in surface.channels):
            check(path, surface.effectiveness, 2, "m^2/rad")
        if "roll" in surface.channels:
            check(path, surface.effectiveness, 3, "m^3/rad (roll)")


def check_fin_methods(case: CaseFile) -> None:
    """Fin sets need the Mach number, and a panel method that applies at it."""

    aero = case.aerodynamics
    if aero is None or not aero.fin_set:
        return
    if case.flight is None:
        raise field_error(
            "flight", None, "fin sets need [flight] mach (and speed, m/s) for their panel lift"
        )
    offset = 0.0 if case.atmosphere is None else case.atmosphere.temperature_offset
    check_fins_at_mach(case, case.flight.to_flight(offset).mach, "flight")


def check_coupled_fin_range(case: CaseFile) -> None:
    """Warn when a coupled plate's ``[flight]`` Mach number is below 1.2: there its modes join
    the channel models by inertia and structure only (docs/fins.md, "Why on by default, and
    below Mach 1.2")."""
    import warnings

    from servoelastic.aero.ranges import SUPERSONIC_MIN_MACH
    from servoelastic.errors import CaseWarning

    aero = case.aerodynamics
    if aero is None or case.flight is None:
        return
    offset = 0.0 if case.atmosphere is None else case.atmosphere.temperature_offset
    mach = case.flight.to_flight(offset).mach
    if mach >= SUPERSONIC_MIN_MACH:
        return
    for i, fin in enumerate(aero.fin_set):
        if fin.plate is not None and fin.plate.coupled:
            warnings.warn(
                f"aerodynamics.fin_set[{i}].plate.coupled = true (the default): at flight.mach "
                f"= {mach:.4g} < {SUPERSONIC_MIN_MACH:g} the fin modes join the channel models "
                "by inertia and structure only (the coupled channels have no fin aerodynamics "
                "below Mach 1.2; the isolated fin analysis has its own); coupled = false keeps "
                "rigid fins in the channels",
                CaseWarning,
                stacklevel=2,
            )


def _forward_swept(case: CaseFile) -> list[tuple[int, FinSetSection, PanelGeometry]]:
    """The fin sets (index, spec, planform) with a forward-swept leading edge and no
    ``lift_slope`` of the user's: the only ones a Mach number can leave without a panel
    method."""
    from servoelastic.aero.fin_set import panel_geometry

    aero = case.aerodynamics
    if aero is None:
        return []
    out = []
    for i, fin in enumerate(aero.fin_set):
        if fin.lift_slope is not None:
            continue  # the user's slope; the centre of pressure falls back to planform
        geometry = panel_geometry(fin.to_fin_set())
        if geometry.leading_edge_slope < 0.0:
            out.append((i, fin, geometry))
    return out


def check_fins_at_mach(
    case: CaseFile,
    mach: float,
    where: str,
    swept: list[tuple[int, FinSetSection, PanelGeometry]] | None = None,
) -> None:
    """A panel method applies to every fin set at ``mach`` (``where`` names its source;
    ``swept``: :func:`_forward_swept` of the case, when already known)."""
    from servoelastic.aero.panel_supersonic import leading_edge_is_supersonic
    from servoelastic.aero.ranges import SUBSONIC_MAX_MACH, SUPERSONIC_MIN_MACH

    if case.aerodynamics is None or mach <= SUBSONIC_MAX_MACH:
        return
    supersonic = max(mach, SUPERSONIC_MIN_MACH)  # the transonic blend uses M = 1.2
    for i, fin, geometry in _forward_swept(case) if swept is None else swept:
        if not leading_edge_is_supersonic(geometry, supersonic):
            raise field_error(
                f"aerodynamics.fin_set[{i}].tip_leading_edge_offset",
                fin.tip_leading_edge_offset,
                f"forward-swept leading edge is subsonic at Mach {supersonic:g} ({where}): "
                "no panel method applies (give lift_slope, per rad on the panel area, to "
                "override)",
            )


def check_envelope_fins(case: CaseFile) -> None:
    """A panel method applies to the fins at every Mach number of the envelope."""
    section = case.analysis.envelope
    if section is None:
        return
    # the planforms once, not once per Mach; none forward-swept: every Mach has a method
    swept = _forward_swept(case)
    if not swept:
        return
    for i, mach in enumerate(section.mach_values()):
        check_fins_at_mach(case, mach, f"analysis.envelope.mach[{i}]", swept)


#: Checks needing other sections, run after validation (see ``case/checks.py``).


__all__ = [
    "check_aero_stations",
    "check_body_table",
    "check_envelope_fins",
    "check_fin_methods",
    "check_fin_spans",
    "check_fins_at_mach",
    "check_flight_speed_of_sound",
    "check_lift_sizes",
    "speed_of_sound_range",
]

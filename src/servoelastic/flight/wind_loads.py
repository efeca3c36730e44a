"""The q-alpha loads along the trajectory: ``[response.wind]`` flown through ``[trajectory]``.

Orchestration over :mod:`servoelastic.response.wind` (pure): at each analysed trajectory
point (the trajectory analysis's points, ``[trajectory] every``) the vehicle at that time's
Mach number, speed and propellant (:func:`~servoelastic.flight.history.vehicle_at`), its
modes, its aerodynamics about that time's CG and its load model, then the quasi-static loads
at that time's ``qbar`` and ``alpha_w = atan(w / V)`` with inertia relief
(:func:`~servoelastic.response.static.static_loads`, as ``servoelastic loads``), the fins
undeflected or, with ``trim = true``, at the deflection that balances the pitch moment
(:func:`~servoelastic.response.wind.trimmed_loads`). With
``gust = true`` the case's ``[[response.gust]]`` act on top at the time of largest
``|q alpha_w|`` (:func:`~servoelastic.analysis.response.analyse_response` at that point).
docs/loads.md, "Wind along the trajectory".
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from servoelastic.errors import CaseError
from servoelastic.flight.history import (
    Atmosphere,
    FlightHistory,
    analysed_indices,
    flight_history,
    vehicle_at,
)
from servoelastic.response.static import StaticLoads
from servoelastic.response.wind import (
    LINEAR_LIMIT_DEG,
    WindLoads,
    airspeed_ratio,
    flight_path_angle,
    gust_on_top,
    trimmed_loads,
    wind_angle_of_attack,
    wind_loads,
    wind_speed_at,
)
from servoelastic.vehicle import FloatArray, Vehicle
from servoelastic.vehicle.response import WindProfile

#: Above this relative change of the dynamic pressure by the wind (the air-relative speed's
#: against the trajectory's) a warning says it is not in the loads.
AIRSPEED_NOTE = 0.02

if TYPE_CHECKING:
    from servoelastic.structure.modes import ModalResult


def _times(values: FloatArray, limit: int = 4) -> str:
    shown = ", ".join(f"{v:g}" for v in values[:limit])
    return shown + (", ..." if values.size > limit else "") + " s"


def analyse_wind(vehicle: Vehicle, atmosphere: Atmosphere | None = None) -> WindLoads:
    """The quasi-steady wind loads at every analysed point of ``vehicle.trajectory``.

    Parameters
    ----------
    vehicle : Vehicle
        With ``[response.wind]``, ``[trajectory]``, ``[aerodynamics]`` and ``[flight]``.
    atmosphere : callable, optional
        ``altitude -> (density, speed of sound)``; the standard atmosphere by default.

    Returns
    -------
    WindLoads

    Raises
    ------
    CaseError
        A missing section, a staged vehicle, a numerical failure (named by its stage).
    """
    from threadpoolctl import threadpool_limits

    from servoelastic.case.guards import stage

    spec, trajectory = vehicle.response, vehicle.trajectory
    profile = None if spec is None else spec.wind
    if spec is None or profile is None:
        raise CaseError("response.wind: the case has no wind profile (docs/loads.md)")
    if trajectory is None:
        raise CaseError("response.wind: a wind profile needs a [trajectory] to fly through")
    if vehicle.aerodynamics is None or vehicle.flight is None:
        raise CaseError("aerodynamics: the wind loads need [aerodynamics] and [flight] sections")
    if vehicle.phases:
        raise CaseError(
            "response.wind: the wind loads of a staged vehicle ([[phase]]) are not computed "
            "yet; give the wind to a case per stage"
        )
    with stage("trajectory"):
        history = flight_history(vehicle, trajectory, atmosphere)
    kept = analysed_indices(history, trajectory.every)
    index = np.asarray(kept, dtype=int)
    time, altitude = history.time[index], history.altitude[index]
    speed, qbar = history.speed[index], history.dynamic_pressure[index]
    wind, outside = wind_speed_at(profile, altitude)
    warned: list[str] = []
    gamma = np.full(time.shape, 0.5 * np.pi)
    if profile.flight_path == "trajectory":
        gamma = _path_angles(history, index, warned)
    alpha = wind_angle_of_attack(wind, speed, gamma)
    warned += _condition_warnings(profile, time, outside, alpha, wind, speed, gamma)
    n = 0 if profile.rigid else vehicle.analysis.bending_modes
    with threadpool_limits(1):
        loads, cuts = _loads_along(vehicle, history, kept, n, alpha, warned)
    deflection = np.array([s.deflection for s in loads])
    large = np.abs(deflection) > math.radians(LINEAR_LIMIT_DEG)
    if large.any():
        warned.append(
            f"the trim deflection is above {LINEAR_LIMIT_DEG:g} deg at t = "
            f"{_times(time[large])}: the linear aerodynamics do not hold there"
        )
    if vehicle.propulsion is not None:
        warned.append(
            "propulsion: the thrust's lateral effects (follower force, beam-column moment "
            "P w) are not in these loads (docs/loads.md)"
        )
    capacity = None if vehicle.bending_capacity is None else vehicle.bending_capacity.at(cuts)
    result_loads = wind_loads(
        time,
        altitude,
        history.mach[index],
        speed,
        qbar,
        wind,
        gamma,
        loads,
        capacity,
        n,
        profile.trim,
        profile.flight_path,
        tuple(dict.fromkeys(warned)),
    )
    if not profile.gust:
        return result_loads
    return _with_gusts(vehicle, result_loads, history, kept)


def _condition_warnings(
    profile: WindProfile,
    time: FloatArray,
    outside: NDArray[np.bool_],
    alpha: FloatArray,
    wind: FloatArray,
    speed: FloatArray,
    gamma: FloatArray,
) -> list[str]:
    """The profile left (held end values), the air-relative dynamic pressure off by more
    than :data:`AIRSPEED_NOTE`, ``|alpha_w|`` beyond the linear aerodynamics."""
    warned = []
    if outside.any():
        warned.append(
            f"the trajectory leaves the wind profile ({profile.altitude[0]:g} .. "
            f"{profile.altitude[-1]:g} m) at {int(outside.sum())} of {outside.size} points "
            f"(t = {_times(time[outside])}): the end wind speeds are held there"
        )
    change = airspeed_ratio(wind, speed, gamma) - 1.0
    if np.abs(change).max() > AIRSPEED_NOTE:
        worst = int(np.argmax(np.abs(change)))
        warned.append(
            f"the wind changes the air-relative dynamic pressure by up to "
            f"{100 * change[worst]:+.3g} % (t = {time[worst]:g} s): the trajectory's dynamic "
            "pressure and Mach number are used"
        )
    steep = np.abs(alpha) > math.radians(LINEAR_LIMIT_DEG)
    if steep.any():
        warned.append(
            f"|alpha_w| above {LINEAR_LIMIT_DEG:g} deg at t = {_times(time[steep])}: the "
            "linear aerodynamics do not hold there (the loads are linear in alpha)"
        )
    return warned


def _loads_along(
    vehicle: Vehicle,
    history: FlightHistory,
    kept: list[int],
    bending_modes: int,
    alpha: FloatArray,
    warned: list[str],
) -> tuple[list[StaticLoads], FloatArray]:
    """The static loads at each analysed point ``kept[k]`` at its dynamic pressure and
    ``alpha[k]``, and the cuts; warnings appended to ``warned``."""
    from servoelastic.case.guards import stage
    from servoelastic.response.load_model import default_stations
    from servoelastic.structure.modes import free_free_modes

    spec = vehicle.response
    assert spec is not None and spec.wind is not None
    profile = spec.wind
    loads: list[StaticLoads] = []
    solved: dict[float, ModalResult] = {}  # by propellant fraction (the modes' only input)
    cuts = None
    for k, i in enumerate(kept):
        point = _vehicle_at_point(vehicle, history, i)
        fraction = float(history.propellant_fraction[i])
        if fraction not in solved:  # the coast's points share the burnt-out modes
            with stage("modes"):
                solved[fraction] = free_free_modes(point.structure, bending_modes)
        modes = solved[fraction]
        if cuts is None:
            cuts = default_stations(modes, spec.station_count)
            cuts = cuts if spec.stations is None else spec.stations
        qbar, t = float(history.dynamic_pressure[i]), float(history.time[i])
        try:
            result, found = _point_loads(
                point, modes, cuts, qbar, float(alpha[k]), profile.rigid, profile.trim
            )
        except ValueError as exc:
            raise CaseError(f"response.wind: at t = {t:g} s, {exc}") from None
        warned += [f"aerodynamic validity: {w}" for w in found]
        divergence = result.restrained_divergence_dynamic_pressure
        if divergence is not None and qbar >= divergence:
            warned.append(
                f"t = {t:g} s: dynamic pressure {qbar:g} Pa is above the restrained elastic "
                f"divergence {divergence:g} Pa: the static equilibrium is unstable"
            )
        loads.append(result)
    assert cuts is not None  # a trajectory has a point in flight (case/trajectory.py)
    return loads, cuts


def _vehicle_at_point(vehicle: Vehicle, history: FlightHistory, i: int) -> Vehicle:
    # the vehicle as it flies at the trajectory's point i (its Mach, speed, burn, thrust)
    return vehicle_at(
        vehicle,
        history.mach[i],
        history.speed[i],
        history.propellant_fraction[i],
        None if history.thrust is None else float(history.thrust[i]),
    )


def _path_angles(history: FlightHistory, index: NDArray[np.intp], warned: list[str]) -> FloatArray:
    """The flight path angle (rad) at the analysed points ``index`` from the whole history's
    climb rate, with a warning (appended to ``warned``) where the climb rate exceeds the
    speed and the path is clipped to the vertical."""
    gamma = flight_path_angle(history.time, history.altitude, history.speed)[index]
    climb = np.gradient(history.altitude, history.time)[index]
    fast = np.abs(climb) > history.speed[index]
    if fast.any():
        warned.append(
            f"flight path: the climb rate is above the speed at {int(fast.sum())} of "
            f"{fast.size} points (t = {_times(history.time[index][fast])}): clipped to a "
            "vertical path there"
        )
    return gamma


def _point_loads(
    point: Vehicle,
    modes: ModalResult,
    cuts: FloatArray,
    dynamic_pressure: float,
    angle_of_attack: float,
    rigid: bool,
    trim: bool,
) -> tuple[StaticLoads, tuple[str, ...]]:
    """The quasi-static loads of ``point`` (a vehicle at one flight point) at
    ``dynamic_pressure`` (Pa) and ``angle_of_attack`` (rad), fins undeflected or trimmed,
    and the aerodynamic validity warnings; ValueError from a singular static problem."""
    from servoelastic.aero.model import aerodynamics
    from servoelastic.aero.ranges import aerodynamics_with_warnings
    from servoelastic.case.guards import stage
    from servoelastic.response.load_model import load_model
    from servoelastic.response.static import static_loads

    parts, flight = point.aerodynamics, point.flight
    assert parts is not None and flight is not None
    with stage("aerodynamics"):
        aero, found = aerodynamics_with_warnings(
            lambda: aerodynamics(parts, flight, modes.cg_station)
        )
    with stage("loads"):
        model = load_model(point.structure, modes, aero, cuts)
    # a singular static problem is a ValueError naming the dynamic pressure: the caller
    # adds the time
    if trim:
        loads = trimmed_loads(model, modes, dynamic_pressure, angle_of_attack, rigid)
    else:
        loads = static_loads(model, modes, dynamic_pressure, angle_of_attack, 0.0, rigid)
    return loads, tuple(found)


def _with_gusts(
    vehicle: Vehicle, wind: WindLoads, history: FlightHistory, kept: list[int]
) -> WindLoads:
    """``wind`` with the case's gusts applied on top at its largest ``|q alpha_w|``."""
    from servoelastic.analysis.response import analyse_response
    from servoelastic.response.events import input_at, input_windows

    assert vehicle.response is not None
    k = wind.max_q_alpha_index
    i = kept[k]
    point = _vehicle_at_point(vehicle, history, i)
    only_gusts = replace(vehicle.response, commands=(), turbulence=None, wind=None)
    point = replace(point, response=replace(only_gusts, stations=wind.stations))
    qbar = float(wind.dynamic_pressure[k])
    response = analyse_response(point, dynamic_pressure=qbar)
    env = response.moment_envelope
    gust = gust_on_top(wind, env.maximum, env.minimum, qbar, float(wind.speed[k]))
    # each station's peak named by the gust in progress then (the verdict's reason)
    when = np.where(
        np.abs(gust.maximum) >= np.abs(gust.minimum), env.time_of_maximum, env.time_of_minimum
    )
    events = response.events
    windows = input_windows(events.gusts, (), events.speed, response.body_length)
    gust = replace(gust, event_of_peak=tuple(input_at(windows, float(t)) for t in when))
    notes = [f"gust on top at t = {gust.time:g} s: {w}" for w in response.warnings]
    if wind.rigid:
        notes.append(
            f"gust on top at t = {gust.time:g} s: the gust response is flexible "
            f"({response.bending_modes} bending modes) although the wind's loads are rigid"
        )
    return replace(wind, gust=gust, warnings=wind.warnings + tuple(notes))


__all__ = ["analyse_wind"]

"""The case's time responses and loads (``[response]`` gusts and commands) at one dynamic
pressure: what ``servoelastic response`` and ``run``'s "Response and loads" section show.

Public API: ``response_dynamic_pressure(vehicle) -> float``, ``analyse_response(vehicle,
dynamic_pressure=None) -> ResponseAnalysis``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from servoelastic.errors import CaseError, field_error

if TYPE_CHECKING:
    from servoelastic.aero.result import AeroResult
    from servoelastic.model.channel import ChannelModel
    from servoelastic.response.events import EventResponse
    from servoelastic.response.load_model import LoadModel
    from servoelastic.response.peaks import LoadEnvelope
    from servoelastic.response.statespace import ResponseSystem
    from servoelastic.response.turbulence import TurbulenceResponse
    from servoelastic.structure.modes import ModalResult
    from servoelastic.vehicle import FloatArray, Vehicle


#: The warning of a roll response (docs/loads.md, "Yaw and roll commands").
NO_ROLL_LOADS = (
    "a roll command does not bend the body: no bending loads (the shear and moment are "
    "zero), and the torsion moment along the body is not modelled"
)


@dataclass(frozen=True)
class ResponseAnalysis:
    """The response to the case's events and what it means for the structure.

    Attributes
    ----------
    events : EventResponse
        Time histories and loads (``response/events.py``).
    bending_modes : int
        Bending modes in the model.
    moment_envelope, shear_envelope : LoadEnvelope
        Largest and smallest moment (N m) and shear (N) over time at each station.
    bending_capacity : ndarray or None
        The allowable moment at the stations, N m.
    bending_utilisation, margin_of_safety : ndarray or None
        ``max_t |M| / capacity`` and ``capacity / max_t |M| - 1`` at each station.
    mass, cg_station : float
        kg, m.
    warnings : tuple of str
    body_length : float
        m, nose tip to tail end (the gusts' transit along the body).
    channel : str
        The loop the inputs drive: ``"pitch"``, ``"yaw"`` (the yaw plane's loads) or
        ``"roll"`` (no bending loads: :data:`NO_ROLL_LOADS`).
    """

    events: EventResponse
    bending_modes: int
    moment_envelope: LoadEnvelope
    shear_envelope: LoadEnvelope
    bending_capacity: FloatArray | None
    bending_utilisation: FloatArray | None
    margin_of_safety: FloatArray | None
    mass: float
    cg_station: float
    warnings: tuple[str, ...]
    body_length: float = 0.0
    channel: str = "pitch"


def response_dynamic_pressure(vehicle: Vehicle) -> float:
    """Pa: ``[response] dynamic_pressure``, else the operating one (``[requirements]``), else
    the flight's (``[flight]`` by altitude)."""
    spec = vehicle.response
    if spec is not None and spec.dynamic_pressure is not None:
        return spec.dynamic_pressure
    if vehicle.requirements is not None:
        return vehicle.requirements.operating_dynamic_pressure
    if vehicle.flight is not None and vehicle.flight.dynamic_pressure is not None:
        return vehicle.flight.dynamic_pressure
    raise field_error(
        "response.dynamic_pressure",
        None,
        "the case has no operating dynamic pressure ([requirements] "
        "operating_dynamic_pressure or [flight] altitude); give it (Pa)",
    )


def response_channel(vehicle: Vehicle) -> str:
    """The one loop the case's inputs drive: ``"pitch"`` (gusts and pitch commands),
    ``"yaw"`` or ``"roll"`` (commands on those loops only); a :class:`CaseError` naming
    the command when the inputs mix planes or its loop is missing."""
    assert vehicle.response is not None
    spec = vehicle.response
    channel = "pitch" if spec.gusts or not spec.commands else spec.commands[0].channel
    for i, c in enumerate(spec.commands):
        if c.channel != channel:
            first = "the gusts (pitch plane)" if spec.gusts else f"command[0] ({channel})"
            raise field_error(
                f"response.command[{i}].channel",
                c.channel,
                f"one loop per response: {first} and a {c.channel} command do not share a "
                "response (the planes do not couple); run them one at a time with --set",
            )
        if c.channel not in vehicle.control:
            raise field_error(
                f"response.command[{i}].channel",
                c.channel,
                f"the case has no [control.{c.channel}] loop to command",
            )
    return channel


@dataclass(frozen=True)
class PitchSetup:
    """What a pitch response needs: the modes, the channel, its load model and loop rows."""

    modes: ModalResult
    channel: ChannelModel
    model: LoadModel
    sensor_row: FloatArray | None
    actuator_output: FloatArray | None


def pitch_setup(vehicle: Vehicle, channel_name: str = "pitch") -> PitchSetup:
    """The pitch channel (``analysis.bending_modes``, the ``[control.pitch]`` loop) and its
    load model cut at ``[response] stations`` (default 41), each stage in its guard.

    ``channel_name = "yaw"``: the yaw channel (the pitch equations mirrored, the
    ``[control.yaw]`` loop) with the yaw control inputs' loads; ``"roll"``: the roll loop
    with ``analysis.torsion_modes`` (its loop rows from ``response/roll.py``)."""
    from servoelastic.aero.model import aerodynamics
    from servoelastic.case.guards import stage
    from servoelastic.model.build import channel_model
    from servoelastic.response.gust import loop_outputs
    from servoelastic.response.load_model import default_stations, load_model
    from servoelastic.structure.modes import free_free_modes
    from servoelastic.vehicle.response import DEFAULT_LOAD_STATIONS

    if vehicle.aerodynamics is None or vehicle.flight is None:
        raise CaseError("aerodynamics: the responses need [aerodynamics] and [flight] sections")
    spec = vehicle.response
    torsion = vehicle.analysis.torsion_modes if channel_name == "roll" else 0
    with stage("modes"):
        modes = free_free_modes(vehicle.structure, vehicle.analysis.bending_modes, torsion)
    with stage("aerodynamics"):
        aero = aerodynamics(vehicle.aerodynamics, vehicle.flight, modes.cg_station)
    with stage("model"):
        channel = channel_model(vehicle, modes, aero, channel_name)
        if spec is not None and spec.stations is not None:
            cuts = spec.stations
        else:
            count = DEFAULT_LOAD_STATIONS if spec is None else spec.station_count
            cuts = default_stations(modes, count)
        plane = "yaw" if channel_name == "yaw" else "pitch"
        model = load_model(vehicle.structure, modes, aero, cuts, channel=plane)
        sensor = actuator = None
        if channel.loop is not None and channel_name == "roll":
            sensor, actuator = _roll_rows(vehicle, modes, aero, channel)
        elif channel.loop is not None:
            sensor, actuator = loop_outputs(channel, modes, vehicle.control[channel_name])
    return PitchSetup(modes, channel, model, sensor, actuator)


def _roll_rows(
    vehicle: Vehicle, modes: ModalResult, aero: AeroResult, channel: ChannelModel
) -> tuple[FloatArray, FloatArray]:
    # the roll airframe as model/roll.py builds it (with the flexible fins' patterns)
    from servoelastic.model.fin_channels import couple_roll, flexible_fins
    from servoelastic.model.roll import roll_airframe
    from servoelastic.response.roll import roll_outputs

    assert vehicle.flight is not None
    loop = vehicle.control["roll"]
    airframe = roll_airframe(modes, aero, vehicle.flight.speed, loop.sensor_station)
    fins = flexible_fins(vehicle)
    if fins:
        airframe = couple_roll(airframe, modes, fins, vehicle.flight.mach)
    return roll_outputs(channel, airframe, loop)


def response_statespace(vehicle: Vehicle, dynamic_pressure: float) -> ResponseSystem:
    """The pitch channel's response model at ``dynamic_pressure`` (Pa): uniform gust and
    reference in, loop signals and loads out (``response/statespace.py``)."""
    from servoelastic.case.guards import stage
    from servoelastic.response.statespace import response_system

    setup = pitch_setup(vehicle)
    with stage("model"):
        return response_system(
            setup.channel,
            setup.model,
            setup.modes,
            dynamic_pressure,
            setup.sensor_row,
            setup.actuator_output,
        )


def analyse_response(vehicle: Vehicle, dynamic_pressure: float | None = None) -> ResponseAnalysis:
    """The pitch channel's response to the case's gusts and commands, with the loads.

    Parameters
    ----------
    vehicle : Vehicle
        With ``[response]`` holding a gust or a command, ``[aerodynamics]`` and ``[flight]``.
    dynamic_pressure : float, optional
        Pa; default :func:`response_dynamic_pressure`.

    Raises
    ------
    CaseError
        A missing section or input, a non-pitch command, too many time samples, a
        numerical failure (named by its stage).
    """
    from servoelastic.case.guards import stage
    from servoelastic.response.events import event_response
    from servoelastic.response.peaks import load_envelope
    from servoelastic.response.static import bending_margins

    spec = vehicle.response
    if spec is None or (not spec.gusts and not spec.commands):
        raise CaseError(
            "response: the case has no [[response.gust]] or [[response.command]] to respond "
            "to (docs/loads.md)"
        )
    channel = response_channel(vehicle)
    qbar = response_dynamic_pressure(vehicle) if dynamic_pressure is None else dynamic_pressure
    setup = pitch_setup(vehicle, channel)
    with stage("model"):
        events = event_response(
            setup.channel,
            setup.model,
            setup.modes,
            qbar,
            spec.gusts,
            spec.commands,
            setup.sensor_row,
            setup.actuator_output,
            spec.time_step,
            spec.duration,
        )
    modes = setup.modes
    r = events.response
    moment_env = load_envelope(r.bending_moment, r.time)
    shear_env = load_envelope(r.shear_force, r.time)
    warnings: list[str] = []
    if events.unstable:
        warnings.append(
            f"the closed {channel} loop is unstable at {qbar:g} Pa: the response grows without "
            "bound and its loads are those of the time window only"
        )
    steps = [c for c in spec.commands if c.kind == "step"]
    if events.neutral and steps:
        warnings.append(
            f"the closed {channel} loop has a root at the origin (an integrator): a step command "
            "need not settle, its response may ramp through the whole time window"
        )
    if vehicle.propulsion is not None:
        warnings.append(
            "propulsion: the thrust's lateral effects (follower force, beam-column moment "
            "P w) are not in these loads (docs/loads.md)"
        )
    if channel == "roll":
        warnings.append(NO_ROLL_LOADS)
    capacity = utilisation = margin = None
    if vehicle.bending_capacity is not None and channel != "roll":
        capacity = vehicle.bending_capacity.at(r.stations)
        utilisation, margin = bending_margins(moment_env.magnitude, capacity)
    return ResponseAnalysis(
        events=events,
        bending_modes=modes.n_bending,
        moment_envelope=moment_env,
        shear_envelope=shear_env,
        bending_capacity=capacity,
        bending_utilisation=utilisation,
        margin_of_safety=margin,
        mass=modes.mass,
        cg_station=modes.cg_station,
        warnings=tuple(warnings),
        body_length=modes.last_station - modes.first_station,
        channel=channel,
    )


@dataclass(frozen=True)
class TurbulenceAnalysis:
    """The pitch channel in the case's ``[response.turbulence]`` (docs/loads.md).

    Attributes
    ----------
    response : TurbulenceResponse
        PSDs, rms values and zero up-crossing rates of every output.
    dynamic_pressure, speed : float
        Pa, m/s.
    bending_modes : int
    bending_capacity : ndarray or None
        N m at the stations.
    capacity_exceedance_rate : ndarray or None
        Expected up-crossings of ``+capacity`` per second at each station (Rice).
    level_exceedance_rate : ndarray or None
        The same for ``[response.turbulence] bending_moment_level``.
    """

    response: TurbulenceResponse
    dynamic_pressure: float
    speed: float
    bending_modes: int
    bending_capacity: FloatArray | None
    capacity_exceedance_rate: FloatArray | None
    level_exceedance_rate: FloatArray | None


def analyse_turbulence(
    vehicle: Vehicle, dynamic_pressure: float | None = None
) -> TurbulenceAnalysis | None:
    """The case's turbulence response (None without ``[response.turbulence]``)."""
    import numpy as np

    from servoelastic.case.guards import stage
    from servoelastic.response.turbulence import exceedance_rate, turbulence_response

    spec = vehicle.response
    if spec is None or spec.turbulence is None:
        return None
    qbar = response_dynamic_pressure(vehicle) if dynamic_pressure is None else dynamic_pressure
    setup = pitch_setup(vehicle)
    with stage("model"):
        result = turbulence_response(
            setup.channel,
            setup.model,
            setup.modes,
            qbar,
            spec.turbulence,
            setup.sensor_row,
            setup.actuator_output,
        )
    rows = result.series("bending_moment")
    rms, n0 = result.rms[rows], result.zero_crossing_rate[rows]
    capacity = capacity_rate = level_rate = None
    if vehicle.bending_capacity is not None:
        capacity = vehicle.bending_capacity.at(result.stations)
        capacity_rate = np.array(
            [exceedance_rate(rms[j : j + 1], n0[j : j + 1], c)[0] for j, c in enumerate(capacity)]
        )
    if spec.turbulence.bending_moment_level is not None:
        level_rate = exceedance_rate(rms, n0, spec.turbulence.bending_moment_level)
    return TurbulenceAnalysis(
        response=result,
        dynamic_pressure=qbar,
        speed=setup.channel.speed,
        bending_modes=setup.modes.n_bending,
        bending_capacity=capacity,
        capacity_exceedance_rate=capacity_rate,
        level_exceedance_rate=level_rate,
    )


__all__ = [
    "NO_ROLL_LOADS",
    "PitchSetup",
    "ResponseAnalysis",
    "TurbulenceAnalysis",
    "analyse_response",
    "analyse_turbulence",
    "pitch_setup",
    "response_channel",
    "response_dynamic_pressure",
    "response_statespace",
]

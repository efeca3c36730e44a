"""All the channel models of one vehicle: pitch, yaw (the pitch plane mirrored), roll."""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

from servoelastic.aero.result import AeroResult
from servoelastic.model.channel import ChannelModel, yaw_state_name
from servoelastic.model.pitch import build_pitch_model
from servoelastic.model.roll import build_roll_model
from servoelastic.structure.modes import ModalResult
from servoelastic.vehicle import ControlLoop, Flight, FloatArray, Vehicle

if TYPE_CHECKING:
    from servoelastic.model.fin_channels import FlexibleFin
    from servoelastic.propulsion.modal import ThrustTerms


#: Pitch state name -> yaw state name (the mirrored plane: beta = v/u, r, eta_i).
def build_yaw_model(
    modes: ModalResult,
    aero: AeroResult | None,
    flight: Flight,
    loop: ControlLoop | None = None,
    thrust: ThrustTerms | None = None,
    fins: tuple[FlexibleFin, ...] = (),
    aero_matrix: FloatArray | None = None,
) -> ChannelModel:
    """The yaw plane: for a non-spinning symmetric vehicle the pitch equations with
    ``beta, r, eta_i`` (docs/theory.md, "Yaw equals pitch"), driven by the yaw control inputs and
    loop; flexible ``fins`` join it with their yaw patterns (the pitch patterns turned).

    Returns
    -------
    ChannelModel
        ``channel="yaw"``, ``mirrored_from="pitch"``.
    """
    model = build_pitch_model(
        modes, aero, flight, loop, "yaw", thrust=thrust, fins=fins, aero_matrix=aero_matrix
    )
    return replace(
        model,
        channel="yaw",
        state_names=tuple(yaw_state_name(n) for n in model.state_names),
        mirrored_from="pitch",
    )


def roll_applicable(vehicle: Vehicle, modes: ModalResult) -> bool:
    """Roll is built when torsion modes are asked for or there is a roll loop."""
    return modes.n_torsion > 0 or vehicle.analysis.torsion_modes > 0 or "roll" in vehicle.control


def channel_models(
    vehicle: Vehicle, modes: ModalResult, aero: AeroResult | None
) -> dict[str, ChannelModel]:
    """Every applicable channel model of ``vehicle``.

    Pitch and yaw need a flight condition (``vehicle.flight``); they are built with any
    number of bending modes (0 is the rigid limit). Roll is built when the analysis asks for
    torsion modes or a roll loop is given; it needs a positive roll inertia.

    Parameters
    ----------
    vehicle : Vehicle
        Loops come from ``vehicle.control`` (``{}`` or disabled: open airframes); the case
        loader already copies the pitch loop to yaw unless ``[control.yaw]`` is given.
    modes : ModalResult
    aero : AeroResult or None
        Per unit dynamic pressure about ``modes.cg_station``.

    Returns
    -------
    dict
        ``{"pitch": ..., "yaw": ..., "roll": ...}`` (only the applicable ones, in that order);
        with a non-zero ``flight.roll_rate`` one coupled ``"pitch_yaw"`` replaces pitch and yaw.

    Raises
    ------
    ValueError
        No flight condition, a roll channel without roll inertia, a biproper actuator.
    """
    spinning = vehicle.flight is not None and vehicle.flight.roll_rate != 0.0
    channels = ["pitch_yaw"] if spinning else ["pitch", "yaw"]
    if roll_applicable(vehicle, modes):
        channels.append("roll")
    return {name: channel_model(vehicle, modes, aero, name) for name in channels}


def _build_pitch_yaw(
    modes: ModalResult,
    aero: AeroResult | None,
    flight: Flight,
    loops: dict[str, ControlLoop],
    broken: str,
    fins: tuple[FlexibleFin, ...] = (),
) -> ChannelModel:
    from servoelastic.model.pitch_yaw import build_pitch_yaw_model

    return build_pitch_yaw_model(modes, aero, flight, loops, broken, fins=fins)


def channel_model(
    vehicle: Vehicle,
    modes: ModalResult,
    aero: AeroResult | None,
    channel: str,
    aero_matrix: FloatArray | None = None,
) -> ChannelModel:
    """One channel's model (:func:`_channel_model`); an indefinite coupled mass matrix is
    refused in one line that gives the plates' rigid inertia to add to the tables.
    ``aero_matrix`` as for :func:`_channel_model`."""
    from servoelastic.model.fin_coupling import IndefiniteFinMass

    try:
        return _channel_model(vehicle, modes, aero, channel, aero_matrix)
    except IndefiniteFinMass as error:
        from servoelastic.model.fin_mass import missing_plates

        hint = missing_plates(vehicle, error.index)
        raise ValueError(f"{error.head}{hint}{error.advice}") from None


def _channel_model(
    vehicle: Vehicle,
    modes: ModalResult,
    aero: AeroResult | None,
    channel: str,
    aero_matrix: FloatArray | None = None,
) -> ChannelModel:
    """One channel's model (``"pitch"``, ``"yaw"``, ``"roll"`` or ``"pitch_yaw"``, whose
    model carries the break of the ``analysis.gain_sweep`` loop, else of the pitch loop,
    with the other loop closed) with the case's loop. ``aero_matrix``: for pitch and yaw,
    ``pitch_aero_matrix(modes, aero, vehicle.flight.speed)`` if already computed.

    Raises
    ------
    ValueError
        No flight condition, a roll channel without roll inertia, a biproper actuator.
    """
    if vehicle.flight is None:
        raise ValueError("flight: the linear model needs a flight condition ([flight] speed)")
    from servoelastic.model.fin_channels import flexible_fins

    fins = flexible_fins(vehicle)
    if channel == "pitch_yaw":
        if vehicle.propulsion is not None:
            raise ValueError(
                "propulsion: thrust on a spinning vehicle (flight.roll_rate != 0) is not "
                "modelled: give either [propulsion] or a roll rate"
            )
        sweep = vehicle.analysis.gain_sweep
        broken = sweep.channel if sweep is not None and sweep.channel == "yaw" else "pitch"
        return _build_pitch_yaw(
            modes, aero, vehicle.flight, dict(vehicle.control), broken, fins=fins
        )
    loop = vehicle.control.get(channel)
    if channel == "roll":
        return build_roll_model(modes, aero, vehicle.flight, loop, fins=fins)
    builder = build_pitch_model if channel == "pitch" else build_yaw_model
    thrust = None
    if vehicle.propulsion is not None:  # the thrust loads and steers the pitch/yaw plane
        from servoelastic.propulsion.modal import thrust_terms

        thrust = thrust_terms(vehicle.structure, vehicle.propulsion, modes, channel)
    return builder(
        modes, aero, vehicle.flight, loop, thrust=thrust, fins=fins, aero_matrix=aero_matrix
    )


__all__ = [
    "build_yaw_model",
    "channel_model",
    "channel_models",
    "roll_applicable",
    "yaw_state_name",
]

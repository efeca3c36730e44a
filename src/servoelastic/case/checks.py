"""Checks across sections, run after the schema validates (each raises CaseError).

Each check is a function of the validated :class:`~servoelastic.case.schema.CaseFile`;
the order of ``CROSS_CHECKS`` is the order users see the errors in.
"""

from __future__ import annotations

from collections.abc import Callable

from servoelastic.case.checks_aero import (
    check_aero_stations,
    check_body_table,
    check_coupled_fin_range,
    check_envelope_fins,
    check_fin_methods,
    check_fin_spans,
    check_flight_speed_of_sound,
    check_lift_sizes,
)
from servoelastic.case.control import LoopSection
from servoelastic.case.phase_checks import check_phases
from servoelastic.case.schema import CaseFile
from servoelastic.case.stations import body_span, check_on_body
from servoelastic.errors import CaseError, field_error
from servoelastic.vehicle import Trajectory


def check_torsion_data(case: CaseFile) -> None:
    """Torsion modes need GJ and roll inertia per length."""
    if case.analysis.torsion_modes > 0 and case.structure.torsional_stiffness is None:
        raise field_error(
            "analysis.torsion_modes",
            case.analysis.torsion_modes,
            "torsion modes need structure.torsional_stiffness (N m^2) and "
            "structure.roll_inertia_per_length (kg m)",
        )


def check_mode_counts(case: CaseFile) -> None:
    """The mesh must hold the elastic modes asked for: 2 per element in bending (two dofs
    per node less heave and pitch) and in torsion (quadratic elements, less roll)."""
    from servoelastic.structure.fem import DEFAULT_ELEMENTS

    given = case.structure.elements
    elements = DEFAULT_ELEMENTS if given is None else given
    mesh = "the default mesh" if given is None else f"structure.elements = {given}"
    for key, per_element in (("bending_modes", 2), ("torsion_modes", 2)):
        count = getattr(case.analysis, key)
        if count > per_element * elements:
            raise field_error(
                f"analysis.{key}",
                count,
                f"{mesh} holds at most {per_element * elements} elastic {key.split('_')[0]} "
                "modes; ask for fewer modes or more elements",
            )


#: Checks needing other sections, run after validation (see ``case/checks.py``);
#: each takes the validated case and raises ``CaseError`` naming the field.


def check_propellant(case: CaseFile) -> None:
    """Grains lie on the body; ``propellant_fraction`` needs a grain; a trajectory with a
    grain needs a mass history or a burn time."""
    first, last = case.structure.station[0], case.structure.station[-1]
    for i, grain in enumerate(case.structure.propellant):
        for key in ("start", "end"):
            value = getattr(grain, key)
            if not first <= value <= last:
                raise field_error(
                    f"structure.propellant[{i}].{key}",
                    value,
                    f"station lies off the body (structure.station spans {first!r} .. {last!r} m)",
                )
    flight = case.flight
    if flight is not None and flight.propellant_fraction != 1.0 and not case.structure.propellant:
        raise field_error(
            "flight.propellant_fraction",
            flight.propellant_fraction,
            "the case has no [[structure.propellant]] grain",
        )
    trajectory = case.trajectory
    if trajectory is None or not case.structure.propellant:
        return
    has_mass = trajectory.mass is not None or (
        trajectory.columns is not None and trajectory.columns.mass is not None
    )
    if trajectory.file is None and not has_mass and trajectory.burn_time is None:
        raise CaseError(
            "trajectory: the vehicle has propellant: give mass = [...] (kg) or burn_time (s)"
        )


def gimbal_channels(case: CaseFile) -> set[str]:
    """Channels a gimbal of ``[propulsion]`` steers."""
    if case.propulsion is None:
        return set()
    return {ch for g in case.propulsion.gimbal for ch in g.channels}


def check_propulsion(case: CaseFile) -> None:
    """The nozzle and gimbals sit on the body; a gimbal needs thrust to steer with."""

    section = case.propulsion
    if section is None:
        return
    if section.curve is not None and section.time is None and case.trajectory is None:
        raise CaseError(
            "propulsion.time: required with a thrust curve and no [trajectory]: the time (s) "
            "of the analysed flight condition"
        )
    if section.nozzle_station is not None:
        check_on_body("propulsion.nozzle_station", section.nozzle_station, case)
    for i, gimbal in enumerate(section.gimbal):
        if gimbal.station is not None:
            check_on_body(f"propulsion.gimbal[{i}].station", gimbal.station, case)
    if section.gimbal:
        thrust = section.to_propulsion(case.structure.station[-1]).thrust
        if not thrust > 0.0:
            raise field_error(
                "propulsion.gimbal",
                [g.channels for g in section.gimbal],
                f"a gimbal steers with the thrust, which is {thrust!r} N here: give a "
                "positive propulsion.thrust (or a curve time within the burn)",
            )


def _given_loops(case: CaseFile) -> dict[str, tuple[LoopSection, str]]:
    """Enabled loops by channel with the path users wrote them under."""
    control = case.control
    if control is None or not control.enabled:
        return {}
    loops: dict[str, tuple[LoopSection, str]] = {}
    for channel in ("pitch", "yaw", "roll"):
        section: LoopSection | None = getattr(control, channel)
        path = f"control.{channel}"
        if channel == "yaw" and section is None and control.pitch is not None:
            section, path = control.pitch, "control.pitch"
        if section is not None and section.enabled:
            loops[channel] = (section, path)
    return loops


def check_sensor_stations(case: CaseFile) -> None:
    """Each loop's rate gyro sits on the body."""

    for section, path in _given_loops(case).values():
        if section.sensor_station is not None:
            check_on_body(f"{path}.sensor_station", section.sensor_station, case)


def actuated_channels(case: CaseFile) -> set[str]:
    """Channels some fin set or control surface of ``[aerodynamics]`` deflects for."""

    aero = case.aerodynamics
    channels: set[str] = gimbal_channels(case)
    if aero is None:
        return channels
    channels |= {ch for fin in aero.fin_set for ch in fin.control}
    channels |= {ch for surface in aero.control_surface for ch in surface.channels}
    return channels


def check_actuated(case: CaseFile) -> None:
    """A loop needs a control input in its channel (a fin set's ``control`` list or a
    ``control_surface`` with that channel)."""

    actuated = actuated_channels(case)
    where = "aerodynamics.fin_set[].control and aerodynamics.control_surface[].channels list " + (
        f"only {sorted(actuated)!r}" if actuated else "no channel"
    )
    for channel, (_, path) in _given_loops(case).items():
        if channel in actuated:
            continue
        if path != f"control.{channel}":  # yaw copied from pitch by symmetry
            raise CaseError(
                f"control.{channel}: the pitch loop is copied to {channel} by symmetry (no "
                f"control.{channel} section given), but the vehicle cannot actuate {channel}: "
                f"{where}; add {channel!r} there or set control.{channel}.enabled = false"
            )
        raise CaseError(
            f"control.{channel}: a {channel} loop is given but the vehicle cannot actuate "
            f"{channel}: {where}; add {channel!r} there or remove the control.{channel} section"
        )


def check_roll_inertia(case: CaseFile) -> None:
    """A roll loop needs roll inertia data."""

    if "roll" not in _given_loops(case):
        return
    structure = case.structure
    has_distributed = structure.roll_inertia_per_length is not None
    has_points = any(pm.roll_inertia > 0.0 for pm in structure.point_mass)
    if not (has_distributed or has_points):
        raise CaseError(
            "control.roll: the roll loop needs the roll inertia: give "
            "structure.roll_inertia_per_length (kg m) or a point-mass roll_inertia (kg m^2)"
        )


#: Checks needing other sections, run after validation (see ``case/checks.py``);
#: each takes the validated case and raises ``CaseError`` naming the field.


def check_operating_point(case: CaseFile) -> None:
    """Without ``operating_dynamic_pressure``, the flight's altitude gives it, and the
    limit dynamic pressure must not lie below it."""

    section = case.requirements
    if section is None or section.operating_dynamic_pressure is not None:
        return
    if case.flight is None or case.flight.altitude is None:
        raise field_error(
            "requirements.operating_dynamic_pressure",
            None,
            "required key is missing (Pa): it defaults to the flight's dynamic pressure only "
            "when [flight] gives an altitude (m)",
        )
    offset = 0.0 if case.atmosphere is None else case.atmosphere.temperature_offset
    operating = case.flight.to_flight(offset).dynamic_pressure
    assert operating is not None  # the flight has an altitude
    if section.limit_dynamic_pressure < operating:
        raise field_error(
            "requirements.limit_dynamic_pressure",
            section.limit_dynamic_pressure,
            f"below the operating dynamic pressure {operating:.6g} Pa (the flight's own "
            f"rho u^2 / 2 at flight.altitude = {case.flight.altitude!r} m)",
        )


#: Checks needing other sections, run after validation (see ``case/checks.py``);
#: each takes the validated case and raises ``CaseError`` naming the field.


def check_axisymmetric_fins(case: CaseFile) -> None:
    """A spinning vehicle's fins must be axisymmetric in lift: three or more panels.

    A two-panel set lifts in its own plane only; as it spins, the lift in non-rolling axes
    varies at twice the roll rate, which the time-invariant ``pitch_yaw`` model cannot hold.
    """

    if case.flight is None or case.flight.roll_rate == 0.0 or case.aerodynamics is None:
        return
    for i, fin in enumerate(case.aerodynamics.fin_set):
        if fin.panels < 3:
            raise field_error(
                f"aerodynamics.fin_set[{i}].panels",
                fin.panels,
                f"flight.roll_rate = {case.flight.roll_rate!r} rad/s needs fins axisymmetric in "
                "lift (3 or more panels): a spinning two-panel set lifts in a rotating plane, "
                "outside the spinning model (docs/spin.md)",
            )


def check_spinning_trajectory(case: CaseFile, trajectory: Trajectory) -> None:
    """A trajectory's non-zero ``roll_rate`` needs what ``[flight] roll_rate`` needs: fins
    axisymmetric in lift, and no ``[propulsion]`` (thrust on a spinning vehicle is not
    modelled)."""

    if trajectory.roll_rate is None or not (trajectory.roll_rate != 0.0).any():
        return
    k = int((trajectory.roll_rate != 0.0).argmax())
    where = (
        f"{trajectory.source}: roll rate {float(trajectory.roll_rate[k])!r} rad/s at "
        f"t = {float(trajectory.time[k])!r} s"
    )
    if case.propulsion is not None:
        raise CaseError(
            f"{where}: thrust on a spinning vehicle is not modelled: give either [propulsion] "
            "or a roll rate (docs/spin.md)"
        )
    for i, fin in enumerate(() if case.aerodynamics is None else case.aerodynamics.fin_set):
        if fin.panels < 3:
            raise CaseError(
                f"{where}: aerodynamics.fin_set[{i}].panels = {fin.panels!r}: a spinning "
                "vehicle needs fins axisymmetric in lift (3 or more panels; docs/spin.md)"
            )


#: Every cross-section check, in the order users see the errors in.
def check_response_stations(case: CaseFile) -> None:
    """Listed ``[response] stations`` (loads cuts, m) must lie on the body."""
    if case.response is None or not isinstance(case.response.stations, list):
        return
    for i, station in enumerate(case.response.stations):
        check_on_body(f"response.stations[{i}]", station, case)


def check_response_wind(case: CaseFile) -> None:
    """``[response.wind]`` is flown along ``[trajectory]`` of an unstaged vehicle; its ``gust =
    true`` needs gusts and its ``trim = true`` a pitch control surface."""
    wind = None if case.response is None else case.response.wind
    if wind is None:
        return
    if case.trajectory is None:
        raise CaseError(
            "response.wind: a wind profile is applied along the flight: the case needs a "
            "[trajectory] section (time, altitude, speed or Mach; docs/trajectory.md)"
        )
    if case.phase:
        raise CaseError(
            "response.wind: the wind loads of a staged vehicle ([[phase]]) are not computed "
            "yet; give the wind to a case per stage"
        )
    if wind.gust and case.response is not None and not case.response.gust:
        raise CaseError(
            "response.wind.gust = true: the case has no [[response.gust]] to apply on top "
            "of the wind"
        )
    aero = case.aerodynamics
    surfaces = set() if aero is None else {ch for fin in aero.fin_set for ch in fin.control}
    surfaces |= set() if aero is None else {c for s in aero.control_surface for c in s.channels}
    if wind.trim and "pitch" not in surfaces:
        raise CaseError(
            "response.wind.trim = true: the case has no pitch control surface to trim with "
            '(a fin set\'s control = ["pitch", ...] or an [[aerodynamics.control_surface]]; '
            "a thrust gimbal is not in the loads)"
        )


CROSS_CHECKS: list[Callable[[CaseFile], None]] = [
    check_torsion_data,
    check_mode_counts,
    check_envelope_fins,
    check_flight_speed_of_sound,
    check_body_table,
    check_aero_stations,
    check_fin_spans,
    check_lift_sizes,
    check_fin_methods,
    check_coupled_fin_range,
    check_sensor_stations,
    check_actuated,
    check_roll_inertia,
    check_operating_point,
    check_propellant,
    check_propulsion,
    check_axisymmetric_fins,
    check_response_stations,
    check_response_wind,
    check_phases,
]

__all__ = [
    "CROSS_CHECKS",
    "actuated_channels",
    "body_span",
    "check_on_body",
    "check_spinning_trajectory",
    "gimbal_channels",
]

"""Wind along the trajectory: the quasi-steady angle of attack and its loads (q-alpha).

Public API: ``wind_speed_at(profile, altitude) -> (speed, outside)``,
``wind_angle_of_attack(wind_speed, flight_speed) -> alpha_w``, ``trimmed_loads(...) ->
StaticLoads``, ``wind_loads(...) -> WindLoads``, ``gust_on_top(...) -> WindGust``.

At each trajectory time ``t`` (docs/loads.md, "Wind along the trajectory"; docs/theory.md,
"Wind loads"):

* the wind at the vehicle's altitude ``h(t)``, linear in the profile, the end values held
  outside it: ``w(t)`` (m/s, horizontal, in the pitch plane, positive raising alpha);
* with the body axis along a flight path at ``gamma`` from the horizontal (vertical by
  default), the vehicle meets the air at ``alpha_w = atan2(w sin gamma, V + w cos gamma)``
  (rad), ``V`` the trajectory's speed (m/s): ``atan(w / V)`` on a vertical path;
* ``q alpha_w`` (Pa rad), ``qbar`` the trajectory's ``rho V^2 / 2``;
* the quasi-static loads at ``qbar(t)``, ``alpha_w(t)``, with inertia relief
  (:func:`servoelastic.response.static.static_loads`, the path of ``servoelastic loads``), on
  that time's load model (Mach number, propellant): fins undeflected, or trimmed
  (:func:`trimmed_loads`: the deflection that balances the pitch moment);
* the envelope over time: at each station the moment of largest magnitude and its time, and
  the margins against the allowable moment.

This module is pure: the caller builds one :class:`~servoelastic.response.static.StaticLoads`
per time (``flight/wind_loads.py``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from servoelastic.response.load_model import LoadModel
from servoelastic.response.static import StaticLoads, bending_margins, static_loads
from servoelastic.structure.modes import ModalResult
from servoelastic.vehicle import FloatArray
from servoelastic.vehicle.response import WindProfile

#: Above this |alpha_w| (deg) the linear aerodynamics are out of range (a warning; the
#: ``loads`` command refuses such an angle).
LINEAR_LIMIT_DEG = 30.0


def wind_speed_at(
    profile: WindProfile, altitude: FloatArray
) -> tuple[FloatArray, NDArray[np.bool_]]:
    """Wind speed (m/s) at each altitude (m), and whether it lies outside the profile.

    Linear between the profile's altitudes; below the first and above the last the end
    value is held (``outside`` True there)."""
    h = np.asarray(altitude, dtype=float)
    speed = np.interp(h, profile.altitude, profile.speed)
    outside = (h < profile.altitude[0]) | (h > profile.altitude[-1])
    return speed, outside


def wind_angle_of_attack(
    wind_speed: FloatArray,
    flight_speed: FloatArray,
    flight_path_angle: FloatArray | float = 0.5 * np.pi,
) -> FloatArray:
    """The quasi-steady angle of attack (rad) of a horizontal wind ``w`` (m/s, positive
    raising alpha: a headwind) on a vehicle flying at ``V`` (m/s, positive) with its body
    axis along a flight path at ``gamma`` (rad) above the horizontal:
    ``atan2(w sin gamma, V + w cos gamma)``; ``atan(w / V)`` on a vertical path (default).
    """
    w = np.asarray(wind_speed, dtype=float)
    gamma = np.asarray(flight_path_angle, dtype=float)
    return np.arctan2(w * np.sin(gamma), np.asarray(flight_speed, dtype=float) + w * np.cos(gamma))


def flight_path_angle(time: FloatArray, altitude: FloatArray, speed: FloatArray) -> FloatArray:
    """``gamma = asin((dh/dt) / V)`` (rad) at each trajectory point: the climb rate by
    central differences (one-sided at the ends, ``numpy.gradient``), the ratio clipped to
    ``[-1, 1]`` (a speed below the climb rate is rounding in the data)."""
    climb = np.gradient(np.asarray(altitude, dtype=float), np.asarray(time, dtype=float))
    v = np.asarray(speed, dtype=float)
    ratio = np.divide(climb, v, out=np.ones_like(climb), where=v > 0.0)
    return np.arcsin(np.clip(ratio, -1.0, 1.0))


def airspeed_ratio(
    wind_speed: FloatArray, flight_speed: FloatArray, flight_path_angle: FloatArray | float
) -> FloatArray:
    """``|V_air|^2 / V^2``: the air-relative speed's dynamic pressure over the trajectory's
    (``(V + w cos gamma)^2 + (w sin gamma)^2``, over ``V^2``); not applied to the loads,
    reported when it departs from 1."""
    w = np.asarray(wind_speed, dtype=float)
    v = np.asarray(flight_speed, dtype=float)
    gamma = np.asarray(flight_path_angle, dtype=float)
    return ((v + w * np.cos(gamma)) ** 2 + (w * np.sin(gamma)) ** 2) / v**2


def trim_deflection(
    model: LoadModel,
    modes: ModalResult,
    dynamic_pressure: float,
    angle_of_attack: float,
    rigid: bool = False,
) -> float:
    """The pitch deflection (rad, lift sense) that makes the pitch moment about the CG zero
    at ``angle_of_attack`` (rad) and ``dynamic_pressure`` (Pa), flexible unless ``rigid``.

    The static loads are linear in ``(alpha, delta)`` at a fixed dynamic pressure (the
    static aeroelastic problem is linear), so with ``P_a``, ``P_d`` the pitch moments of a
    unit angle and a unit deflection, ``delta = -alpha P_a / P_d``.

    Raises
    ------
    ValueError
        When the deflection has no pitch moment (no pitch control input).
    """
    per_alpha = static_loads(model, modes, dynamic_pressure, 1.0, 0.0, rigid).pitch_moment
    per_delta = static_loads(model, modes, dynamic_pressure, 0.0, 1.0, rigid).pitch_moment
    if per_delta == 0.0:
        raise ValueError("the pitch control inputs have no pitch moment: cannot trim")
    return -angle_of_attack * per_alpha / per_delta


def trimmed_loads(
    model: LoadModel,
    modes: ModalResult,
    dynamic_pressure: float,
    angle_of_attack: float,
    rigid: bool = False,
) -> StaticLoads:
    """:func:`~servoelastic.response.static.static_loads` at ``angle_of_attack`` with the
    trim deflection (:func:`trim_deflection`): no pitch acceleration, the normal
    acceleration of the trimmed lift."""
    delta = trim_deflection(model, modes, dynamic_pressure, angle_of_attack, rigid)
    return static_loads(model, modes, dynamic_pressure, angle_of_attack, delta, rigid)


@dataclass(frozen=True)
class WindGust:
    """The case's gusts on top of the wind at the time of largest ``|q alpha_w|``.

    Attributes
    ----------
    time : float
        The trajectory time, s.
    dynamic_pressure, speed : float
        Pa, m/s: the gust response's condition.
    maximum, minimum : ndarray, shape (S,)
        The wind's moment there plus the gusts' largest and smallest, N m.
    peak : ndarray, shape (S,)
        ``max(|maximum|, |minimum|)``, N m.
    margin_of_safety, bending_utilisation : ndarray or None
        Against the allowable moment.
    event_of_peak : tuple of str
        Per station the gust in progress at the gust response's time of ``peak``
        (``"gust 1"``, :func:`~servoelastic.response.events.input_at`); empty when not named.
    """

    time: float
    dynamic_pressure: float
    speed: float
    maximum: FloatArray
    minimum: FloatArray
    peak: FloatArray
    margin_of_safety: FloatArray | None
    bending_utilisation: FloatArray | None
    event_of_peak: tuple[str, ...] = ()


@dataclass(frozen=True)
class WindLoads:
    """The q-alpha loads along a trajectory.

    Attributes
    ----------
    time, altitude, mach, speed, dynamic_pressure : ndarray, shape (T,)
        s, m, -, m/s, Pa: the analysed trajectory points.
    wind_speed, flight_path_angle, angle_of_attack, q_alpha : ndarray, shape (T,)
        m/s, rad (from the horizontal), rad (:func:`wind_angle_of_attack`), Pa rad.
    deflection : ndarray, shape (T,)
        The pitch surfaces' deflection, rad, lift sense (zeros unless trimmed).
    normal_acceleration, pitch_acceleration : ndarray, shape (T,)
        The inertia relief: m/s^2 (lift sense) and rad/s^2 (nose up; zero when trimmed).
    stations : ndarray, shape (S,)
        m.
    bending_moment, shear_force : ndarray, shape (T, S)
        N m, N (docs/loads.md, "Signs").
    bending_moment_peak, shear_force_peak : ndarray, shape (S,)
        Per station the signed value of largest magnitude over time, N m and N.
    bending_moment_peak_time, shear_force_peak_time : ndarray, shape (S,)
        Its time, s.
    bending_capacity, margin_of_safety, bending_utilisation : ndarray or None
        N m; ``capacity / max_t |M| - 1``; ``max_t |M| / capacity``.
    rigid, trimmed : bool
    flight_path : str
        ``"vertical"`` or ``"trajectory"`` (where ``flight_path_angle`` came from).
    bending_modes : int
    gust : WindGust or None
    warnings : tuple of str
    """

    time: FloatArray
    altitude: FloatArray
    mach: FloatArray
    speed: FloatArray
    dynamic_pressure: FloatArray
    wind_speed: FloatArray
    flight_path_angle: FloatArray
    angle_of_attack: FloatArray
    q_alpha: FloatArray
    deflection: FloatArray
    normal_acceleration: FloatArray
    pitch_acceleration: FloatArray
    stations: FloatArray
    bending_moment: FloatArray
    shear_force: FloatArray
    bending_moment_peak: FloatArray
    bending_moment_peak_time: FloatArray
    shear_force_peak: FloatArray
    shear_force_peak_time: FloatArray
    bending_capacity: FloatArray | None
    margin_of_safety: FloatArray | None
    bending_utilisation: FloatArray | None
    rigid: bool
    trimmed: bool
    flight_path: str
    bending_modes: int
    gust: WindGust | None = None
    warnings: tuple[str, ...] = ()

    @property
    def max_q_alpha_index(self) -> int:
        """Index of the time of largest ``|q alpha_w|``."""
        return int(np.argmax(np.abs(self.q_alpha)))


def signed_peaks(loads: FloatArray, time: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Per station (``loads`` shape (T, S)) the signed value of largest magnitude over time
    and its time (s); the first one on a tie."""
    values = np.asarray(loads, dtype=float)
    k = np.abs(values).argmax(axis=0)
    return values[k, np.arange(values.shape[1])], np.asarray(time, dtype=float)[k]


def wind_loads(
    time: FloatArray,
    altitude: FloatArray,
    mach: FloatArray,
    speed: FloatArray,
    dynamic_pressure: FloatArray,
    wind_speed: FloatArray,
    flight_path: FloatArray,
    loads: Sequence[StaticLoads],
    capacity: FloatArray | None,
    bending_modes: int,
    trimmed: bool = False,
    path: str = "vertical",
    warnings: Sequence[str] = (),
) -> WindLoads:
    """Assemble the q-alpha loads from one :class:`StaticLoads` per time.

    Parameters
    ----------
    time, altitude, mach, speed, dynamic_pressure, wind_speed : ndarray, shape (T,)
        s, m, -, m/s, Pa, m/s.
    flight_path : ndarray, shape (T,)
        The flight path angle, rad.
    loads : sequence of StaticLoads, length T
        Each at its time's ``dynamic_pressure`` and :func:`wind_angle_of_attack`, on the
        same stations (with its deflection: zero, or the trim's).
    capacity : ndarray or None
        The allowable moment at the stations, N m.
    bending_modes : int
        The modes of the static deformation (0: rigid).
    trimmed : bool
        The loads were trimmed (:func:`trimmed_loads`).
    path : str
        Where ``flight_path`` came from (``"vertical"`` or ``"trajectory"``).
    """
    t = np.asarray(time, dtype=float)
    alpha = np.array([s.angle_of_attack for s in loads])
    qbar = np.asarray(dynamic_pressure, dtype=float)
    moment = np.array([s.bending_moment for s in loads])
    shear = np.array([s.shear_force for s in loads])
    m_peak, m_time = signed_peaks(moment, t)
    v_peak, v_time = signed_peaks(shear, t)
    margin = utilisation = None
    if capacity is not None:
        utilisation, margin = bending_margins(m_peak, capacity)
    return WindLoads(
        time=t,
        altitude=np.asarray(altitude, dtype=float),
        mach=np.asarray(mach, dtype=float),
        speed=np.asarray(speed, dtype=float),
        dynamic_pressure=qbar,
        wind_speed=np.asarray(wind_speed, dtype=float),
        flight_path_angle=np.asarray(flight_path, dtype=float),
        angle_of_attack=alpha,
        q_alpha=qbar * alpha,
        deflection=np.array([s.deflection for s in loads]),
        normal_acceleration=np.array([s.normal_acceleration for s in loads]),
        pitch_acceleration=np.array([s.pitch_acceleration for s in loads]),
        stations=loads[0].stations,
        bending_moment=moment,
        shear_force=shear,
        bending_moment_peak=m_peak,
        bending_moment_peak_time=m_time,
        shear_force_peak=v_peak,
        shear_force_peak_time=v_time,
        bending_capacity=capacity,
        margin_of_safety=margin,
        bending_utilisation=utilisation,
        rigid=all(s.rigid for s in loads),
        trimmed=trimmed,
        flight_path=path,
        bending_modes=bending_modes,
        warnings=tuple(warnings),
    )


def gust_on_top(
    wind: WindLoads,
    gust_maximum: FloatArray,
    gust_minimum: FloatArray,
    dynamic_pressure: float,
    speed: float,
) -> WindGust:
    """The wind's moment at the time of largest ``|q alpha_w|`` plus the gust response's
    envelope there (``gust_maximum``, ``gust_minimum``: N m per station, a linear
    perturbation about the quasi-steady state, so the two add)."""
    k = wind.max_q_alpha_index
    steady = wind.bending_moment[k]
    high = steady + np.asarray(gust_maximum, dtype=float)
    low = steady + np.asarray(gust_minimum, dtype=float)
    peak = np.maximum(np.abs(high), np.abs(low))
    margin = utilisation = None
    if wind.bending_capacity is not None:
        utilisation, margin = bending_margins(peak, wind.bending_capacity)
    return WindGust(
        time=float(wind.time[k]),
        dynamic_pressure=float(dynamic_pressure),
        speed=float(speed),
        maximum=high,
        minimum=low,
        peak=peak,
        margin_of_safety=margin,
        bending_utilisation=utilisation,
    )


__all__ = [
    "LINEAR_LIMIT_DEG",
    "WindGust",
    "WindLoads",
    "airspeed_ratio",
    "flight_path_angle",
    "gust_on_top",
    "signed_peaks",
    "trim_deflection",
    "trimmed_loads",
    "wind_angle_of_attack",
    "wind_loads",
    "wind_speed_at",
]

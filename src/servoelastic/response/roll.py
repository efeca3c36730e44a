"""The roll loop's response to a command (``[[response.command]] channel = "roll"``).

Public API: ``roll_outputs(channel, airframe, loop) -> (sensor_row, actuator_output)``,
``roll_response(...) -> TimeResponse``.

The closed roll loop ``x' = (A0 + qbar A1) x + B_e e`` (``model/roll.py``: states ``p,
gamma_i, gamma_dot_i``, then the actuator, sensor and compensator states), with the
reference ``e`` (rad/s of sensed roll rate) entering at the actuator command like pitch's,
``B_e = gain B_u``. A rotation about the body axis does not bend the symmetric body: the
shear and bending moment are zero at every station and instant, and the torsion moment along
the body is not modelled (docs/loads.md, "Roll commands").
"""

from __future__ import annotations

import numpy as np

from servoelastic.model.channel import ChannelModel
from servoelastic.model.loop import Airframe, actuator_block
from servoelastic.response.simulate import TimeResponse, command_input, integrate
from servoelastic.vehicle import ControlLoop, FloatArray


def roll_outputs(
    channel: ChannelModel, airframe: Airframe, loop: ControlLoop
) -> tuple[FloatArray, FloatArray]:
    """``(sensor_row, actuator_output)``, shape (n,) each, on the closed roll loop's states
    ``[airframe, actuator, feedback]`` (``model/loop.py``): the gyro's roll rate ``p + sum
    theta_i(s_r) gamma_dot_i`` (rad/s) and the aileron deflection ``C_a x_a`` (rad)."""
    if airframe.sensor_row is None:
        raise ValueError("the roll airframe has no sensor row (no sensor station)")
    n_air = airframe.A0.shape[0]
    sensor = np.zeros(channel.n_states)
    sensor[:n_air] = airframe.sensor_row
    act = actuator_block(loop)
    actuator = np.zeros(channel.n_states)
    actuator[n_air : n_air + act.order] = act.C[0]
    return sensor, actuator


def roll_response(
    channel: ChannelModel,
    stations: FloatArray,
    dynamic_pressure: float,
    time: FloatArray,
    reference: FloatArray,
    sensor_row: FloatArray,
    actuator_output: FloatArray,
) -> TimeResponse:
    """The closed roll loop's response to the reference ``e(t)`` (rad/s) from rest.

    Parameters
    ----------
    channel : ChannelModel
        Roll, closed loop.
    stations : ndarray, shape (S,)
        The loads stations, m (their shear and moment are zero).
    dynamic_pressure : float
        Pa.
    time, reference : ndarray, shape (T,)
        s and rad/s.
    sensor_row, actuator_output : ndarray, shape (n,)
        :func:`roll_outputs`.

    Returns
    -------
    TimeResponse
        ``normal_acceleration`` and ``pitch_acceleration`` zero (no motion in the pitch
        plane); the roll acceleration is ``state_derivatives[:, 0]`` (rad/s^2).
    """
    t = np.asarray(time, dtype=float)
    A = channel.state_matrix(dynamic_pressure)
    B = command_input(channel)[:, None]
    u = np.asarray(reference, dtype=float)[:, None]
    x = integrate(A, B, u, t)
    xdot = x @ A.T + u @ B.T
    zero = np.zeros(t.size)
    loads = np.zeros((t.size, np.asarray(stations).size))
    return TimeResponse(
        time=t,
        states=x,
        state_names=channel.state_names,
        state_derivatives=xdot,
        sensed_rate=x @ sensor_row,
        deflection=x @ actuator_output,
        deflection_rate=xdot @ actuator_output,
        normal_acceleration=zero,
        pitch_acceleration=zero.copy(),
        shear_force=loads,
        bending_moment=loads.copy(),
        stations=np.asarray(stations, dtype=float),
    )


__all__ = ["roll_outputs", "roll_response"]

"""Closing one channel's flight-control loop around its airframe.

The loop is ``delta = gain * G1(s) * [e + C(s) H(s) y]`` (docs/theory.md, "The control loop"): the
actuator ``G1`` turns the command ``u = gain * (e + z)`` into the deflection ``delta``; the
airframe's sensed rate ``y`` passes the sensor ``H`` and the compensators ``C`` (feedback
path) to give ``z``. Every block is realised on its own and joined in series
(:func:`servoelastic.control.transfer.series`), so a pole of ``G1`` cancelled by a zero of
``H`` stays in the model (docs/theory.md, "Structural zero roots").

The control force ``qbar * e_c * delta`` is linear in ``qbar``; with a strictly proper
actuator ``delta = C_a x_a`` is a state combination and the loop-break input matrix ``B``
does not depend on ``qbar``. A biproper actuator would make ``B`` depend on ``qbar``; it is
rejected (the case file says so first).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from servoelastic.control.transfer import StateSpaceBlock, realise, series
from servoelastic.model.channel import ChannelModel, LoopBreak
from servoelastic.vehicle import ControlLoop, FloatArray


@dataclass(frozen=True)
class Airframe:
    """The open airframe of one channel, ``x' = (A0 + qbar A1) x + qbar b delta``.

    Attributes
    ----------
    channel : str
    speed : float
        m/s.
    A0, A1 : ndarray, shape (n, n)
        Structural/kinematic part and aerodynamic part per unit dynamic pressure (1/Pa/s).
    control : ndarray, shape (n,)
        State derivative per unit dynamic pressure per radian of deflection (all the
        channel's control inputs summed).
    state_names, state_labels : tuple of str
    sensor_row : ndarray, shape (n,) or None
        Sensed rate ``y = sensor_row @ x`` at the loop's sensor station (rad/s).
    elastic_stiffness, elastic_aero_stiffness : ndarray or None
        Restrained elastic problem (docs/theory.md, "The two divergences").
    static_control : ndarray, shape (n,) or None
        State derivative per radian of deflection that does not scale with the dynamic
        pressure (a gimballed thrust: ``x' = ... + static_control delta``), in ``A0``.
    """

    channel: str
    speed: float
    A0: FloatArray
    A1: FloatArray
    control: FloatArray
    state_names: tuple[str, ...]
    state_labels: tuple[str, ...]
    sensor_row: FloatArray | None = None
    elastic_stiffness: FloatArray | None = None
    elastic_aero_stiffness: FloatArray | None = None
    static_control: FloatArray | None = None


def actuator_block(loop: ControlLoop) -> StateSpaceBlock:
    """The actuator ``G1`` realised; it must be strictly proper (see module notes)."""
    block = realise(loop.actuator)
    if not block.strictly_proper:
        raise ValueError(
            f"control.{loop.channel}.actuator: the actuator must be strictly proper "
            "(numerator degree below denominator degree): a direct feedthrough would make "
            "the loop-break input depend on the dynamic pressure"
        )
    return block


def feedback_blocks(loop: ControlLoop) -> list[StateSpaceBlock]:
    """Sensor then compensators, each realised separately, in signal order."""
    return [realise(loop.sensor), *(realise(c) for c in loop.compensator)]


def open_airframe(airframe: Airframe) -> ChannelModel:
    """The channel without loop states."""
    return ChannelModel(
        channel=airframe.channel,
        speed=airframe.speed,
        A0=airframe.A0.copy(),
        A1=airframe.A1.copy(),
        state_names=airframe.state_names,
        state_labels=airframe.state_labels,
        loop=None,
        elastic_stiffness=airframe.elastic_stiffness,
        elastic_aero_stiffness=airframe.elastic_aero_stiffness,
    )


def close_loop(
    airframe: Airframe,
    loop: ControlLoop,
    actuator: StateSpaceBlock | None = None,
    feedback: list[StateSpaceBlock] | None = None,
) -> ChannelModel:
    """The channel with its loop: states ``[airframe, actuator, sensor, compensators]``.

    Parameters
    ----------
    airframe : Airframe
        Must have a ``sensor_row`` at ``loop.sensor_station``.
    loop : ControlLoop
        Gain and transfer functions.
    actuator, feedback : optional
        Ready realisations replacing ``loop.actuator`` and ``[loop.sensor,
        *loop.compensator]`` (used to compare realisations, e.g. a cancelled product).

    Returns
    -------
    ChannelModel
        ``A0``/``A1`` closed at ``loop.gain``; ``loop`` holds the loop-break matrices.
    """
    if airframe.sensor_row is None:
        raise ValueError(f"airframe {airframe.channel!r} has no sensor pickup")
    act = actuator_block(loop) if actuator is None else actuator
    if not act.strictly_proper:
        raise ValueError("the actuator realisation must be strictly proper")
    blocks = feedback_blocks(loop) if feedback is None else feedback
    sens = series(*blocks)

    n_air, n_act, n_fb = airframe.A0.shape[0], act.order, sens.order
    n = n_air + n_act + n_fb
    ia = slice(n_air, n_air + n_act)
    ifb = slice(n_air + n_act, n)
    A0 = np.zeros((n, n))
    A1 = np.zeros((n, n))
    A0[:n_air, :n_air] = airframe.A0
    A1[:n_air, :n_air] = airframe.A1
    # the deflection delta = C_a x_a drives the airframe through qbar * control
    A1[:n_air, ia] = np.outer(airframe.control, act.C[0])
    if airframe.static_control is not None:  # thrust-vector control: T delta, no qbar
        A0[:n_air, ia] = np.outer(airframe.static_control, act.C[0])
    A0[ia, ia] = act.A
    A0[ifb, :n_air] = np.outer(sens.B[:, 0], airframe.sensor_row)
    A0[ifb, ifb] = sens.A
    B = np.zeros((n, 1))
    B[ia, 0] = act.B[:, 0]
    C = np.zeros((1, n))
    C[0, :n_air] = sens.D * airframe.sensor_row
    C[0, ifb] = sens.C[0]

    names = list(airframe.state_names)
    labels = list(airframe.state_labels)
    names += [f"actuator_{k + 1}" for k in range(n_act)]
    labels += ["actuator"] * n_act
    if feedback is None:
        orders = [b.order for b in blocks]
        names += [f"sensor_{k + 1}" for k in range(orders[0])]
        labels += ["sensor"] * orders[0]
        for j, order in enumerate(orders[1:], start=1):
            names += [f"compensator_{j}_{k + 1}" for k in range(order)]
            labels += [f"compensator-{j}"] * order
    else:
        names += [f"feedback_{k + 1}" for k in range(n_fb)]
        labels += ["sensor"] * n_fb

    loop_break = LoopBreak(A0=A0, A1=A1, B=B, C=C, gain=float(loop.gain))
    return ChannelModel(
        channel=airframe.channel,
        speed=airframe.speed,
        A0=A0 + loop.gain * (B @ C),
        A1=A1.copy(),
        state_names=tuple(names),
        state_labels=tuple(labels),
        loop=loop_break,
        elastic_stiffness=airframe.elastic_stiffness,
        elastic_aero_stiffness=airframe.elastic_aero_stiffness,
    )


__all__ = ["Airframe", "actuator_block", "close_loop", "feedback_blocks", "open_airframe"]

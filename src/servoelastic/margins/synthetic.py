"""A small synthetic pitch channel: rigid short period, one bending mode, the paper's loop.

Not a vehicle model: a fixed, hand-sized stand-in with the structure of the real
``ChannelModel`` (``A0 + qbar*A1``, a ``LoopBreak``, labelled states), used by the margin
tests and docs so the margin code can be checked without the model builder. Coefficients
are per unit dynamic pressure (1/Pa) so that at ``qbar = 50 kPa`` the short period is about
10 rad/s and the bending mode (12 Hz, 1 % damping) is seen by the rate gyro through the
local slope ``phi'(s_r)``. The actuator ``1/(s(1 + tau s))`` and the gyro
``k_R s/(1 + 2 zeta s/w_n + s^2/w_n^2)`` are the paper's (``tau = 0.002 s``, ``k_R = 0.13``,
``zeta = 0.7``, ``w_n = 60 rad/s``); the paper's gain ``k_A`` is the loop gain.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from servoelastic.model.channel import ChannelModel, LoopBreak


@dataclass(frozen=True)
class SyntheticPitch:
    """Coefficients of the synthetic channel (per Pa where marked ``_q``)."""

    z_alpha_q: float = -3e-5  # 1/(s Pa)
    z_delta_q: float = -4e-6  # 1/(s Pa)
    m_alpha_q: float = -2e-3  # 1/(s^2 Pa)
    m_q_q: float = -4e-5  # 1/(s Pa)
    m_delta_q: float = -6e-3  # 1/(s^2 Pa)
    bending_frequency: float = 2.0 * np.pi * 12.0  # rad/s
    bending_damping_ratio: float = 0.01
    f_alpha_q: float = 1e-3  # modal force per alpha, 1/(s^2 Pa)
    f_delta_q: float = 6e-2  # modal force per deflection, 1/(s^2 Pa)
    gyro_slope: float = 0.03  # phi'(s_r), rad per unit modal coordinate
    actuator_time_constant: float = 0.002  # s
    gyro_gain: float = 0.13  # s
    gyro_damping_ratio: float = 0.7
    gyro_frequency: float = 60.0  # rad/s
    gain: float = 0.35


def notch(
    frequency: float, depth_damping: float = 0.02, width_damping: float = 0.5
) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """``(s^2 + 2 z_z w s + w^2)/(s^2 + 2 z_p w s + w^2)``: (numerator, denominator), s-powers
    highest first; depth at ``w`` is ``z_z/z_p``."""
    w = frequency
    return (1.0, 2.0 * depth_damping * w, w * w), (1.0, 2.0 * width_damping * w, w * w)


def synthetic_pitch_channel(
    params: SyntheticPitch = SyntheticPitch(),
    notch_frequency: float | None = None,
    speed: float = 1000.0,
) -> ChannelModel:
    """The synthetic channel as a :class:`ChannelModel`, optionally with a notch (rad/s).

    States: ``alpha, q`` (rigid), ``zeta, zeta_dot`` (bending-1), ``delta, delta_dot``
    (actuator), two gyro states (sensor) and, with a notch, two compensator states.
    """
    p = params
    n = 8 + (2 if notch_frequency is not None else 0)
    A0 = np.zeros((n, n))
    A1 = np.zeros((n, n))
    B = np.zeros((n, 1))
    C = np.zeros((1, n))
    ALPHA, Q, ZETA, ZDOT, DELTA, DDOT, H1, H2 = range(8)
    # rigid short period (alpha' = q + Z..., q' = M...)
    A0[ALPHA, Q] = 1.0
    A1[ALPHA, ALPHA] = p.z_alpha_q
    A1[ALPHA, DELTA] = p.z_delta_q
    A1[Q, ALPHA] = p.m_alpha_q
    A1[Q, Q] = p.m_q_q
    A1[Q, DELTA] = p.m_delta_q
    # bending mode
    w1, mu = p.bending_frequency, p.bending_damping_ratio
    A0[ZETA, ZDOT] = 1.0
    A0[ZDOT, ZETA] = -(w1**2)
    A0[ZDOT, ZDOT] = -2.0 * mu * w1
    A1[ZDOT, ALPHA] = p.f_alpha_q
    A1[ZDOT, DELTA] = p.f_delta_q
    # actuator delta = u / (s (1 + tau s))
    tau = p.actuator_time_constant
    A0[DELTA, DDOT] = 1.0
    A0[DDOT, DDOT] = -1.0 / tau
    B[DDOT, 0] = 1.0 / tau
    # rate gyro on y = q + phi'(s_r) zeta_dot: h1'' + 2 zeta wn h1' + wn^2 h1 = y
    wn, zg = p.gyro_frequency, p.gyro_damping_ratio
    A0[H1, H2] = 1.0
    A0[H2, H1] = -(wn**2)
    A0[H2, H2] = -2.0 * zg * wn
    A0[H2, Q] = 1.0
    A0[H2, ZDOT] = p.gyro_slope
    gyro_out = np.zeros(n)
    gyro_out[H2] = p.gyro_gain * wn**2
    names = ["alpha", "q", "zeta_1", "zeta_1_dot", "delta", "delta_dot", "gyro_1", "gyro_2"]
    labels = ["rigid"] * 2 + ["bending-1"] * 2 + ["actuator"] * 2 + ["sensor"] * 2
    if notch_frequency is None:
        C[0] = gyro_out
    else:
        N1, N2 = 8, 9
        num, den = notch(notch_frequency)
        A0[N1, N2] = 1.0
        A0[N2, N1] = -den[2]
        A0[N2, N2] = -den[1]
        A0[N2] += gyro_out
        C[0] = gyro_out
        C[0, N2] += num[1] - den[1]
        C[0, N1] += num[2] - den[2]
        names += ["notch_1", "notch_2"]
        labels += ["compensator"] * 2
    loop = LoopBreak(A0=A0, A1=A1, B=B, C=C, gain=p.gain)
    return ChannelModel(
        channel="pitch",
        speed=speed,
        A0=A0 + p.gain * (B @ C),
        A1=A1,
        state_names=tuple(names),
        state_labels=tuple(labels),
        loop=loop,
    )


__all__ = ["SyntheticPitch", "notch", "synthetic_pitch_channel"]

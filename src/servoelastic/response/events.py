"""The case's discrete events together: every ``[[response.gust]]`` and ``[[response.command]]``
of one channel (pitch; yaw or roll for commands on those loops) in one exact time response,
on an automatic time grid.

Public API: ``automatic_time_step``, ``automatic_duration``, ``event_response(...) ->
EventResponse``.

The inputs superpose (the model is linear): each gust and command acts from its own
``start``; to see them as separate load cases give them starts far apart or run them one at
a time (docs/loads.md, "Time responses").
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from servoelastic.errors import field_error
from servoelastic.model.channel import ChannelModel
from servoelastic.response.gust import gust_incidence, gust_input, gust_velocity
from servoelastic.response.load_model import LoadModel
from servoelastic.response.roll import roll_response
from servoelastic.response.simulate import TimeResponse, forced_loads, reference_signal
from servoelastic.structure.modes import ModalResult
from servoelastic.vehicle import FloatArray
from servoelastic.vehicle.response import Command, Gust

#: Samples per period of the fastest oscillation kept (the highest retained mode or a loop
#: root): the sampled peak of a sine is then within 1 - cos(pi/20) = 1.2 % of the true one.
SAMPLES_PER_PERIOD = 20

#: Samples over the rise of a one-minus-cosine gust (over H / u) or over a doublet's half.
SAMPLES_PER_RISE = 40

#: Settling time after the last input: this many slowest time constants of the closed loop,
#: between the bounds below (s).
SETTLING_TIME_CONSTANTS = 5.0
MIN_SETTLING_TIME = 0.5
MAX_SETTLING_TIME = 10.0

#: Most time samples of one response (each is a row of the loads at every station).
MAX_TIME_SAMPLES = 200_000


@dataclass(frozen=True)
class EventResponse:
    """The response to the case's gusts and commands together, and what was asked.

    Attributes
    ----------
    response : TimeResponse
        States, gyro, actuator, accelerations and loads over time.
    gust_velocity : ndarray, shape (T,)
        The sum of the gusts at the nose tip, m/s.
    reference : ndarray, shape (T,)
        The sum of the loop references, rad/s.
    gusts, commands : tuple
    dynamic_pressure : float
        Pa.
    speed : float
        m/s.
    time_step, duration : float
        s.
    automatic_time_step, automatic_duration : bool
        Whether each was chosen by the program.
    fastest_frequency : float
        Hz: the highest retained mode or oscillatory loop root, which set the automatic
        time step.
    unstable : bool
        True when the closed loop has a root with a positive real part at this dynamic
        pressure (the response grows without bound).
    neutral : bool
        True when it has a root at the origin (an integrator in the loop): a step input
        then need not settle (the response may ramp).
    """

    response: TimeResponse
    gust_velocity: FloatArray
    reference: FloatArray
    gusts: tuple[Gust, ...]
    commands: tuple[Command, ...]
    dynamic_pressure: float
    speed: float
    time_step: float
    duration: float
    automatic_time_step: bool
    automatic_duration: bool
    fastest_frequency: float
    unstable: bool
    neutral: bool


def fastest_frequency(channel: ChannelModel, modes: ModalResult, dynamic_pressure: float) -> float:
    """Hz: the highest retained bending mode's frequency, or the fastest oscillatory root of
    the closed loop at ``dynamic_pressure`` if higher (for a rigid body without oscillation:
    the fastest root's magnitude)."""
    roots = np.linalg.eigvals(channel.state_matrix(dynamic_pressure))
    bending = modes.bending_frequency
    f = float(bending.max()) / (2.0 * math.pi) if bending.size else 0.0
    f = max(f, float(np.max(np.abs(roots.imag), initial=0.0)) / (2.0 * math.pi))
    if f == 0.0:
        f = float(np.max(np.abs(roots), initial=1.0)) / (2.0 * math.pi)
    return f


def automatic_time_step(
    fastest: float, gusts: Sequence[Gust], commands: Sequence[Command], speed: float
) -> float:
    """s: :data:`SAMPLES_PER_PERIOD` per period of ``fastest`` (Hz), and
    :data:`SAMPLES_PER_RISE` over each gust's rise ``H / u`` and each doublet's half."""
    dt = 1.0 / (SAMPLES_PER_PERIOD * fastest)
    for g in gusts:
        if g.kind == "one-minus-cosine":
            dt = min(dt, g.gradient_length / speed / SAMPLES_PER_RISE)
    for c in commands:
        if c.kind == "doublet":
            dt = min(dt, c.width / SAMPLES_PER_RISE)
    return dt


def last_input_time(
    gusts: Sequence[Gust], commands: Sequence[Command], speed: float, body_length: float
) -> float:
    """s: when the last input has passed (a gust's tail has left the tail end; a doublet
    is over; a step has started)."""
    end = 0.0
    for g in gusts:
        length = 2.0 * g.gradient_length if g.kind == "one-minus-cosine" else 0.0
        transit = body_length if g.penetration else 0.0
        end = max(end, g.start + (length + transit) / speed)
    for c in commands:
        end = max(end, c.start + (2.0 * c.width if c.kind == "doublet" else 0.0))
    return end


def input_windows(
    gusts: Sequence[Gust], commands: Sequence[Command], speed: float, body_length: float
) -> list[tuple[str, float, float]]:
    """``(label, start, end)`` of each input (s): ``"gust 1"``.., then ``"command 1"``..;
    ``end`` as :func:`last_input_time` (``inf`` for a step, which never ends)."""
    windows = []
    for k, g in enumerate(gusts):
        transit = body_length if g.penetration else 0.0
        end = g.start + (2.0 * g.gradient_length + transit) / speed
        windows.append((f"gust {k + 1}", g.start, end if g.kind != "step" else math.inf))
    for k, c in enumerate(commands):
        end = c.start + 2.0 * c.width if c.kind == "doublet" else math.inf
        windows.append((f"command {k + 1}", c.start, end))
    return windows


def input_at(windows: Sequence[tuple[str, float, float]], time: float) -> str:
    """The input a peak at ``time`` (s) belongs to, from :func:`input_windows`: the latest to
    start at or before it, with any earlier one not ended yet added (``"gust 2 (with gust
    1)"``); ``"none"`` before every start."""
    started = [(start, k, label) for k, (label, start, _) in enumerate(windows) if start <= time]
    if not started:
        return "none"
    _, last, label = max(started)
    others = [w[0] for k, w in enumerate(windows) if k != last and w[1] <= time <= w[2]]
    return label if not others else f"{label} (with {', '.join(others)})"


def automatic_duration(
    channel: ChannelModel,
    dynamic_pressure: float,
    gusts: Sequence[Gust],
    commands: Sequence[Command],
    body_length: float,
) -> float:
    """s: the last input's end plus :data:`SETTLING_TIME_CONSTANTS` of the slowest decaying
    root of the closed loop (clipped to [:data:`MIN_SETTLING_TIME`,
    :data:`MAX_SETTLING_TIME`])."""
    roots = np.linalg.eigvals(channel.state_matrix(dynamic_pressure))
    decay = -roots.real[roots.real < 0.0]
    slowest = float(decay.min()) if decay.size else 0.0
    settle = SETTLING_TIME_CONSTANTS / slowest if slowest > 0.0 else MAX_SETTLING_TIME
    settle = min(max(settle, MIN_SETTLING_TIME), MAX_SETTLING_TIME)
    return last_input_time(gusts, commands, channel.speed, body_length) + settle


def event_response(
    channel: ChannelModel,
    model: LoadModel,
    modes: ModalResult,
    dynamic_pressure: float,
    gusts: Sequence[Gust],
    commands: Sequence[Command],
    sensor_row: FloatArray | None = None,
    actuator_output: FloatArray | None = None,
    time_step: float | None = None,
    duration: float | None = None,
) -> EventResponse:
    """The pitch channel's response to ``gusts`` and ``commands`` together (superposed).

    Parameters
    ----------
    channel : ChannelModel
        Pitch, closed loop (commands need a loop), from ``modes``.
    model : LoadModel
        From the same modes; the gust front reaches the nose tip (``modes.first_station``)
        at each gust's ``start``.
    dynamic_pressure : float
        Pa.
    time_step, duration : float, optional
        s; None: automatic (:func:`automatic_time_step`, :func:`automatic_duration`).

    Raises
    ------
    CaseError
        No input, a command on a channel without a loop, or more than
        :data:`MAX_TIME_SAMPLES` samples (naming ``response.time_step`` or ``duration``).
    """
    if not gusts and not commands:
        raise field_error(
            "response", "no inputs", "give a [[response.gust]] or a [[response.command]]"
        )
    if commands and channel.loop is None:
        raise field_error(
            "response.command[0].channel",
            commands[0].channel,
            f"the {channel.channel} channel has no control loop to command ([control])",
        )
    qbar = float(dynamic_pressure)
    speed = channel.speed
    body = modes.last_station - modes.first_station
    fastest = fastest_frequency(channel, modes, qbar)
    dt = time_step
    if dt is None:
        dt = automatic_time_step(fastest, gusts, commands, speed)
    end = duration
    if end is None:
        end = automatic_duration(channel, qbar, gusts, commands, body)
    samples = math.floor(end / dt + 1e-9) + 1
    if samples > MAX_TIME_SAMPLES:
        path, value = (
            ("response.time_step", dt) if time_step is not None else ("response.duration", end)
        )
        raise field_error(
            path,
            value,
            f"{samples} time samples of {dt:.3g} s over {end:.4g} s, above the limit of "
            f"{MAX_TIME_SAMPLES}; give a longer response.time_step or a shorter duration (s)",
        )
    if samples < 3:
        raise field_error(
            "response.time_step", dt, f"fewer than 3 samples over the duration {end:g} s"
        )
    time = np.arange(samples, dtype=np.float64) * float(dt)
    nose = modes.first_station
    incidence = np.zeros((time.size, model.force_stations.size))
    at_nose = np.zeros(time.size)
    for g in gusts:
        incidence = incidence + gust_incidence(g, model, speed, time, nose)
        at_nose = at_nose + gust_velocity(g, speed * (time - g.start))
    reference = np.zeros(time.size)
    for c in commands:
        reference = reference + reference_signal(c, time)
    if channel.channel == "roll":  # commands only (analysis/response.py): no bending
        if sensor_row is None or actuator_output is None:
            raise ValueError("a roll response needs the closed roll loop's output rows")
        result = roll_response(
            channel, model.stations, qbar, time, reference, sensor_row, actuator_output
        )
    else:
        B_g = gust_input(channel, model, modes, qbar)
        result = forced_loads(
            channel, model, qbar, time, B_g, incidence, reference, sensor_row, actuator_output
        )
    roots = np.linalg.eigvals(channel.state_matrix(qbar))
    return EventResponse(
        response=result,
        gust_velocity=at_nose,
        reference=reference,
        gusts=tuple(gusts),
        commands=tuple(commands),
        dynamic_pressure=qbar,
        speed=speed,
        time_step=float(dt),
        duration=float(time[-1]),
        automatic_time_step=time_step is None,
        automatic_duration=duration is None,
        fastest_frequency=fastest,
        unstable=bool(np.any(roots.real > 1e-9 * np.abs(roots).max())),
        neutral=bool(np.any(np.abs(roots) <= 1e-9 * np.abs(roots).max())),
    )


__all__ = [
    "MAX_TIME_SAMPLES",
    "EventResponse",
    "automatic_duration",
    "automatic_time_step",
    "event_response",
    "fastest_frequency",
    "input_at",
    "input_windows",
    "last_input_time",
]

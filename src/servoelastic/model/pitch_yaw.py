"""Pitch and yaw of a spinning vehicle as one coupled channel ``pitch_yaw``.

Non-rolling (aeroballistic) axes, roll rate ``p`` (rad/s) about the body axis; the yaw
plane is the pitch plane turned by -90 deg about the body axis (``beta, r, eta_i``, the
mirror of :mod:`servoelastic.model.build`), so ``c = (pitch) + i (yaw)`` is a complex
coordinate in which a body point spinning at ``p > 0`` turns as ``exp(-i p t)``. With
``P = I_x p / I_y`` (docs/theory.md, section "Spin")::

    q'  = (pitch-plane terms) + P r          r'  = (yaw-plane terms) - P q
    zeta_i'' + 2 mu_i w_i (zeta_i' - p eta_i) + w_i^2 zeta_i = (pitch-plane forces)
    eta_i''  + 2 mu_i w_i (eta_i' + p zeta_i) + w_i^2 eta_i  = (yaw-plane forces)

i.e. in complex form ``c'' + 2 mu w (c' + i p c) + w^2 c = ...``: the material damping acts on
the rate seen in the spinning body. Stiffness and inertia of an axisymmetric beam are the
same in every plane, so spin leaves them unchanged. The aerodynamics of an axisymmetric
body with three or more fin panels are the same in both planes; Magnus forces and moments
are left out. The pitch and yaw loops act in non-rolling axes (a de-spun autopilot: gyro
rates resolved and fin commands mixed through the measured roll angle), each closed around
its own plane.

Flexible fins (docs/theory.md, "Flexible fins on a spinning vehicle") join each plane with
their pitch and yaw patterns, which in these axes are the panels' deflections resolved along
the non-rolling pitch and yaw directions. A panel's modal coordinate lives in the spinning
body, so the pattern pair ``c = a + i b`` is seen there as ``c e^(i p t)``: its inertia
reads ``c'' + 2 i p c' - p^2 c`` and its material and aerodynamic damping, and its own lift
on the body, act on the rate seen in the spinning body, ``c' + i p c``, as the body modes'
damping does.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from servoelastic.aero.result import AeroResult
from servoelastic.model.channel import ChannelModel, yaw_state_name
from servoelastic.model.loop import Airframe, close_loop, open_airframe
from servoelastic.model.pitch import pitch_aero_matrix, pitch_airframe
from servoelastic.structure.modes import ModalResult
from servoelastic.vehicle import ControlLoop, Flight, FloatArray

if TYPE_CHECKING:
    from servoelastic.model.fin_channels import FlexibleFin
    from servoelastic.model.fin_coupling import BodyRows, FinRows

CHANNEL = "pitch_yaw"


def gyroscopic_ratio(modes: ModalResult, roll_rate: float) -> float:
    """``P = I_x p / I_y`` (rad/s): the rigid body's free nutation frequency at zero qbar."""
    return float(modes.roll_inertia * roll_rate / modes.pitch_inertia)


def spin_coupling(modes: ModalResult, roll_rate: float) -> FloatArray:
    """The part of the coupled airframe's ``A0`` proportional to spin (1/s).

    States ``[alpha, q, zeta_1..N, zeta_dot_1..N, beta, r, eta_1..N, eta_dot_1..N]``.
    """
    n = modes.n_bending
    half = 2 + 2 * n
    G = np.zeros((2 * half, 2 * half))
    P = gyroscopic_ratio(modes, roll_rate)
    G[1, half + 1] = P  # q' = ... + P r
    G[half + 1, 1] = -P  # r' = ... - P q
    w = np.asarray(modes.bending_frequency, dtype=float)
    mu = np.asarray(modes.bending_damping_ratio, dtype=float)
    for i in range(n):
        cross = 2.0 * mu[i] * w[i] * roll_rate
        G[2 + n + i, half + 2 + i] = cross  # zeta_dot_i' = ... + 2 mu w p eta_i
        G[half + 2 + n + i, 2 + i] = -cross  # eta_dot_i' = ... - 2 mu w p zeta_i
    return G


def _embed(vector: FloatArray | None, half: int, plane: int) -> FloatArray | None:
    if vector is None:
        return None
    out = np.zeros(2 * half)
    out[plane * half : (plane + 1) * half] = vector
    return out


def pitch_yaw_airframe(
    modes: ModalResult,
    aero: AeroResult | None,
    flight: Flight,
    sensor_stations: tuple[float | None, float | None] = (None, None),
    fins: tuple[FlexibleFin, ...] = (),
    commanded: tuple[bool, bool] = (False, False),
) -> tuple[Airframe, Airframe]:
    """The coupled open airframe, once driven by the pitch inputs and once by the yaw inputs.

    Parameters
    ----------
    modes, aero
        As for :func:`servoelastic.model.pitch.pitch_airframe`.
    flight : Flight
        Speed (m/s) and ``roll_rate`` (rad/s).
    sensor_stations : (float or None, float or None)
        Pitch and yaw rate-gyro stations, m.
    fins : tuple of FlexibleFin
        Flexible fin sets: their pitch and yaw patterns join the planes (module notes).
    commanded : (bool, bool)
        Whether the pitch and the yaw loop are closed (a control fin is then commanded).

    Returns
    -------
    (Airframe, Airframe)
        Same ``A0``/``A1``; the first has the pitch control and sensor, the second the yaw ones.
    """
    # one aerodynamic matrix for both planes (the same shapes, aerodynamics and speed)
    Q = pitch_aero_matrix(modes, aero, flight.speed) if flight.speed > 0.0 else None
    pitch = pitch_airframe(modes, aero, flight.speed, sensor_stations[0], "pitch", aero_matrix=Q)
    yaw = pitch_airframe(modes, aero, flight.speed, sensor_stations[1], "yaw", aero_matrix=Q)
    if fins:
        return _with_fins(modes, flight, (pitch, yaw), fins, commanded)
    half = pitch.A0.shape[0]
    zero = np.zeros((half, half))
    A0 = np.block([[pitch.A0, zero], [zero, yaw.A0]]) + spin_coupling(modes, flight.roll_rate)
    A1 = np.block([[pitch.A1, zero], [zero, yaw.A1]])
    names = (*pitch.state_names, *(yaw_state_name(n) for n in yaw.state_names))
    labels = (*pitch.state_labels, *yaw.state_labels)
    planes = (pitch, yaw)
    return _plane_airframes(
        flight.speed,
        (A0, A1),
        (names, labels),
        (_block_diag(pitch.elastic_stiffness, yaw.elastic_stiffness),
         _block_diag(pitch.elastic_aero_stiffness, yaw.elastic_aero_stiffness)),
        [_embed(source.control, half, i) for i, source in enumerate(planes)],
        [_embed(source.sensor_row, half, i) for i, source in enumerate(planes)],
    )  # fmt: skip


def _plane_airframes(
    speed: float,
    matrices: tuple[FloatArray, FloatArray],
    names: tuple[tuple[str, ...], tuple[str, ...]],
    restrained: tuple[FloatArray | None, FloatArray | None],
    controls: list[FloatArray | None],
    sensors: list[FloatArray | None],
    statics: tuple[FloatArray | None, FloatArray | None] = (None, None),
) -> tuple[Airframe, Airframe]:
    """The coupled channel's airframe driven by the pitch inputs and by the yaw inputs: the
    same ``matrices`` (``A0``, ``A1``), state ``names`` and labels and ``restrained``
    problem, each plane's own control, sensor and static control vectors."""
    out = []
    for control, sensor, static in zip(controls, sensors, statics, strict=True):
        assert control is not None
        out.append(
            Airframe(
                channel=CHANNEL,
                speed=speed,
                A0=matrices[0],
                A1=matrices[1],
                control=control,
                state_names=names[0],
                state_labels=names[1],
                sensor_row=sensor,
                elastic_stiffness=restrained[0],
                elastic_aero_stiffness=restrained[1],
                static_control=static,
            )
        )
    return out[0], out[1]


def _with_fins(
    modes: ModalResult,
    flight: Flight,
    planes: tuple[Airframe, Airframe],
    fins: tuple[FlexibleFin, ...],
    commanded: tuple[bool, bool],
) -> tuple[Airframe, Airframe]:
    """:func:`pitch_yaw_airframe` with flexible fins: each plane's rows with its fin
    patterns (:func:`~servoelastic.model.fin_coupling.fin_rows`), the spin's terms of the
    body and of the fins added to them, then the mass coupling of both planes solved."""
    from servoelastic.model.fin_channels import pitch_body_rows, pitch_fin_terms
    from servoelastic.model.fin_coupling import fin_rows

    body = pitch_body_rows(modes, flight.speed)
    rows = [
        fin_rows(
            plane,
            body,
            tuple(pitch_fin_terms(f, modes, flight.speed, flight.mach, name, closed) for f in fins),
        )
        for plane, name, closed in zip(planes, ("pitch", "yaw"), commanded, strict=True)
    ]
    half, nb = rows[0].E.shape[0], planes[0].A0.shape[0]
    A0 = _block_diag(rows[0].A0, rows[1].A0)
    A1 = _block_diag(rows[0].A1, rows[1].A1)
    assert A0 is not None and A1 is not None
    body_states = np.r_[0:nb, half : half + nb]
    A0[np.ix_(body_states, body_states)] += spin_coupling(modes, flight.roll_rate)
    _add_fin_spin(A0, A1, rows[0], body, half, flight.roll_rate)
    n = 2 * half
    if np.array_equal(rows[0].E, rows[1].E) and _mirrored(A0, half) and _mirrored(A1, half):
        # solve the pitch plane's rows and mirror them, so that the channel keeps the form
        # [[X, Y], [-Y, X]] to the bit (its half-size complex solve, docs/spin.md)
        top = np.asarray(np.linalg.solve(rows[0].E, np.hstack([A0[:half], A1[:half]])), dtype=float)
        A0s, A1s = _mirror(top[:, :n], half), _mirror(top[:, n:], half)
    else:  # the planes' rows are built mirrored: only a lost mirror comes here
        E = _block_diag(rows[0].E, rows[1].E)
        assert E is not None
        both = np.asarray(np.linalg.solve(E, np.hstack([A0, A1])), dtype=float)
        A0s, A1s = both[:, :n], both[:, n:]

    def solved_vector(vector: FloatArray | None, index: int) -> FloatArray | None:
        if vector is None:
            return None
        out = np.zeros(n)
        out[index * half : (index + 1) * half] = np.linalg.solve(rows[index].E, vector)
        return out

    controls = [solved_vector(r.control, i) for i, r in enumerate(rows)]
    solved_statics = [solved_vector(r.static, i) for i, r in enumerate(rows)]
    names = (
        *rows[0].names[:nb],
        *(f"pitch_{name}" for name in rows[0].names[nb:]),
        *(yaw_state_name(name) for name in rows[1].names[:nb]),
        *(f"yaw_{name}" for name in rows[1].names[nb:]),
    )
    sensors = [
        None
        if source.sensor_row is None
        else _embed(np.concatenate([source.sensor_row, np.zeros(half - nb)]), half, index)
        for index, source in enumerate(planes)
    ]
    return _plane_airframes(
        flight.speed,
        (A0s, A1s),
        (names, (*rows[0].labels, *rows[1].labels)),
        (_block_diag(rows[0].elastic_stiffness, rows[1].elastic_stiffness),
         _block_diag(rows[0].elastic_aero_stiffness, rows[1].elastic_aero_stiffness)),
        controls,
        sensors,
        (solved_statics[0], solved_statics[1]),
    )  # fmt: skip


def _mirrored(M: FloatArray, half: int) -> bool:
    """Whether ``M`` is ``[[X, Y], [-Y, X]]`` in blocks of ``half``, exactly."""
    return bool(
        np.array_equal(M[half:, half:], M[:half, :half])
        and np.array_equal(M[half:, :half], -M[:half, half:])
    )


def _mirror(top: FloatArray, half: int) -> FloatArray:
    """``[[X, Y], [-Y, X]]`` from its top rows ``[X, Y]``."""
    out = np.empty((2 * half, 2 * half))
    out[:half] = top
    out[half:, :half] = -top[:, half:]
    out[half:, half:] = top[:, :half]
    return out


def _add_fin_spin(
    A0: FloatArray, A1: FloatArray, rows: FinRows, body: BodyRows, half: int, roll_rate: float
) -> None:
    """Add to the unsolved rows of both planes (pitch states from 0, yaw from ``half``) the
    spin's terms of each fin pattern pair ``c = a + i b`` (module notes): the inertia
    ``c'' + 2 i p c' - p^2 c``, the material damping ``2 zeta w (c' + i p c)``, the fin's
    aerodynamic damping ``Q_c (c' + i p c) / u`` and its lift on the body ``L_c (c' + i p c)``.
    Rows are accelerations of their own state (:class:`~servoelastic.model.fin_coupling.
    FinRows`)."""
    p = float(roll_rate)
    cols = np.asarray(body.cols)
    row_scale = 1.0 / (body.scale * body.mult)
    for f, offset in zip(rows.terms, rows.offsets, strict=True):
        n = f.count
        ea, ra = slice(offset, offset + n), slice(offset + n, offset + 2 * n)
        eb, rb = slice(half + ea.start, half + ea.stop), slice(half + ra.start, half + ra.stop)
        # a'' = ... + 2 p b' + p^2 a;  b'' = ... - 2 p a' + p^2 b
        A0[ra, rb] += 2.0 * p * np.eye(n)
        A0[rb, ra] -= 2.0 * p * np.eye(n)
        A0[ra, ea] += p**2 * np.eye(n)
        A0[rb, eb] += p**2 * np.eye(n)
        # damping on (a' - p b, b' + p a): material, then the fin's own aerodynamics
        cross = np.diag(2.0 * f.damping_ratio * f.omega * p)
        A0[ra, eb] += cross
        A0[rb, ea] -= cross
        aero = p * f.damping / f.mass[:, None]
        A1[ra, eb] -= aero
        A1[rb, ea] += aero
        # the fin's lift on the body from its own rate
        lift = p * (f.weight * row_scale)[:, None] * f.lift_rate
        A1[np.ix_(cols, np.arange(eb.start, eb.stop))] -= lift
        A1[np.ix_(cols + half, np.arange(ea.start, ea.stop))] += lift


def _block_diag(a: FloatArray | None, b: FloatArray | None) -> FloatArray | None:
    if a is None or b is None:
        return None
    n, m = a.shape[0], b.shape[0]
    out = np.zeros((n + m, n + m))
    out[:n, :n] = a
    out[n:, n:] = b
    return out


def _prefixed(model: ChannelModel, start: int, prefix: str) -> ChannelModel:
    # the loop states close_loop appended after index ``start`` get the plane's name
    names = [*model.state_names[:start], *(f"{prefix}_{n}" for n in model.state_names[start:])]
    return replace(model, state_names=tuple(names))


def _as_airframe(model: ChannelModel, plane: Airframe) -> Airframe:
    # a model with one loop closed, seen as the airframe the other loop closes around
    extra = model.n_states - plane.A0.shape[0]
    pad = np.zeros(extra)
    sensor = None if plane.sensor_row is None else np.concatenate([plane.sensor_row, pad])
    return Airframe(
        channel=CHANNEL,
        speed=plane.speed,
        A0=model.A0,
        A1=model.A1,
        control=np.concatenate([plane.control, pad]),
        state_names=model.state_names,
        state_labels=model.state_labels,
        sensor_row=sensor,
        elastic_stiffness=plane.elastic_stiffness,
        elastic_aero_stiffness=plane.elastic_aero_stiffness,
        static_control=None
        if plane.static_control is None
        else np.concatenate([plane.static_control, pad]),
    )


def build_pitch_yaw_model(
    modes: ModalResult,
    aero: AeroResult | None,
    flight: Flight,
    loops: dict[str, ControlLoop] | None = None,
    broken: str = "pitch",
    fins: tuple[FlexibleFin, ...] = (),
) -> ChannelModel:
    """The coupled ``pitch_yaw`` channel ``A0 + qbar*A1`` of a spinning vehicle.

    Parameters
    ----------
    modes : ModalResult
        Needs a positive roll inertia when ``flight.roll_rate`` is not zero.
    aero : AeroResult or None
        Per unit dynamic pressure (axisymmetric: the same in both planes).
    flight : Flight
        Speed (m/s) and roll rate (rad/s).
    loops : dict, optional
        ``{"pitch": ControlLoop, "yaw": ControlLoop}`` (either or both; none: open airframe).
    broken : str
        The loop whose break the model carries (``model.loop``: margins, gain study); the
        other loop is closed at its own gain inside ``A0``. Falls back to the loop present.
    fins : tuple of FlexibleFin
        Flexible fin sets (module notes): their patterns' states follow each plane's body
        states, named ``pitch_fin-<set>-<kind>`` and ``yaw_fin-<set>-<kind>``.

    Returns
    -------
    ChannelModel
        ``channel="pitch_yaw"``; states ``alpha, q, zeta_i, zeta_dot_i, beta, r, eta_i,
        eta_dot_i``, then the other loop's states (prefixed ``yaw_``/``pitch_``), then the
        broken loop's.
    """
    if flight.roll_rate != 0.0 and not modes.roll_inertia > 0.0:
        raise ValueError(
            f"flight.roll_rate = {flight.roll_rate!r}: a spinning vehicle needs its roll "
            "inertia (structure.roll_inertia_per_length or point_mass roll_inertia, kg m^2)"
        )
    loops = {k: v for k, v in (loops or {}).items() if k in ("pitch", "yaw")}
    stations = (
        None if "pitch" not in loops else loops["pitch"].sensor_station,
        None if "yaw" not in loops else loops["yaw"].sensor_station,
    )
    commanded = ("pitch" in loops, "yaw" in loops)
    pitch_plane, yaw_plane = pitch_yaw_airframe(modes, aero, flight, stations, fins, commanded)
    planes = {"pitch": pitch_plane, "yaw": yaw_plane}
    if not loops:
        return replace(open_airframe(planes["pitch"]), roll_rate=float(flight.roll_rate))
    if broken not in loops:
        broken = next(iter(loops))
    other = "yaw" if broken == "pitch" else "pitch"
    airframe = planes[broken]
    if other in loops:
        inner = close_loop(planes[other], loops[other])
        inner = _prefixed(inner, planes[other].A0.shape[0], other)
        airframe = _as_airframe(inner, planes[broken])
    start = airframe.A0.shape[0]
    model = _prefixed(close_loop(airframe, loops[broken]), start, broken)
    return replace(model, roll_rate=float(flight.roll_rate))


__all__ = [
    "CHANNEL",
    "build_pitch_yaw_model",
    "gyroscopic_ratio",
    "pitch_yaw_airframe",
    "spin_coupling",
]

"""The pitch plane (and, by symmetry, yaw): rigid ``alpha, q``, bending modes, aerodynamics.

Equations (docs/theory.md, "Equations of motion: pitch and yaw"; ``N`` positive in the
lift sense, ``delta_z`` positive down)::

    m u (alpha' - q)  = -int N ds - F_c
    I q'              =  int (s_cg - s) N ds + (s_cg - s_c) F_c
    M_i (zeta_i'' + 2 mu_i w_i zeta_i' + w_i^2 zeta_i) = -int phi_i N ds - phi_i(s_c) F_c

with ``N = qbar l(s) alpha_loc``, ``alpha_loc = alpha + q (s - s_cg)/u + sum phi_i' zeta_i +
sum phi_i zeta_i'/u`` (point lifts ``c_j`` the same at their stations) and the control force
``F_c = qbar e_c delta`` at ``s_c``. States: ``alpha, q, zeta_1..N, zeta_dot_1..N``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from servoelastic.aero.result import AeroResult
from servoelastic.model.channel import ChannelModel
from servoelastic.model.loop import Airframe, close_loop, open_airframe
from servoelastic.model.quadrature import generalised_matrix, quadrature_rule
from servoelastic.structure.modes import ModalResult
from servoelastic.vehicle import ControlLoop, Flight, FloatArray

if TYPE_CHECKING:
    from servoelastic.model.fin_channels import FlexibleFin
    from servoelastic.propulsion.modal import ThrustTerms


def _shapes(modes: ModalResult, stations: FloatArray) -> tuple[FloatArray, FloatArray]:
    return _shape(modes, stations), _slope(modes, stations)


def _shape(modes: ModalResult, stations: FloatArray) -> FloatArray:
    n = modes.n_bending
    if n == 0 or stations.size == 0:
        return np.zeros((n, stations.size))
    return np.asarray(modes.bending_shape(stations), dtype=float).reshape(n, stations.size)


def _slope(modes: ModalResult, stations: FloatArray) -> FloatArray:
    n = modes.n_bending
    if n == 0 or stations.size == 0:
        return np.zeros((n, stations.size))
    return np.asarray(modes.bending_slope(stations), dtype=float).reshape(n, stations.size)


def pitch_aero_matrix(modes: ModalResult, aero: AeroResult | None, speed: float) -> FloatArray:
    """Generalised aerodynamic matrix ``Q`` per unit dynamic pressure.

    Rows are the test functions ``[1, s - s_cg, phi_1..N]`` (force, arm, modes), columns the
    incidence per state ``[1, (s - s_cg)/u, phi_1'..N', phi_1..N/u]`` (for ``alpha, q,
    zeta, zeta_dot``): ``Q[e, k] = int l T_e G_k ds + sum_j c_j T_e(s_j) G_k(s_j)``, so the
    generalised lift forces are ``qbar * Q @ x``. Units follow the rows and columns (m^2 for
    force per alpha, and so on).
    """
    n = modes.n_bending
    Q = np.zeros((2 + n, 2 + 2 * n))
    if aero is None:
        return Q
    s_cg = modes.cg_station
    s_q, w_q = quadrature_rule(aero.distributed, modes.nodes)
    point_s = np.array([p.station for p in aero.points], dtype=float)
    point_c = np.array([p.normal_force_slope for p in aero.points], dtype=float)
    stations = np.concatenate([s_q, point_s])
    weights = np.concatenate([w_q, point_c])
    phi, slope = _shapes(modes, stations)
    arm = stations - s_cg
    test = np.vstack([np.ones_like(stations), arm, phi])
    incidence = np.vstack([np.ones_like(stations), arm / speed, slope, phi / speed])
    return generalised_matrix(test, incidence, weights)


def pitch_airframe(
    modes: ModalResult,
    aero: AeroResult | None,
    speed: float,
    sensor_station: float | None = None,
    control_channel: str = "pitch",
    thrust: ThrustTerms | None = None,
    aero_matrix: FloatArray | None = None,
) -> Airframe:
    """The open pitch-plane airframe at speed ``speed`` (m/s).

    Parameters
    ----------
    modes : ModalResult
        Mass properties and bending modes (all ``modes.n_bending`` are used).
    aero : AeroResult or None
        Aerodynamics per unit dynamic pressure about ``modes.cg_station``; ``None`` for
        none (the structural and rigid-body limit).
    speed : float
        Flight speed ``u``, m/s.
    sensor_station : float, optional
        Rate-gyro station ``s_r`` (m): the sensed rate ``y = q + sum phi_i'(s_r) zeta_dot_i``.
    control_channel : str
        Whose control inputs drive the plane (``"pitch"``, or ``"yaw"`` for its mirror).
    thrust : ThrustTerms, optional
        The thrust's terms (:func:`servoelastic.propulsion.modal.thrust_terms`): loaded
        generalised stiffness, offset moment, follower force, flight-path term and gimbals,
        all in ``A0``
        (none scales with the dynamic pressure). See docs/thrust.md.
    aero_matrix : ndarray, optional
        ``pitch_aero_matrix(modes, aero, speed)`` when already computed (a study reuses it
        while the shapes, the CG and the aerodynamics are unchanged); computed otherwise.
    """
    if not speed > 0.0:
        raise ValueError(f"speed = {speed!r}: the flight speed must be positive (m/s)")
    n = modes.n_bending
    m, inertia, u = modes.mass, modes.pitch_inertia, speed
    M = np.asarray(modes.bending_generalized_mass, dtype=float)
    w = np.asarray(modes.bending_frequency, dtype=float)
    mu = np.asarray(modes.bending_damping_ratio, dtype=float)
    nx = 2 + 2 * n
    iz = slice(2, 2 + n)
    izd = slice(2 + n, nx)

    A0 = np.zeros((nx, nx))
    A0[0, 1] = 1.0  # alpha' = q (kinematics of w = u alpha in body axes)
    A0[iz, izd] = np.eye(n)
    A0[izd, iz] = -np.diag(w**2)
    A0[izd, izd] = -np.diag(2.0 * mu * w)

    Q = pitch_aero_matrix(modes, aero, u) if aero_matrix is None else aero_matrix
    A1 = np.zeros((nx, nx))
    A1[0, :] = -Q[0] / (m * u)
    A1[1, :] = -Q[1] / inertia
    A1[izd, :] = -Q[2:] / M[:, None]

    control = np.zeros(nx)
    if aero is not None:
        for c in aero.control_inputs(control_channel):
            phi_c = _shape(modes, np.array([c.station]))
            control[0] += -c.effectiveness / (m * u)
            control[1] += (modes.cg_station - c.station) * c.effectiveness / inertia
            control[izd] += -phi_c[:, 0] * c.effectiveness / M

    stiffness = np.diag(M * w**2)
    static_control = None
    if thrust is not None:
        _add_thrust(A0, modes, thrust, u)
        stiffness = stiffness + thrust.stiffness
        if thrust.gimbals:
            static_control = np.zeros(nx)
            for g in thrust.gimbals:  # a lateral force T delta in the lift sense, like a fin
                phi_g = _shape(modes, np.array([g.station]))
                static_control[0] += -thrust.thrust / (m * u)
                static_control[1] += (modes.cg_station - g.station) * thrust.thrust / inertia
                static_control[izd] += -phi_g[:, 0] * thrust.thrust / M

    sensor_row = None
    if sensor_station is not None:
        slope_r = _slope(modes, np.array([float(sensor_station)]))
        sensor_row = np.zeros(nx)
        sensor_row[1] = 1.0
        sensor_row[izd] = slope_r[:, 0]

    names = ("alpha", "q", *(f"zeta_{i + 1}" for i in range(n)),
             *(f"zeta_dot_{i + 1}" for i in range(n)))  # fmt: skip
    labels = ("rigid", "rigid", *(f"bending-{i + 1}" for i in range(n)),
              *(f"bending-{i + 1}" for i in range(n)))  # fmt: skip
    return Airframe(
        channel="pitch",
        speed=u,
        A0=A0,
        A1=A1,
        control=control,
        state_names=names,
        state_labels=labels,
        sensor_row=sensor_row,
        elastic_stiffness=stiffness,
        # restrained elastic problem at alpha = q = 0 and no rates:
        # M zeta'' + K zeta = -qbar Q[phi, phi'] zeta, so A_e = -Q[phi, phi']
        elastic_aero_stiffness=-Q[2:, 2 : 2 + n].copy(),
        static_control=static_control,
    )


def _add_thrust(A0: FloatArray, modes: ModalResult, thrust: ThrustTerms, speed: float) -> None:
    """Add the thrust's terms to ``A0`` in place (states ``alpha, q, zeta, zeta_dot``).

    ``alpha' += -(T - D) alpha / (m u)`` (flight path); the follower's lateral force
    ``F = lateral_force @ zeta`` (N, positive down) at ``s_n`` gives ``alpha' += F / (m u)``;
    the moment of the thrust and drag about the CG,
    ``I q' += T w_e(s_n) - D w_e(0) + (s_n - s_cg) F`` (``offset_moment @ zeta`` for the
    first two: the thrust line and the drag carried off the CG by the bending, follower or
    not); the modal part is in ``thrust.stiffness`` (docs/theory.md, Thrust).
    """
    n = modes.n_bending
    m, inertia = modes.mass, modes.pitch_inertia
    M = np.asarray(modes.bending_generalized_mass, dtype=float)
    iz = slice(2, 2 + n)
    izd = slice(2 + n, 2 + 2 * n)
    A0[0, 0] -= thrust.axial_force / (m * speed)
    A0[0, iz] += thrust.lateral_force / (m * speed)
    arm = thrust.nozzle_station - modes.cg_station
    A0[1, iz] += (thrust.offset_moment + arm * thrust.lateral_force) / inertia
    A0[izd, iz] -= thrust.stiffness / M[:, None]


def build_pitch_model(
    modes: ModalResult,
    aero: AeroResult | None,
    flight: Flight,
    loop: ControlLoop | None = None,
    control_channel: str = "pitch",
    thrust: ThrustTerms | None = None,
    fins: tuple[FlexibleFin, ...] = (),
    aero_matrix: FloatArray | None = None,
) -> ChannelModel:
    """The pitch channel ``A0 + qbar*A1`` (closed loop when ``loop`` is given).

    Parameters
    ----------
    modes : ModalResult
    aero : AeroResult or None
        Per unit dynamic pressure (None: no aerodynamics).
    flight : Flight
        Speed ``u`` (m/s) fixes the model; Mach enters only through ``aero``.
    loop : ControlLoop or None
        The pitch loop; ``None`` for the open airframe without loop states.
    thrust : ThrustTerms or None
        The thrust's terms (``None``: unpowered).
    fins : tuple of FlexibleFin
        Flexible fin sets (:mod:`servoelastic.model.fin_channels`): their pitch patterns'
        modes join the airframe at ``flight.mach``.
    aero_matrix : ndarray, optional
        :func:`pitch_aero_matrix` if already computed (:func:`pitch_airframe`).

    Returns
    -------
    ChannelModel
        States ``alpha, q, zeta_i, zeta_dot_i``, the fins' ``fin-<set>-<kind>`` and
        ``fin-<set>-<kind>_dot``, then actuator, sensor, compensator states.
    """
    airframe = pitch_airframe(
        modes,
        aero,
        flight.speed,
        None if loop is None else loop.sensor_station,
        control_channel=control_channel,
        thrust=thrust,
        aero_matrix=aero_matrix,
    )
    if fins:
        from servoelastic.model.fin_channels import couple_pitch

        airframe = couple_pitch(
            airframe, modes, fins, flight.mach, control_channel, closed=loop is not None
        )
    if loop is None:
        return open_airframe(airframe)
    return close_loop(airframe, loop)


__all__ = ["build_pitch_model", "pitch_aero_matrix", "pitch_airframe"]

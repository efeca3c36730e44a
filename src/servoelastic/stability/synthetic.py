"""Small synthetic channel models with known answers, for tests, docs and benchmarks.

None of these is a vehicle; each isolates one phenomenon the stability core must get right:
a coalescence flutter with a divergence (a two-degree-of-freedom section), a "hump" mode that
goes unstable and recovers, structural zero roots, random stable/unstable pencils, and a
vehicle-sized loop (rigid pitch, bending modes, actuator, sensor) for timing.
"""

from __future__ import annotations

import numpy as np

from servoelastic.model.channel import ChannelModel, LoopBreak
from servoelastic.vehicle import FloatArray


def section_model(
    heave_frequency: float = 10.0,
    pitch_frequency: float = 25.0,
    coupling: float = 0.01,
    moment_slope: float = 0.5,
    damping: float = 0.2,
) -> ChannelModel:
    """A two-degree-of-freedom section, ``x'' + C x' + (K - qbar E) x = 0``.

    ``K = diag(wh^2, wp^2)`` (rad/s)^2, ``E = [[0, coupling], [0, moment_slope]]`` per Pa (the
    lift and moment depend on the pitch angle only), ``C = damping * I`` 1/s. Its divergence
    is exact: ``det(K - qbar E) = wh^2 (wp^2 - qbar * moment_slope) = 0``, so
    ``qbar_D = wp^2 / moment_slope``; the first-order roots are ``-damping/2 +- ...``.
    States: heave, pitch, their rates; labels ``bending-1`` and ``torsion-1``.
    """
    K = np.diag([heave_frequency**2, pitch_frequency**2])
    E = np.array([[0.0, coupling], [0.0, moment_slope]])
    C = damping * np.eye(2)
    zero = np.zeros((2, 2))
    A0 = np.block([[zero, np.eye(2)], [-K, -C]])
    A1 = np.block([[zero, zero], [E, zero]])
    return ChannelModel(
        channel="pitch",
        speed=1.0,
        A0=A0,
        A1=A1,
        state_names=("heave", "pitch", "heave_rate", "pitch_rate"),
        state_labels=("bending-1", "torsion-1", "bending-1", "torsion-1"),
        elastic_stiffness=K,
        elastic_aero_stiffness=E,
    )


def hump_model(
    frequency: float = 30.0,
    detuning: float = 4.0,
    detuning_slope: float = 0.01,
    coupling: float = 1.0,
    damping: float = 0.5,
) -> ChannelModel:
    """Two modes whose frequencies cross as ``qbar`` rises, with a non-conservative coupling:
    one pair goes unstable near the crossing and recovers after it.

    In complex form ``z' = M z`` with ``M = [[-d + i a, c], [c, -d + i b]]``,
    ``a = w + delta(qbar)``, ``b = w - delta(qbar)``, ``delta = detuning - slope*qbar``
    (rad/s), so ``lambda = -d + i w +- sqrt(c^2 - delta^2)``: unstable exactly while
    ``delta^2 < c^2 - d^2``, i.e. for ``qbar`` in
    ``[(detuning - r)/slope, (detuning + r)/slope]`` with ``r = sqrt(c^2 - d^2)``, at the
    frequency ``w`` (rad/s). The real 4-state form ``[[Re M, -Im M], [Im M, Re M]]`` carries
    ``M`` and its conjugate, so the roots come in conjugate pairs.
    """
    re0 = np.array([[-damping, coupling], [coupling, -damping]])
    im0 = np.diag([frequency + detuning, frequency - detuning])
    im1 = np.diag([-detuning_slope, detuning_slope])
    zero = np.zeros((2, 2))
    A0 = np.block([[re0, -im0], [im0, re0]])
    A1 = np.block([[zero, -im1], [im1, zero]])
    return ChannelModel(
        channel="pitch",
        speed=1.0,
        A0=A0,
        A1=A1,
        state_names=("x1", "x2", "y1", "y2"),
        state_labels=("bending-1", "bending-2", "bending-1", "bending-2"),
    )


def hump_crossings(model_args: dict[str, float] | None = None) -> tuple[float, float, float]:
    """Exact onset and recovery ``qbar`` (Pa) and frequency (Hz) of :func:`hump_model`."""
    args = {
        "frequency": 30.0,
        "detuning": 4.0,
        "detuning_slope": 0.01,
        "coupling": 1.0,
        "damping": 0.5,
    }
    args.update(model_args or {})
    r = np.sqrt(args["coupling"] ** 2 - args["damping"] ** 2)
    slope = args["detuning_slope"]
    return (
        float((args["detuning"] - r) / slope),
        float((args["detuning"] + r) / slope),
        float(args["frequency"] / (2 * np.pi)),
    )


def with_held_integrator(model: ChannelModel, seed: int = 0, feedback: float = 0.1) -> ChannelModel:
    """Append a state that integrates the rate of a fixed combination of the others and
    feeds back into them: ``x_I' = u^T x'``. Then ``x_I - u^T x`` is constant for every
    ``qbar`` (a common left null vector), exactly the structural zero of docs/theory.md,
    "Structural zero roots".
    Also append an angle nothing depends on (a common right null vector). With
    ``feedback = 0`` the integrator does not act back, so the other roots are exactly the
    original model's."""
    rng = np.random.default_rng(seed)
    n = model.n_states
    u = rng.normal(size=n)
    b = rng.normal(size=n) * feedback * np.linalg.norm(model.A0) / np.sqrt(n)
    c = rng.normal(size=n + 1)

    def extend(A: FloatArray, with_b: bool) -> FloatArray:
        col = b[:, None] if with_b else np.zeros((n, 1))
        core = np.hstack([A, col])
        integ = u @ core
        full = np.vstack([core, integ[None, :]])
        return np.pad(full, ((0, 1), (0, 1)))

    A0 = extend(model.A0, True)
    A1 = extend(model.A1, False)
    A0[-1, :-1] = c  # the angle integrates a combination of the states; nothing reads it
    return ChannelModel(
        channel=model.channel,
        speed=model.speed,
        A0=A0,
        A1=A1,
        state_names=(*model.state_names, "integrator", "angle"),
        state_labels=(*model.state_labels, "actuator", "rigid"),
        elastic_stiffness=model.elastic_stiffness,
        elastic_aero_stiffness=model.elastic_aero_stiffness,
    )


def random_model(seed: int, n_modes: int = 3, unstable: bool = False) -> ChannelModel:
    """Random lightly damped oscillators with a random aerodynamic coupling ``qbar*A1``.

    Second order, ``n_modes`` modes with frequencies 1..20 rad/s and damping ratios
    0.01..0.1; ``A1`` random in stiffness and damping, scaled so that over
    ``qbar`` in [0, 1] Pa roots move by the order of the frequencies; ``unstable`` makes
    the first mode negatively damped at ``qbar = 0``.
    """
    rng = np.random.default_rng(seed)
    w = np.sort(rng.uniform(1.0, 20.0, n_modes))
    zeta = rng.uniform(0.01, 0.1, n_modes)
    if unstable:
        zeta[0] = -0.05
    K = np.diag(w**2)
    C = np.diag(2 * zeta * w)
    scale = float(np.mean(w**2))
    E = rng.normal(size=(n_modes, n_modes)) * scale * 0.5
    D = rng.normal(size=(n_modes, n_modes)) * np.mean(w) * 0.1
    zero = np.zeros((n_modes, n_modes))
    eye = np.eye(n_modes)
    A0 = np.block([[zero, eye], [-K, -C]])
    A1 = np.block([[zero, zero], [E, D]])
    labels = tuple(f"bending-{i + 1}" for i in range(n_modes))
    return ChannelModel(
        channel="pitch",
        speed=1.0,
        A0=A0,
        A1=A1,
        state_names=tuple(f"q{i + 1}" for i in range(n_modes))
        + tuple(f"q{i + 1}_rate" for i in range(n_modes)),
        state_labels=labels + labels,
    )


def permuted(model: ChannelModel, order: np.ndarray) -> ChannelModel:
    """The same model with its states reordered (``x_new = x[order]``)."""
    P = np.eye(model.n_states)[order]
    loop = model.loop
    if loop is not None:
        loop = LoopBreak(
            A0=P @ loop.A0 @ P.T, A1=P @ loop.A1 @ P.T, B=P @ loop.B, C=loop.C @ P.T, gain=loop.gain
        )
    return ChannelModel(
        channel=model.channel,
        speed=model.speed,
        A0=P @ model.A0 @ P.T,
        A1=P @ model.A1 @ P.T,
        state_names=tuple(model.state_names[i] for i in order),
        state_labels=tuple(model.state_labels[i] for i in order),
        loop=loop,
        elastic_stiffness=model.elastic_stiffness,
        elastic_aero_stiffness=model.elastic_aero_stiffness,
    )


def vehicle_like_model(bending_modes: int = 6, gain: float = 1.0) -> ChannelModel:
    """A pitch channel the size of a six-mode vehicle, with the paper's loop structure.

    Rigid ``alpha, q`` (statically unstable for ``qbar > 0``: a divergence), ``bending_modes``
    modes (20, 55, 105, ... Hz, damping 0.02) with slope/shape coupling to the aerodynamics,
    an actuator ``k_A/(s (1 + tau s))`` (tau 0.002 s) and a rate sensor
    ``k_R s / (1 + 2 zeta s/w_n + s^2/w_n^2)`` (k_R 0.13, zeta 0.7, w_n 60 rad/s), broken at
    the actuator command. The coefficients are made up, not a vehicle; the size
    (2 + 2N + 4 states) and the structural zero of Trap 1 are the point.
    """
    n = bending_modes
    u = 600.0
    w = 2 * np.pi * np.array([20.0 * (1 + 1.75 * i) ** 1.3 for i in range(n)])
    zeta = np.full(n, 0.02)
    rng = np.random.default_rng(7)
    slope_coupling = rng.normal(size=n) * 2e-3  # generalised force per unit alpha per Pa
    shape_coupling = rng.normal(size=(n, n)) * 1e-3
    control_shape = rng.normal(size=n) * 2e-3
    gyro_slope = rng.normal(size=n) * 0.5
    size = 2 + 2 * n + 4
    A0 = np.zeros((size, size))
    A1 = np.zeros((size, size))
    ia, iq = 0, 1
    iz = slice(2, 2 + n)
    izd = slice(2 + n, 2 + 2 * n)
    i_int, i_act, i_s1, i_s2 = 2 + 2 * n, 3 + 2 * n, 4 + 2 * n, 5 + 2 * n
    # rigid pitch: alpha' = q - (L/(m u)) qbar alpha, q' = (M/I) qbar alpha
    A0[ia, iq] = 1.0
    A1[ia, ia] = -2e-5
    A1[iq, ia] = 4e-4  # statically unstable
    A1[ia, iz] = -1e-6 * rng.normal(size=n)
    A1[iq, iz] = 1e-5 * rng.normal(size=n)
    # elastic modes
    A0[iz, izd] = np.eye(n)
    A0[izd, iz] = -np.diag(w**2)
    A0[izd, izd] = -np.diag(2 * zeta * w)
    A1[izd, ia] = slope_coupling * 50
    A1[izd, iz] = shape_coupling * 50
    A1[izd, izd] = -np.diag(np.abs(shape_coupling.diagonal())) / u
    # actuator: integrator then lag -> deflection; the deflection loads rigid and elastic states
    tau = 0.002
    A0[i_int, i_int] = 0.0
    A0[i_act, i_int] = 1.0 / tau
    A0[i_act, i_act] = -1.0 / tau
    A1[ia, i_act] = -1e-5
    A1[iq, i_act] = -6e-4
    A1[izd, i_act] = control_shape * 50
    # rate sensor: second-order filter of y = q + sum phi'(s_r) zeta_dot, output k_R*s*filter
    wn, zs, k_r = 60.0, 0.7, 0.13
    A0[i_s1, i_s2] = 1.0
    A0[i_s2, i_s1] = -(wn**2)
    A0[i_s2, i_s2] = -2 * zs * wn
    A0[i_s2, iq] = wn**2
    A0[i_s2, izd] = gyro_slope * wn**2
    B = np.zeros((size, 1))
    B[i_int, 0] = 1.0  # the actuator command drives the integrator
    C = np.zeros((1, size))
    C[0, i_s2] = k_r  # k_R * d/dt(filtered y): the sensor's zero at s = 0
    loop = LoopBreak(A0=A0, A1=A1, B=B, C=C, gain=gain)
    labels = (
        ("rigid", "rigid")
        + tuple(f"bending-{i + 1}" for i in range(n)) * 2
        + ("actuator", "actuator", "sensor", "sensor")
    )
    names = (
        "alpha",
        "pitch_rate",
        *(f"bending_{i + 1}" for i in range(n)),
        *(f"bending_{i + 1}_rate" for i in range(n)),
        "actuator_integral",
        "deflection",
        "sensor_1",
        "sensor_2",
    )
    return ChannelModel(
        channel="pitch",
        speed=u,
        A0=A0 + gain * (B @ C),
        A1=A1,
        state_names=names,
        state_labels=labels,
        loop=loop,
        elastic_stiffness=np.diag(w**2),
        elastic_aero_stiffness=50 * np.diag(np.abs(shape_coupling.diagonal())),
    )


__all__ = [
    "hump_crossings",
    "hump_model",
    "permuted",
    "random_model",
    "section_model",
    "vehicle_like_model",
    "with_held_integrator",
]

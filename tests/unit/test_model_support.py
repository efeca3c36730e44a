"""Test helpers for the model tests (no tests here): an independent Hermite beam FE, a
ModalResult built from it, hand-made AeroResults and the paper's loop.

Nothing here imports ``servoelastic.structure`` or ``servoelastic.aero.model``: the model
tests must not depend on the engineers building those (only on their data contracts).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from servoelastic.aero.result import (
    AeroResult,
    ControlInput,
    PiecewiseLinear,
    PointLift,
    RollDamper,
)
from servoelastic.structure.modes import ModalResult
from servoelastic.vehicle import ControlLoop, TransferFunction

#: The paper's loop (Eq. 19): G1 = 1/(s(1 + 0.002 s)), H = 0.13 s/(1 + 1.4 s/60 + s^2/3600).
SEED_ACTUATOR = TransferFunction((1.0,), (0.002, 1.0, 0.0))
SEED_SENSOR = TransferFunction((0.13, 0.0), (1.0 / 3600.0, 1.4 / 60.0, 1.0))


def seed_loop(channel: str = "pitch", gain: float = 0.025, sensor_station: float = 1.0,
              compensator: tuple[TransferFunction, ...] = ()) -> ControlLoop:  # fmt: skip
    return ControlLoop(channel, gain, SEED_ACTUATOR, SEED_SENSOR, sensor_station, compensator)


# ---------------------------------------------------------------- Hermite beam FE
def hermite(xi: np.ndarray, h: float) -> np.ndarray:
    """Cubic Hermite shape functions [N1, N1', N2, N2'] (rows) at local xi in [0, 1]."""
    return np.array(
        [1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3), 3 * xi**2 - 2 * xi**3,
         h * (-(xi**2) + xi**3)]
    )  # fmt: skip


def hermite_d1(xi: np.ndarray, h: float) -> np.ndarray:
    return np.array(
        [(-6 * xi + 6 * xi**2) / h, 1 - 4 * xi + 3 * xi**2, (6 * xi - 6 * xi**2) / h,
         -2 * xi + 3 * xi**2]
    )  # fmt: skip


def hermite_d2(xi: np.ndarray, h: float) -> np.ndarray:
    return np.array(
        [(-6 + 12 * xi) / h**2, (-4 + 6 * xi) / h, (6 - 12 * xi) / h**2, (-2 + 6 * xi) / h]
    )


@dataclass(frozen=True)
class Beam:
    """Free-free Euler-Bernoulli beam FE: dofs [w0, w0', w1, w1', ...] (w down)."""

    nodes: np.ndarray
    M: np.ndarray
    K: np.ndarray

    def locate(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = np.atleast_1d(np.asarray(s, dtype=float))
        e = np.clip(np.searchsorted(self.nodes, s, side="right") - 1, 0, self.nodes.size - 2)
        h = self.nodes[e + 1] - self.nodes[e]
        return e, (s - self.nodes[e]) / h, h

    def interpolation(self, s: np.ndarray, derivative: int = 0) -> np.ndarray:
        """Matrix (len(s), ndof) giving w (or w') at stations from the dofs."""
        e, xi, h = self.locate(s)
        out = np.zeros((e.size, 2 * self.nodes.size))
        fn = (hermite, hermite_d1)[derivative]
        for k in range(e.size):
            out[k, 2 * e[k] : 2 * e[k] + 4] = fn(xi[k : k + 1], h[k])[:, 0]
        return out


def beam(stations, mass_per_length, bending_stiffness, elements=60,
         point_masses=()) -> Beam:  # fmt: skip
    """Consistent-mass Hermite beam with tables linear between ``stations`` and point
    masses ``(station, mass, pitch_inertia)`` at any station (through the shape functions)."""
    stations = np.asarray(stations, float)
    nodes = np.unique(np.concatenate([np.linspace(stations[0], stations[-1], elements + 1),
                                      stations]))  # fmt: skip
    n = nodes.size
    M = np.zeros((2 * n, 2 * n))
    K = np.zeros((2 * n, 2 * n))
    x, wq = np.polynomial.legendre.leggauss(6)
    for e in range(n - 1):
        h = nodes[e + 1] - nodes[e]
        xi = 0.5 * (x + 1)
        s = nodes[e] + h * xi
        m = np.interp(s, stations, mass_per_length)
        ei = np.interp(s, stations, bending_stiffness)
        N = hermite(xi, h)
        B = hermite_d2(xi, h)
        idx = slice(2 * e, 2 * e + 4)
        M[idx, idx] += (N * (0.5 * h * wq * m)) @ N.T
        K[idx, idx] += (B * (0.5 * h * wq * ei)) @ B.T
    b = Beam(nodes, M, K)
    for station, mass, inertia in point_masses:
        Nw = b.interpolation(np.array([station]))
        Nt = b.interpolation(np.array([station]), 1)
        M += mass * Nw.T @ Nw + inertia * Nt.T @ Nt
    return Beam(nodes, M, K)


@dataclass(frozen=True)
class BeamModes(ModalResult):
    """A ModalResult whose shapes are evaluated here (independent of servoelastic.structure)."""

    def _eval(self, station, derivative):  # type: ignore[no-untyped-def]
        s = np.atleast_1d(np.asarray(station, dtype=float))
        dummy = Beam(self.nodes, np.zeros((0, 0)), np.zeros((0, 0)))
        return self.bending_dofs @ dummy.interpolation(s, derivative).T

    def bending_shape(self, station):  # type: ignore[no-untyped-def, override]
        return self._eval(station, 0)

    def bending_slope(self, station):  # type: ignore[no-untyped-def, override]
        return self._eval(station, 1)

    def torsion_twist(self, station):  # type: ignore[no-untyped-def, override]
        s = np.atleast_1d(np.asarray(station, dtype=float))
        return np.array([np.interp(s, self.nodes, d) for d in self.torsion_dofs]).reshape(
            self.torsion_dofs.shape[0], s.size
        )


def rigid_vectors(b: Beam, cg: float) -> np.ndarray:
    r = np.zeros((2 * b.nodes.size, 2))
    r[0::2, 0] = 1.0
    r[0::2, 1] = b.nodes - cg
    r[1::2, 1] = 1.0
    return r


def beam_modes(b: Beam, n_bending: int, damping_ratio: float = 0.0, roll_inertia: float = 0.0,
               torsion: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None,
               torsion_damping_ratio: float = 0.0) -> BeamModes:  # fmt: skip
    """Free-free modes of ``b`` (mass-orthogonal to rigid motion: mean axes), shapes scaled
    to max |w| = 1 at the nodes. ``torsion = (frequencies, inertias, nodal twists)``."""
    heave = rigid_vectors(b, 0.0)[:, 0]
    mass = heave @ b.M @ heave
    about_nose = rigid_vectors(b, 0.0)[:, 1]
    cg = float(heave @ b.M @ about_nose / mass)
    pitch = rigid_vectors(b, cg)[:, 1]
    inertia = float(pitch @ b.M @ pitch)
    values, vectors = scipy.linalg.eigh(b.K, b.M)
    vectors = vectors[:, 2 : 2 + n_bending]  # the two rigid modes come first
    freq = np.sqrt(np.abs(values[2 : 2 + n_bending]))
    for i in range(vectors.shape[1]):
        v = vectors[:, i]
        vectors[:, i] = v / v[0::2][np.argmax(np.abs(v[0::2]))]
    gm = np.einsum("ji,jk,ki->i", vectors, b.M, vectors)
    if torsion is None:
        tf_, ti, td = np.zeros(0), np.zeros(0), np.zeros((0, b.nodes.size))
    else:
        tf_, ti, td = torsion
    return BeamModes(
        mass=float(mass), cg_station=cg, pitch_inertia=inertia, roll_inertia=roll_inertia,
        first_station=float(b.nodes[0]), last_station=float(b.nodes[-1]), nodes=b.nodes,
        bending_frequency=freq, bending_damping_ratio=np.full(freq.size, damping_ratio),
        bending_generalized_mass=gm, bending_dofs=vectors.T.copy(),
        torsion_frequency=np.asarray(tf_, float),
        torsion_damping_ratio=np.full(len(tf_), torsion_damping_ratio),
        torsion_generalized_inertia=np.asarray(ti, float), torsion_dofs=np.asarray(td, float),
    )  # fmt: skip


def uniform_torsion(nodes: np.ndarray, length: float, n: int, roll_inertia_per_length: float,
                    gj: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """Exact free-free torsion modes of a uniform shaft: theta_k = cos(k pi s/L),
    W_k = k pi/L sqrt(GJ/i_x), J_k = i_x L/2."""
    k = np.arange(1, n + 1)
    freq = k * np.pi / length * np.sqrt(gj / roll_inertia_per_length)
    inertia = np.full(n, roll_inertia_per_length * length / 2.0)
    twist = np.cos(np.outer(k, nodes) * np.pi / length)
    return freq, inertia, twist


def uniform_vehicle(n_bending: int = 3, damping_ratio: float = 0.02, elements: int = 40,
                    torsion_modes: int = 0) -> BeamModes:  # fmt: skip
    """A 5 m uniform beam, 40 kg/m, EI = 2e6 N m^2, i_x = 0.5 kg m, GJ = 1.5e6 N m^2."""
    b = beam([0.0, 5.0], [40.0, 40.0], [2e6, 2e6], elements=elements)
    torsion = uniform_torsion(b.nodes, 5.0, torsion_modes, 0.5, 1.5e6) if torsion_modes else None
    return beam_modes(b, n_bending, damping_ratio, roll_inertia=0.5 * 5.0, torsion=torsion,
                      torsion_damping_ratio=0.03)  # fmt: skip


# ---------------------------------------------------------------- hand-made aerodynamics
def make_aero(cg: float, distributed: PiecewiseLinear | None = None,
              points: tuple[PointLift, ...] = (), controls: tuple[ControlInput, ...] = (),
              dampers: tuple[RollDamper, ...] = ()) -> AeroResult:  # fmt: skip
    """An AeroResult with the Table 1 sums computed here (x = s_cg - s)."""
    if distributed is None:
        distributed = PiecewiseLinear(np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0))
    L = distributed.integrate() + sum(p.normal_force_slope for p in points)
    M = distributed.integrate(lambda s: cg - s) + sum(
        (cg - p.station) * p.normal_force_slope for p in points
    )
    I_ = distributed.integrate(lambda s: (cg - s) ** 2) + sum(
        (cg - p.station) ** 2 * p.normal_force_slope for p in points
    )
    xcp = cg - M / L if L else cg
    return AeroResult(
        mach=2.0, cg_station=cg, reference_diameter=0.3, distributed=distributed,
        points=points, controls=controls, roll_dampers=dampers, fin_sets=(),
        normal_force_slope=L, M_alpha=M, I_alpha=I_, center_of_pressure_station=xcp,
        static_margin_calibers=(xcp - cg) / 0.3, body_normal_force_slope=distributed.integrate(),
        body_center_of_pressure_station=xcp,
    )  # fmt: skip


def nose_lift(length: float = 1.0, radius: float = 0.15) -> PiecewiseLinear:
    """Slender-body l = 2 dS/ds of a conical nose: 4 pi R^2 s / L_n^2 on [0, L_n]."""
    return PiecewiseLinear(np.array([0.0]), np.array([length]), np.array([0.0]),
                           np.array([4 * np.pi * radius**2 / length]))  # fmt: skip


def tail_aero(cg: float, tail: float = 4.8, fin_slope: float = 0.12,
              control: float = 0.05, damping: float = 0.004) -> AeroResult:  # fmt: skip
    """Nose + tail fins (pitch/yaw/roll control at the fins) for a 5 m vehicle."""
    return make_aero(
        cg, nose_lift(),
        points=(PointLift("fins", tail, fin_slope),),
        controls=(ControlInput("fins", "pitch", tail, control),
                  ControlInput("fins", "yaw", tail, control),
                  ControlInput("fins", "roll", tail, 0.01)),
        dampers=(RollDamper("fins", tail, damping),),
    )  # fmt: skip

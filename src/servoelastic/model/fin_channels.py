"""The flexible fin sets of a vehicle in its pitch (and yaw) and roll channels (docs/theory.md,
"Flexible fins coupled with the body").

Each panel's root is carried by the body as a rigid section at the fin's station ``s_f``
(mid-root chord): in pitch its plunge ``w_e(s_f)`` and slope ``w_e'(s_f)`` (plus the rigid
heave and pitch), in roll its roll angle and twist ``theta(s_f)``. On the panel (``x`` aft
from the root leading edge at ``s_le``, ``y`` outward, body radius ``r`` at ``s_f``) that
motion along the fin's ``+w`` is linear in ``x`` and ``y``, written as the rows of ``Psi``
(coefficients of ``1, x, y``) for each generalised acceleration of the body, and the
incidence it gives the panel as the rows of ``Inc`` for each body state:

- pitch (``+w`` up, the lift sense; the pattern ``c_k = cos phi_k``: the panels lifting in
  the pitch plane bend together, ``n_p = sum c_k^2``, the rigid fins' projection factor):
  ``Psi = -[1, 0, 0; s_le - s_cg, 1, 0; phi_j(s_f) + (s_le - s_f) phi_j'(s_f), phi_j'(s_f),
  0]`` (down is minus up), incidence ``alpha + q (s - s_cg)/u + phi_j'(s_f) zeta_j +
  (phi_j(s_f) + (s - s_f) phi_j'(s_f)) zeta_dot_j / u``, and the hinge rotor turns with the
  section's slope (``q' + phi_j'(s_f) zeta_j''``);
- roll (``+w`` in the ``p`` sense; every panel the same, ``n_p = N``):
  ``Psi = [r, 0, 1; r theta_j(s_f), 0, theta_j(s_f)]``, incidence
  ``-(r + y)(p + theta_j(s_f) gamma_dot_j) / u`` (a roll angle changes no incidence).

The carried incidence loads the modes with the steady factor ``a_k = 4/beta`` on every term
(as the body's quasi-steady rigid-fin lift does), the fin's own deflection with the fin's
law (``a_k`` on its slope, ``a_c`` on its velocity, :mod:`servoelastic.fins.aero`). Below
Mach 1.2 there is no fin aerodynamics yet: the modes join by inertia and structure only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from servoelastic.fins.aero import SUPERSONIC_MIN_MACH, pressure_factors
from servoelastic.fins.coupling import FinCouplingIntegrals, fin_set_coupling
from servoelastic.model.fin_coupling import BodyRows, FinTerms, couple_fins
from servoelastic.model.loop import Airframe
from servoelastic.structure.modes import ModalResult
from servoelastic.vehicle import FloatArray, Vehicle


@dataclass(frozen=True)
class FlexibleFin:
    """A flexible fin set as the channel models take it.

    Attributes
    ----------
    name : str
        The fin set's name.
    index : int
        Its place among ``[[aerodynamics.fin_set]]`` (for messages).
    panels : int
        Number of panels ``N``.
    root_leading_edge, root_chord : float
        Station of the root leading edge and the root chord, m.
    body_radius : float
        Body radius at the fin's station, m.
    control : tuple of str
        The channels whose deflection turns the panels.
    integrals : FinCouplingIntegrals
        The panel's modes and planform integrals.
    states : int or None
        How many of the modes (the lowest) are states (``plate.coupled_modes``; the others
        stay in the restrained problem only, docs/fins.md "Reduced coupled basis"); ``None``:
        all.
    """

    name: str
    index: int
    panels: int
    root_leading_edge: float
    root_chord: float
    body_radius: float
    control: tuple[str, ...]
    integrals: FinCouplingIntegrals
    states: int | None = None

    @property
    def station(self) -> float:
        """``s_f``, the fin's station: mid-root chord, m."""
        return self.root_leading_edge + 0.5 * self.root_chord


def flexible_fins(vehicle: Vehicle) -> tuple[FlexibleFin, ...]:
    """The vehicle's fin sets whose plate is coupled (``plate.coupled = true``), in case-file
    order; the other plates are judged by the isolated fin analysis only."""
    from servoelastic.aero.body import body_radius_at

    aero = vehicle.aerodynamics
    if aero is None:
        return ()
    out = []
    for index, fs in enumerate(aero.fin_sets):
        if fs.plate is None or not fs.plate.coupled:
            continue
        station = fs.root_leading_edge + 0.5 * fs.root_chord
        radius = 0.0 if aero.body is None else body_radius_at(aero.body, station)
        integrals = fin_set_coupling(fs)
        out.append(
            FlexibleFin(
                fs.name, index, fs.panels, fs.root_leading_edge, fs.root_chord, radius, fs.control,
                integrals, fs.plate.coupled_count,
            )
        )  # fmt: skip
    return tuple(out)


def _factors(mach: float) -> tuple[float, float]:
    # supersonic only: below Mach 1.2 (the doublet lattice's range included) the coupled
    # modes join by inertia and structure only (module notes)
    return pressure_factors(mach) if mach >= SUPERSONIC_MIN_MACH else (0.0, 0.0)


def _terms(
    fin: FlexibleFin,
    weight: float,
    psi: FloatArray,
    rotor: FloatArray,
    incidence: FloatArray,
    speed: float,
    mach: float,
    commanded: bool,
) -> FinTerms:
    """The terms of one pattern from the body's carried motion ``psi`` (nk, 3), the rotor's
    carried rotation ``rotor`` (nk,) and the carried incidence ``incidence`` (nx, 3)."""
    data = fin.integrals
    modes = data.modes
    a_k, a_c = _factors(mach)
    rotation = data.rotation
    hinged = data.hinge_stiffness > 0.0
    n = modes.count
    control = np.zeros(n)
    control_static = np.zeros(n)
    control_body = np.zeros(psi.shape[0])
    kept = n if fin.states is None else min(fin.states, n)
    if commanded and hinged and "rotation-1" not in modes.kinds[:kept]:
        key, count = ("modes", n) if kept == n else ("coupled_modes", kept)
        raise ValueError(
            f"aerodynamics.fin_set[{fin.index}].plate.{key} = {count}: the hinged control fin "
            f"{fin.name!r} turns through its actuator spring, but its rotation mode (rotation-1) "
            f"is not among the modes kept: raise plate.{key} until `servoelastic modes` lists "
            "rotation-1 (or make the plate clamped)"
        )
    if commanded and hinged:
        # the actuator's spring k (theta - delta) carries the command; the rigid fins' control
        # force stays on the body, so the strip lift of the commanded rotation comes off it
        control_static = data.hinge_stiffness * rotation
        control_body = -a_k * psi @ data.planform_moments
    elif commanded:
        # a clamped control fin turns rigidly as commanded: the rotation's load on the plate
        control = a_k * data.area_moments[:, 0]
    return FinTerms(
        name=f"fin-{fin.name}",
        kinds=tuple(modes.kinds),
        mass=np.asarray(modes.generalized_mass, dtype=float),
        omega=np.asarray(modes.frequencies, dtype=float),
        damping_ratio=float(modes.damping_ratio),
        weight=weight,
        inertia=data.mass_moments @ psi.T + data.hinge_inertia * np.outer(rotation, rotor),
        lift=-a_k * psi @ data.slope_moments.T,
        lift_rate=-(a_c / speed) * psi @ data.area_moments.T,
        carried=a_k * data.area_moments @ incidence.T,
        stiffness=-a_k * data.slope,
        damping=-(a_c / speed) * data.gram,
        control=control,
        control_static=control_static,
        control_body=control_body,
        where=f"aerodynamics.fin_set[{fin.index}]",
        states=fin.states,
    )


def _pitch_projection(panels: int) -> float:
    from servoelastic.aero.fin_set import projection_factor

    return projection_factor(panels)


def pitch_body_rows(modes: ModalResult, speed: float) -> BodyRows:
    """Pitch states ``alpha, q, zeta, zeta_dot``: ``a = [u (alpha' - q), q', zeta'']``."""
    n = modes.n_bending
    nx = 2 + 2 * n
    extra = np.zeros((2 + n, nx))
    extra[0, 1] = -speed
    return BodyRows(
        cols=(0, 1, *range(2 + n, nx)),
        mult=np.array([speed, 1.0, *np.ones(n)]),
        scale=np.array([modes.mass, modes.pitch_inertia, *modes.bending_generalized_mass]),
        extra=extra,
        elastic=tuple(range(2, 2 + n)),
        elastic_states=tuple(range(2, 2 + n)),
        names=("heave", "pitch", *(f"bending-{j + 1}" for j in range(n))),
        units=("kg", "kg m^2", *("kg",) * n),
    )


def pitch_fin_terms(
    fin: FlexibleFin,
    modes: ModalResult,
    speed: float,
    mach: float,
    control_channel: str,
    closed: bool = True,
) -> FinTerms:
    """The pitch pattern of ``fin`` (yaw is its mirror) at ``speed`` (m/s) and ``mach``;
    ``closed``: the channel's loop is closed (a control fin is then commanded)."""
    n = modes.n_bending
    s_f, s_le, s_cg = fin.station, fin.root_leading_edge, modes.cg_station
    phi = np.zeros(n)
    slope = np.zeros(n)
    if n:
        phi = np.asarray(modes.bending_shape(np.array([s_f])), dtype=float).reshape(n)
        slope = np.asarray(modes.bending_slope(np.array([s_f])), dtype=float).reshape(n)
    plunge = phi + (s_le - s_f) * slope  # the carried section's plunge at x = 0
    down = np.zeros((2 + n, 3))  # carried motion, positive down, per a_k
    down[0, 0] = 1.0
    down[1, :2] = (s_le - s_cg, 1.0)
    down[2:, 0], down[2:, 1] = plunge, slope
    rotor = np.array([0.0, 1.0, *slope])
    incidence = np.zeros((2 + 2 * n, 3))
    incidence[0, 0] = 1.0
    incidence[1, :2] = ((s_le - s_cg) / speed, 1.0 / speed)
    incidence[2 : 2 + n, 0] = slope
    incidence[2 + n :, 0], incidence[2 + n :, 1] = plunge / speed, slope / speed
    return _terms(
        fin, _pitch_projection(fin.panels), -down, rotor, incidence, speed, mach,
        closed and control_channel in fin.control,
    )  # fmt: skip


def roll_body_rows(modes: ModalResult) -> BodyRows:
    """Roll states ``p, gamma, gamma_dot``: ``a = [p', gamma'']``."""
    n = modes.n_torsion
    return BodyRows(
        cols=(0, *range(1 + n, 1 + 2 * n)),
        mult=np.ones(1 + n),
        scale=np.array([modes.roll_inertia, *modes.torsion_generalized_inertia]),
        extra=np.zeros((1 + n, 1 + 2 * n)),
        elastic=tuple(range(1, 1 + n)),
        elastic_states=tuple(range(1, 1 + n)),
        names=("roll", *(f"torsion-{j + 1}" for j in range(n))),
        units=("kg m^2",) * (1 + n),
    )


def roll_fin_terms(
    fin: FlexibleFin, modes: ModalResult, speed: float, mach: float, closed: bool = True
) -> FinTerms:
    """The roll pattern of ``fin`` (every panel alike) at ``speed`` (m/s) and ``mach``;
    ``closed``: the roll loop is closed."""
    n = modes.n_torsion
    twist = np.zeros(n)
    if n:
        twist = np.asarray(modes.torsion_twist(np.array([fin.station])), dtype=float).reshape(n)
    r = fin.body_radius
    psi = np.zeros((1 + n, 3))
    psi[0] = (r, 0.0, 1.0)
    psi[1:, 0], psi[1:, 2] = r * twist, twist
    incidence = np.zeros((1 + 2 * n, 3))
    incidence[0] = (-r / speed, 0.0, -1.0 / speed)
    incidence[1 + n :, 0], incidence[1 + n :, 2] = -r * twist / speed, -twist / speed
    return _terms(
        fin, float(fin.panels), psi, np.zeros(1 + n), incidence, speed, mach,
        closed and "roll" in fin.control,
    )  # fmt: skip


def couple_pitch(
    airframe: Airframe,
    modes: ModalResult,
    fins: tuple[FlexibleFin, ...],
    mach: float,
    control_channel: str = "pitch",
    closed: bool = True,
) -> Airframe:
    """The pitch (or yaw) airframe with the fins' pitch patterns (``closed``: with a loop)."""
    speed = airframe.speed
    terms = tuple(pitch_fin_terms(f, modes, speed, mach, control_channel, closed) for f in fins)
    return couple_fins(airframe, pitch_body_rows(modes, airframe.speed), terms)


def couple_roll(
    airframe: Airframe,
    modes: ModalResult,
    fins: tuple[FlexibleFin, ...],
    mach: float,
    closed: bool = True,
) -> Airframe:
    """The roll airframe with the fins' roll patterns (``closed``: with a loop)."""
    terms = tuple(roll_fin_terms(f, modes, airframe.speed, mach, closed) for f in fins)
    return couple_fins(airframe, roll_body_rows(modes), terms)


__all__ = [
    "FlexibleFin",
    "couple_pitch",
    "couple_roll",
    "flexible_fins",
    "pitch_body_rows",
    "pitch_fin_terms",
    "roll_body_rows",
    "roll_fin_terms",
]

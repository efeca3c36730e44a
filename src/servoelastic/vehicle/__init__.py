"""The vehicle as the numerical core sees it: frozen SI data, no validation, no I/O.

The case file (``servoelastic.case``) validates user input and converts it to these
objects; every stage of the pipeline (modes, aerodynamics, linear model, stability)
takes them as plain data. Stations ``s`` are metres aft of the nose tip.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from servoelastic.vehicle.fins import FinPlate
from servoelastic.vehicle.phases import Phase
from servoelastic.vehicle.response import BendingCapacity, ResponseSpec

FloatArray = NDArray[np.float64]

if TYPE_CHECKING:
    from servoelastic.vehicle.propulsion import Propulsion

#: Channels a control loop can close; yaw is the pitch plane by symmetry.
CHANNELS: tuple[str, ...] = ("pitch", "yaw", "roll")


@dataclass(frozen=True)
class PointMass:
    """A concentrated mass on the body axis.

    Attributes
    ----------
    station : float
        Station of its centre, m aft of the nose tip.
    mass : float
        Mass, kg.
    pitch_inertia : float
        Moment of inertia about its own centre, transverse axis, kg m^2.
    roll_inertia : float
        Moment of inertia about the body axis, kg m^2.
    """

    station: float
    mass: float
    pitch_inertia: float = 0.0
    roll_inertia: float = 0.0


@dataclass(frozen=True)
class Propellant:
    """A propellant grain spread uniformly between two stations.

    Attributes
    ----------
    start, end : float
        Stations of the grain's ends, m aft of the nose tip (``start < end``).
    mass : float
        Loaded mass, kg.
    roll_inertia_per_length : float
        Polar mass moment of inertia per length of the loaded grain, kg m (scaled with
        the remaining mass like the mass per length).
    name : str
    burning : bool
        False: loaded whatever the structure's ``propellant_fraction`` (a later phase's
        grain, docs/trajectory.md "Phases").
    """

    start: float
    end: float
    mass: float
    roll_inertia_per_length: float = 0.0
    name: str = ""
    burning: bool = True


@dataclass(frozen=True)
class Structure:
    """Beam properties along the body, linear between stations.

    Attributes
    ----------
    station : ndarray
        Increasing stations, m; the first and last are the body ends.
    mass_per_length : ndarray
        Mass per unit length, kg/m.
    bending_stiffness : ndarray
        EI, N m^2.
    torsional_stiffness : ndarray or None
        GJ, N m^2 (needed for torsion modes only).
    roll_inertia_per_length : ndarray or None
        Polar mass moment of inertia per unit length, kg m.
    point_masses : tuple of PointMass
    bending_damping_ratio, torsion_damping_ratio : float
        Structural damping ratios of every bending / torsion mode (the paper's mu_i, nu_i).
    elements : int or None
        Number of beam elements; ``None`` lets the solver choose its converged default.
    propellant : tuple of Propellant
        Grains added to the tables (which describe the dry vehicle).
    propellant_fraction : float
        Remaining fraction of every grain's loaded mass, 0 (burnt out) .. 1 (loaded); what
        remains stays spread uniformly over the grain (see ``structure/grain.py``).
    """

    station: FloatArray
    mass_per_length: FloatArray
    bending_stiffness: FloatArray
    torsional_stiffness: FloatArray | None = None
    roll_inertia_per_length: FloatArray | None = None
    point_masses: tuple[PointMass, ...] = ()
    bending_damping_ratio: float = 0.0
    torsion_damping_ratio: float = 0.0
    elements: int | None = None
    propellant: tuple[Propellant, ...] = ()
    propellant_fraction: float = 1.0

    @property
    def length(self) -> float:
        """Body length, m."""
        return float(self.station[-1] - self.station[0])


@dataclass(frozen=True)
class Body:
    """Outer shape of the body of revolution: radius linear between stations (m)."""

    station: FloatArray
    radius: FloatArray


@dataclass(frozen=True)
class FinSet:
    """A set of identical trapezoidal panels at one station, equally spaced in roll.

    Attributes
    ----------
    name : str
    panels : int
        Number of panels (2, 3, 4, 6 or 8).
    root_leading_edge : float
        Station of the root-chord leading edge, m.
    root_chord, tip_chord, span : float
        Exposed panel geometry, m (span of one panel, from root to tip).
    tip_leading_edge_offset : float
        Aft offset of the tip leading edge from the root leading edge, m.
    lift_slope : float or None
        User override of the isolated panel's normal-force slope, per rad, on panel area.
    control : tuple of str
        Channels whose deflection moves these panels (all-moving).
    plate : FinPlate or None
        The panels' plate (``vehicle/fins.py``): with one the fins are flexible; ``None``:
        rigid fins.
    """

    name: str
    panels: int
    root_leading_edge: float
    root_chord: float
    tip_chord: float
    span: float
    tip_leading_edge_offset: float
    lift_slope: float | None = None
    control: tuple[str, ...] = ()
    plate: FinPlate | None = None


@dataclass(frozen=True)
class DistributedAero:
    """User-supplied normal-force slope per unit length, m^2/(m rad), linear between stations."""

    station: FloatArray
    normal_force_slope_per_length: FloatArray


@dataclass(frozen=True)
class PointAero:
    """User-supplied point normal-force slope (m^2/rad) at a station (m).

    ``roll_arm`` (m) and ``panels`` give it roll damping: each panel carries
    ``normal_force_slope / (panels / 2)`` at radius ``roll_arm`` (a pair, ``panels = 2``,
    lifts in its own plane: each panel carries half), as for a fin set.
    """

    station: float
    normal_force_slope: float
    roll_arm: float | None = None
    panels: int | None = None


@dataclass(frozen=True)
class ControlSurfaceAero:
    """User-supplied control effectiveness at a station (m).

    ``effectiveness`` is the normal force per unit dynamic pressure per radian of
    deflection, m^2/rad, for pitch and yaw; for roll, the roll moment, m^3/rad.
    """

    channels: tuple[str, ...]
    station: float
    effectiveness: float


@dataclass(frozen=True)
class Aerodynamics:
    """Everything the aerodynamic model adds up: body, fins, and the user's own data."""

    body: Body | None = None
    fin_sets: tuple[FinSet, ...] = ()
    distributed: tuple[DistributedAero, ...] = ()
    points: tuple[PointAero, ...] = ()
    control_surfaces: tuple[ControlSurfaceAero, ...] = ()


@dataclass(frozen=True)
class Flight:
    """Flight condition: Mach number, speed (m/s) and roll rate (rad/s, body axis).

    A non-zero ``roll_rate`` couples pitch and yaw into one channel (docs/spin.md).

    ``altitude`` (geometric, m) and ``dynamic_pressure`` (``rho u^2 / 2`` there, Pa) are
    data for reports and the default operating point when the case gives the flight by
    altitude; the core uses ``mach``, ``speed`` and ``roll_rate``.
    """

    mach: float
    speed: float
    roll_rate: float = 0.0
    altitude: float | None = None
    dynamic_pressure: float | None = None


@dataclass(frozen=True)
class Trajectory:
    """A flight history: time (s), altitude (m) and Mach number and/or speed (m/s).

    Attributes
    ----------
    time, altitude : ndarray
        Strictly increasing time, s; altitude above sea level, m.
    mach, speed : ndarray or None
        At least one is given; the other comes from the standard atmosphere.
    mass : ndarray or None
        Total vehicle mass, kg; the remaining propellant is ``mass - dry mass``.
    roll_rate : ndarray or None
        Roll rate, rad/s, at each time; None: ``flight.roll_rate`` at every point.
    burn_time : float or None
        Without ``mass``: the propellant burns linearly from t = 0 to ``burn_time`` (s).
    every : int
        Analyse every ``every``-th point (the first and last are always kept).
    source : str
        Where the data came from (a file name or ``"[trajectory]"``), for messages.
    """

    time: FloatArray
    altitude: FloatArray
    mach: FloatArray | None = None
    speed: FloatArray | None = None
    mass: FloatArray | None = None
    burn_time: float | None = None
    every: int = 1
    roll_rate: FloatArray | None = None
    source: str = "[trajectory]"


@dataclass(frozen=True)
class TransferFunction:
    """Rational transfer function in s, coefficients highest power first."""

    numerator: tuple[float, ...]
    denominator: tuple[float, ...]


@dataclass(frozen=True)
class ControlLoop:
    """One channel's loop ``delta = gain * G1(s) * [e + C(s) H(s) y]``.

    ``G1`` is the actuator, ``H`` the sensor (a rate gyro at ``sensor_station``), ``C``
    the series compensators in the feedback path (docs/theory.md, "The control loop").
    """

    channel: str
    gain: float
    actuator: TransferFunction
    sensor: TransferFunction
    sensor_station: float
    compensator: tuple[TransferFunction, ...] = ()


@dataclass(frozen=True)
class SweepRange:
    """An evenly spaced range ``start .. stop`` with ``points`` values."""

    start: float
    stop: float
    points: int

    def values(self) -> FloatArray:
        """The grid values."""
        return np.linspace(self.start, self.stop, self.points)


@dataclass(frozen=True)
class GainSweep:
    """Gains of one channel's loop to study (the paper's k_A range)."""

    channel: str
    values: tuple[float, ...]


@dataclass(frozen=True)
class EnvelopeSpec:
    """A matched-point flight envelope: Mach numbers and an optional altitude band.

    Attributes
    ----------
    mach : tuple of float
        Mach numbers, ascending.
    altitude : tuple of float or None
        ``(lowest, highest)`` geometric altitude, m: at each Mach the dynamic-pressure sweep
        covers ``0.7 p(h) M^2`` between them. ``None``: the sweep is
        ``analysis.dynamic_pressure``, crossings beyond sea level reported as such.
    """

    mach: tuple[float, ...]
    altitude: tuple[float, float] | None = None


@dataclass(frozen=True)
class Analysis:
    """What to compute: mode counts, the dynamic-pressure range (Pa), the gain study,
    the matched-point envelope."""

    bending_modes: int = 4
    torsion_modes: int = 0
    dynamic_pressure: SweepRange | None = None
    gain_sweep: GainSweep | None = None
    save_roots: str = "nominal"
    envelope: EnvelopeSpec | None = None


@dataclass(frozen=True)
class MarginRequirement:
    """Required gain margin (dB) and phase margin (deg) for one class of crossing."""

    gain_margin_db: float
    phase_margin_deg: float


@dataclass(frozen=True)
class Requirements:
    """Clearance requirements: flight conditions (Pa) and the margin table."""

    operating_dynamic_pressure: float
    limit_dynamic_pressure: float
    operating_rigid: MarginRequirement = MarginRequirement(6.0, 45.0)
    operating_aeroelastic: MarginRequirement = MarginRequirement(4.5, 30.0)
    limit_rigid: MarginRequirement = MarginRequirement(4.5, 30.0)
    limit_aeroelastic: MarginRequirement = MarginRequirement(3.0, 20.0)
    low_frequency_hz: float = 0.06
    stability_factor_on_limit_dynamic_pressure: float = 1.3225
    #: Ultimate factor on the response's peak bending moments against the capacity
    #: (docs/loads.md, "The verdict on the loads"): NASA-STD-5001's 1.4.
    load_factor_of_safety: float = 1.4
    #: Largest allowed rate (1/s) of exceeding ``[response.turbulence]
    #: bending_moment_level`` at any station (``None``: the rates are not judged).
    turbulence_exceedance_rate: float | None = None


@dataclass(frozen=True)
class Vehicle:
    """A whole case: structure, aerodynamics, flight condition, loops, analysis."""

    name: str
    structure: Structure
    description: str = ""
    aerodynamics: Aerodynamics | None = None
    flight: Flight | None = None
    control: dict[str, ControlLoop] = field(default_factory=dict)
    analysis: Analysis = Analysis()
    requirements: Requirements | None = None
    temperature_offset: float = 0.0  # K, [atmosphere] hot (+) or cold (-) day
    trajectory: Trajectory | None = None
    #: Thrust, nozzle and gimbals (``None``: unpowered flight).
    propulsion: Propulsion | None = None
    #: Channels whose loop the case switches off (``control.<channel>.enabled = false``,
    #: yaw with it when it copies pitch): a gain sweep on one is skipped with a note.
    disabled_loops: frozenset[str] = frozenset()
    #: ``[structure] bending_capacity`` (allowable bending moment, N m) and ``[response]``
    #: (loads stations, gusts, commands): docs/loads.md.
    bending_capacity: BendingCapacity | None = None
    response: ResponseSpec | None = None
    #: Flight phases of a staged vehicle (``[[phase]]``, ``vehicle/phases.py``); () unstaged.
    phases: tuple[Phase, ...] = ()
    #: The full stack when this vehicle is a later phase's stack (``[flight] phase``).
    whole: Vehicle | None = None

"""What one study sample reuses from the samples its worker evaluated before it, and why.

A sample changes a few case keys (docs/study.md); each stage is recomputed only when an
input it depends on changed. Which keys invalidate what:

- **free-free modes**: relative to the nominal case's modes, solved once per study and
  worker: solved again for a change of any structure key other than the bending stiffness
  and damping, or of the mode counts; for a bending-only change the mesh, the mass
  properties and the torsion modes are kept and the bending modes solved again; for a
  stiffness table scaled by one factor ``c`` (a key with ``applies = "factor"``) only the
  bending frequencies change, times ``sqrt(c)`` (:mod:`servoelastic.structure.reuse`);
- **aerodynamics**: computed again for a change of ``aerodynamics.*``, ``flight.*`` or the
  centre of mass (any mass key), the whole ``AeroResult`` reused otherwise;
- **a channel's onsets and margin**: computed again when its model's matrices, loop break
  or gain change (a gain, a mode, the aerodynamics, the flight), reused otherwise (the roll
  channel of a study of the pitch gain and the bending stiffness);
- **the yaw channel**: pitch's quantities, without building the yaw model, unless its loop,
  its control surfaces or the thrust differ from pitch's or the vehicle spins.

Everything is keyed by the inputs' values (exact equality), never by a key's name, so a
sampled key that a stage does not read reuses that stage whatever it is called.
"""

from __future__ import annotations

import pickle
import threading
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from servoelastic.aero.result import AeroResult
    from servoelastic.model.channel import ChannelModel
    from servoelastic.structure.modes import ModalResult
    from servoelastic.vehicle import Structure, Vehicle

Quantities = dict[str, float | None]


@dataclass
class Reuse:
    """The last modes, aerodynamics and channel quantities computed, keyed by their inputs.

    Mutable on purpose; one per study and worker (:func:`process_reuse`), so that what a
    chunk computed serves the next on that worker. Every reuse is an exact match of inputs except
    the scaled modes, and those are derived from the nominal case's modes only (``nominal``,
    the case before any sample), never from an earlier sample's: a sample's quantities do
    not depend on which samples a worker ran before it, so a study gives the same rows on any
    number of workers and chunks.
    """

    #: the nominal case's structure and modes (the base of the scaled modes), if solved
    nominal: tuple[Structure, ModalResult] | None = None
    modes_key: bytes = b""
    modes: Any = None
    aero_key: bytes = b""
    aero: Any = None
    channels: dict[str, tuple[bytes, Quantities]] = field(default_factory=dict)
    #: the last value of each :meth:`memo` name, with its key
    memos: dict[str, tuple[bytes, Any]] = field(default_factory=dict)
    hits: dict[str, int] = field(
        default_factory=lambda: {
            "modes": 0, "scaled_modes": 0, "aero": 0, "channels": 0,
            "pitch_aero_matrix": 0, "roll_model": 0,
        }
    )  # fmt: skip

    def get_modes(
        self, structure: Structure, bending_modes: int, torsion_modes: int
    ) -> ModalResult:
        """``free_free_modes(structure, bending_modes, torsion_modes)``: the last modes when
        their inputs are equal, else derived from the nominal modes where the change from
        the nominal structure allows (:func:`servoelastic.structure.reuse.modes_from_solved`:
        frequencies scaled for one stiffness factor, torsion kept for another bending-only
        change), else solved."""
        from servoelastic.structure.modes import free_free_modes
        from servoelastic.structure.reuse import modes_from_solved

        key = pickle.dumps((structure, bending_modes, torsion_modes))
        if key == self.modes_key and self.modes is not None:
            self.hits["modes"] += 1
            return self.modes
        if self.nominal is None:
            modes = free_free_modes(structure, bending_modes, torsion_modes)
        else:
            modes, how = modes_from_solved(*self.nominal, structure, bending_modes, torsion_modes)
            if how == "scaled":
                self.hits["scaled_modes"] += 1
        self.modes, self.modes_key = modes, key
        return modes

    def get_aero(self, key: bytes, compute: Callable[[], AeroResult]) -> AeroResult:
        if key != self.aero_key or self.aero is None:
            self.aero, self.aero_key = compute(), key
        else:
            self.hits["aero"] += 1
        return self.aero

    def memo(self, name: str, key: bytes, compute: Callable[[], Any]) -> Any:
        """``compute()``, or the last value of ``name`` when its ``key`` was ``key``."""
        cached = self.memos.get(name)
        if cached is not None and cached[0] == key:
            self.hits[name] = self.hits.get(name, 0) + 1
            return cached[1]
        value = compute()
        self.memos[name] = (key, value)
        return value

    def get_quantities(
        self, name: str, key: bytes, compute: Callable[[], Quantities]
    ) -> Quantities:
        """A channel's quantities, computed again only when ``key`` (:func:`model_key`)
        differs from the last one of that channel."""
        cached = self.channels.get(name)
        if cached is not None and cached[0] == key:
            self.hits["channels"] += 1
            return dict(cached[1])
        value = compute()
        self.channels[name] = (key, dict(value))
        return value


def nominal_reuse(vehicle: Vehicle) -> Reuse:
    """A :class:`Reuse` whose base is ``vehicle``'s modes (the nominal case of a study);
    an empty one when they cannot be computed (each sample then reports its own error)."""
    from servoelastic.structure.modes import free_free_modes

    analysis = vehicle.analysis
    try:
        modes = free_free_modes(vehicle.structure, analysis.bending_modes, analysis.torsion_modes)
    except ValueError:
        return Reuse()
    return Reuse(nominal=(vehicle.structure, modes))


#: One Reuse per worker thread (a process pool's worker has one; a Dask worker may run
#: chunks on several threads at once, and a Reuse is not safe to share between them), for
#: the study whose case it was made from.
_LOCAL = threading.local()


def _stores() -> dict[bytes, Reuse]:
    stores: dict[bytes, Reuse] | None = getattr(_LOCAL, "stores", None)
    if stores is None:
        stores = _LOCAL.stores = {}
    return stores


def process_reuse(case_key: bytes, nominal: Callable[[], Vehicle | None]) -> Reuse:
    """This worker's (process and thread) :class:`Reuse` for the study whose case pickles
    to ``case_key`` (made on first use from ``nominal()``, the nominal vehicle, or empty
    for ``None``); a new study's replaces it."""
    stores = _stores()
    reuse = stores.get(case_key)
    if reuse is None:
        vehicle = nominal()
        reuse = Reuse() if vehicle is None else nominal_reuse(vehicle)
        stores.clear()
        stores[case_key] = reuse
    return reuse


def clear_reuse() -> None:
    """Forget this worker's :class:`Reuse` (the next chunk starts from the nominal case)."""
    _stores().clear()


def model_key(model: ChannelModel, *extra: object) -> bytes:
    """The bytes a channel's onsets and margin depend on: its matrices, its loop break
    (matrices and gain), and ``extra`` (the grid, the operating dynamic pressure)."""
    loop = model.loop
    parts: list[object] = [model.A0.shape, model.A0.tobytes(), model.A1.tobytes()]
    if loop is not None:
        parts += [loop.A0.tobytes(), loop.A1.tobytes(), loop.B.tobytes(), loop.C.tobytes()]
        parts.append(float(loop.gain))
    return pickle.dumps((parts, extra))


def pitch_aero_key(aero_key: bytes, modes: ModalResult) -> bytes:
    """What ``pitch_aero_matrix(modes, aero, flight.speed)`` depends on: the aerodynamics
    and the flight (``aero_key``, the pickled aerodynamic inputs, flight and CG), the
    mesh, the CG and the bending shapes (not their frequencies, masses or damping)."""
    return pickle.dumps((aero_key, modes.nodes, modes.bending_dofs, modes.cg_station))


def roll_model_key(vehicle: Vehicle, aero_key: bytes, modes: ModalResult) -> bytes:
    """What the roll channel's model depends on: the aerodynamics and the flight
    (``aero_key``; the coupled fin plates are aerodynamic inputs), the roll loop, the mass
    properties, the mesh and the torsion modes; not the bending modes."""
    torsion = (
        modes.mass, modes.cg_station, modes.pitch_inertia, modes.roll_inertia,
        modes.first_station, modes.last_station, modes.nodes, modes.torsion_frequency,
        modes.torsion_damping_ratio, modes.torsion_generalized_inertia, modes.torsion_dofs,
        modes.torsion_midside_dofs,
    )  # fmt: skip
    return pickle.dumps((aero_key, vehicle.control.get("roll"), torsion))


def channel_names(vehicle: Vehicle, modes: ModalResult) -> tuple[str, ...]:
    """The channels :func:`servoelastic.model.build.channel_models` builds, in its order
    (``tests/unit/test_study_reuse.py`` keeps the two the same)."""
    from servoelastic.model.build import roll_applicable

    spinning = vehicle.flight is not None and vehicle.flight.roll_rate != 0.0
    names = ["pitch_yaw"] if spinning else ["pitch", "yaw"]
    if roll_applicable(vehicle, modes):
        names.append("roll")
    return tuple(names)


def yaw_mirrors_pitch(vehicle: Vehicle, aero: AeroResult | None) -> bool:
    """Whether the yaw model would be the pitch model with yaw's state names: no spin, no
    thrust (its terms are built per plane), the same loop and the same control surfaces
    (their channel aside). Then yaw's onsets and margin are pitch's (docs/theory.md, "Yaw
    equals pitch") and the yaw model need not be built."""
    from servoelastic.structure.reuse import same_data

    flight = vehicle.flight
    if flight is None or flight.roll_rate != 0.0 or vehicle.propulsion is not None:
        return False
    pitch, yaw = vehicle.control.get("pitch"), vehicle.control.get("yaw")
    if (pitch is None) != (yaw is None):
        return False
    if pitch is not None and yaw is not None:
        if not same_data(replace(pitch, channel=""), replace(yaw, channel="")):
            return False
    if aero is None:
        return True
    surfaces = [
        tuple(replace(c, channel="") for c in aero.control_inputs(name))
        for name in ("pitch", "yaw")
    ]
    return same_data(surfaces[0], surfaces[1])


__all__ = [
    "Quantities",
    "Reuse",
    "channel_names",
    "clear_reuse",
    "model_key",
    "nominal_reuse",
    "pitch_aero_key",
    "process_reuse",
    "roll_model_key",
    "yaw_mirrors_pitch",
]

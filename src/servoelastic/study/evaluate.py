"""The quantities of interest of one sample, and of one chunk of samples.

Per channel: the lowest flutter and free-flight divergence dynamic pressures on the grid's
range, from the exact pencils without a tracked sweep (:func:`.onsets.lowest_onsets`; the
sweep of ``servoelastic run`` finds the same onsets, ``docs/study.md``) and the smallest
``|GM|`` at the operating dynamic pressure (of the loop ``results.json`` reports under
``margins.conditions``, its phase crossovers from the zeros of the loop's odd part,
:mod:`servoelastic.margins.phase_zeros`: the crossovers of
:func:`servoelastic.margins.study.analyse_loop`'s grid, and any it steps over). Within
a chunk the modes, the aerodynamics and each channel's quantities are reused (or the modes
derived) when a sample does not change their inputs, and a yaw plane that mirrors pitch is
not built (:mod:`servoelastic.study.reuse`).
"""

from __future__ import annotations

import math
import pickle
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache, partial
from typing import TYPE_CHECKING, Any

from servoelastic.errors import CaseError
from servoelastic.study.parameters import sample_assignments
from servoelastic.study.reuse import (
    Quantities,
    Reuse,
    channel_names,
    model_key,
    pitch_aero_key,
    process_reuse,
    roll_model_key,
)
from servoelastic.study.sampling import Design, sample_values
from servoelastic.vehicle import FloatArray, Vehicle

if TYPE_CHECKING:
    from servoelastic.aero.result import AeroResult
    from servoelastic.model.channel import ChannelModel
    from servoelastic.structure.modes import ModalResult

#: Per-channel result columns, after ``<channel>.``.
QUANTITIES = ("flutter_dynamic_pressure", "divergence_dynamic_pressure", "min_gain_margin_db")


@dataclass(frozen=True)
class StudySpec:
    """Everything a worker needs to compute any sample (picklable, no open files).

    Attributes
    ----------
    document : mapping
        The parsed case file (its ``[study]`` included; the schema validates it again).
    name : str
        The case name for the vehicle.
    design : Design
    threshold_dynamic_pressure : float
        Pa; a sample is unstable when a flutter or divergence onset lies below it.
    channels : tuple of str
        The nominal case's channels: the result columns.
    chunk_size : int
        Samples per chunk (the unit of work and of storage).
    """

    document: Mapping[str, Any]
    name: str
    design: Design
    threshold_dynamic_pressure: float
    channels: tuple[str, ...]
    chunk_size: int

    @property
    def chunks(self) -> int:
        """Number of chunks."""
        return -(-self.design.samples // self.chunk_size)

    def chunk_samples(self, chunk: int) -> range:
        """The sample indices of ``chunk``."""
        start = chunk * self.chunk_size
        return range(start, min(start + self.chunk_size, self.design.samples))

    def columns(self) -> tuple[str, ...]:
        """The result table's columns, in order."""
        per_channel = tuple(f"{c}.{q}" for c in self.channels for q in QUANTITIES)
        return ("sample", *self.design.keys, *per_channel, "unstable", "error")


def channel_quantities(
    vehicle: Vehicle, reuse: Reuse | None = None
) -> dict[str, dict[str, float | None]]:
    """Per channel, the lowest flutter and divergence dynamic pressures (Pa, ``None`` when
    none in the sweep range) and the smallest ``|GM|`` (dB) at the operating dynamic
    pressure (``None`` without a loop, without ``[requirements]`` or without a phase
    crossover).

    Raises
    ------
    CaseError
        When the case cannot be run (missing section, a stage rejecting the input).
    """
    from servoelastic.aero.model import aerodynamics
    from servoelastic.aero.ranges import aerodynamics_with_warnings
    from servoelastic.job.pipeline import check_runnable, same_model
    from servoelastic.study.reuse import yaw_mirrors_pitch

    check_runnable(vehicle)
    reuse = Reuse() if reuse is None else reuse
    flight, aero_input, analysis = vehicle.flight, vehicle.aerodynamics, vehicle.analysis
    assert flight is not None and aero_input is not None and analysis.dynamic_pressure
    grid = analysis.dynamic_pressure.values()
    requirements = vehicle.requirements
    q_operating = None if requirements is None else requirements.operating_dynamic_pressure
    try:
        modes = reuse.get_modes(vehicle.structure, analysis.bending_modes, analysis.torsion_modes)
        aero_key = pickle.dumps((aero_input, flight, modes.cg_station))
        aero = reuse.get_aero(
            aero_key,
            # the range warnings are the run's notes, not results of a study: dropped
            lambda: aerodynamics_with_warnings(
                lambda: aerodynamics(aero_input, flight, modes.cg_station)
            )[0],
        )
        names = channel_names(vehicle, modes)
        mirrored = "yaw" in names and yaw_mirrors_pitch(vehicle, aero)
        models = {
            name: _model(vehicle, modes, aero, aero_key, name, reuse)
            for name in names
            if not (mirrored and name == "yaw")
        }
    except ValueError as exc:
        raise CaseError(str(exc)) from None
    out: dict[str, dict[str, float | None]] = {}
    for name in names:
        if name == "yaw" and mirrored:
            out[name] = dict(out["pitch"])  # the mirrored plane has pitch's roots and loop
            continue
        model = models[name]
        if name == "yaw" and "pitch" in models and same_model(models["pitch"], model):
            out[name] = dict(out["pitch"])  # built (thrust terms per plane), equal to pitch
            continue
        key = model_key(model, grid.tobytes(), q_operating)
        out[name] = reuse.get_quantities(name, key, partial(_quantities, model, grid, q_operating))
    return out


def _model(
    vehicle: Vehicle, modes: ModalResult, aero: AeroResult, aero_key: bytes, name: str,
    reuse: Reuse,
) -> ChannelModel:  # fmt: skip
    """``channel_model(vehicle, modes, aero, name)``, reusing the pitch plane's aerodynamic
    matrix while the shapes and the aerodynamics are unchanged (a stiffness or a gain
    sample) and the roll model while its inputs are (:mod:`.reuse`)."""
    from servoelastic.model.build import channel_model
    from servoelastic.model.pitch import pitch_aero_matrix

    assert vehicle.flight is not None
    if name == "roll":
        key = roll_model_key(vehicle, aero_key, modes)
        return reuse.memo("roll_model", key, lambda: channel_model(vehicle, modes, aero, name))
    if name not in ("pitch", "yaw"):
        return channel_model(vehicle, modes, aero, name)
    speed = vehicle.flight.speed
    Q = reuse.memo(
        "pitch_aero_matrix",
        pitch_aero_key(aero_key, modes),
        lambda: pitch_aero_matrix(modes, aero, speed),
    )
    return channel_model(vehicle, modes, aero, name, aero_matrix=Q)


def _quantities(model: ChannelModel, grid: FloatArray, q_operating: float | None) -> Quantities:
    """The onsets and the smallest ``|GM|`` at ``q_operating`` (Pa) of one channel."""
    from servoelastic.margins.frequency_response import open_loop
    from servoelastic.margins.phase_zeros import smallest_gain_margin_db
    from servoelastic.margins.study import check_dynamic_pressure
    from servoelastic.study.onsets import lowest_onsets

    onsets = lowest_onsets(model, grid)
    margin: float | None = None
    if model.loop is not None and q_operating is not None:
        # analyse_loop's gain margins, without its Nyquist count (the closed loop's
        # stability is already in the onsets), the phase margins and the names: the phase
        # crossovers from the zeros of the loop's odd part, not the frequency grid
        # (margins.phase_zeros; the grid's crossovers, and any it steps over)
        check_dynamic_pressure(q_operating)
        margin = smallest_gain_margin_db(open_loop(model, q_operating))
    return {
        "flutter_dynamic_pressure": onsets.flutter_dynamic_pressure,
        "divergence_dynamic_pressure": onsets.divergence_dynamic_pressure,
        "min_gain_margin_db": margin,
    }


def evaluate_sample(spec: StudySpec, index: int, reuse: Reuse | None = None) -> dict[str, Any]:
    """One row of the result table: the sample's values, quantities, verdict and error.

    Never raises for a bad sample: a case the schema rejects after perturbation, or a
    stage that fails, gives a row with empty quantities and the reason in ``error``.
    """
    from servoelastic.case.load import load_case_document

    values = sample_values(spec.design, index)
    row: dict[str, Any] = {"sample": index, **dict(zip(spec.design.keys, values, strict=True))}
    empty = {f"{c}.{q}": None for c in spec.channels for q in QUANTITIES}
    try:
        overrides = sample_assignments(spec.design, spec.document, values)
        vehicle = load_case_document(dict(spec.document), spec.name, overrides)
        quantities = channel_quantities(vehicle, reuse)
    except CaseError as exc:
        return {**row, **empty, "unstable": None, "error": str(exc).replace("\n", "; ")}
    except Exception as exc:
        # a solver failure on a perturbed case (numpy's LinAlgError, a non-convergence, an
        # unforeseen corner of the input space) is a result of the study, not its end: it
        # is recorded with its type and message, never dropped
        reason = f"{type(exc).__name__}: {exc}".replace("\n", "; ")
        return {**row, **empty, "unstable": None, "error": reason}
    onsets = []
    for channel in spec.channels:
        got = quantities.get(channel, {})
        for q in QUANTITIES:
            value = got.get(q)
            row[f"{channel}.{q}"] = None if value is None or not math.isfinite(value) else value
        onsets += [got.get("flutter_dynamic_pressure"), got.get("divergence_dynamic_pressure")]
    critical = [q for q in onsets if q is not None]
    row["unstable"] = bool(critical) and min(critical) < spec.threshold_dynamic_pressure
    row["error"] = ""
    return row


def _nominal(spec: StudySpec) -> Vehicle | None:
    """The study's case without any sample's overrides, ``None`` when it does not load."""
    from servoelastic.case.load import load_case_document

    try:
        return load_case_document(dict(spec.document), spec.name, [])
    except CaseError:
        return None


def one_blas_thread() -> Any:
    """A threadpoolctl limit of one thread for every BLAS library the core uses.

    threadpoolctl limits only the libraries loaded when the limit is set; scipy brings its
    own OpenBLAS, which a lazy import would load later with one thread per core (measured:
    the study's QZ then ran on two threads, and two workers on two cores slowed each other
    down). scipy.linalg is therefore imported first.
    """
    return _blas().limit(limits=1)


@cache
def _blas() -> Any:
    # one scan of the loaded libraries per process (threadpool_limits() reads
    # /proc/self/maps on every call: 2-3 ms, once per chunk), after scipy's OpenBLAS loaded
    import scipy.linalg  # noqa: F401  (loads scipy's OpenBLAS before the limit is set)
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


def evaluate_chunk(spec: StudySpec, chunk: int) -> tuple[int, list[dict[str, Any]]]:
    """``(chunk, rows)`` for every sample of ``chunk``, with one BLAS thread, reusing what
    this process computed for the study's earlier chunks (:func:`.reuse.process_reuse`)."""
    with one_blas_thread():
        reuse = process_reuse(pickle.dumps((spec.document, spec.name)), partial(_nominal, spec))
        rows = [evaluate_sample(spec, i, reuse) for i in spec.chunk_samples(chunk)]
    return chunk, rows


__all__ = [
    "QUANTITIES",
    "Reuse",
    "StudySpec",
    "channel_quantities",
    "evaluate_chunk",
    "evaluate_sample",
    "one_blas_thread",
]

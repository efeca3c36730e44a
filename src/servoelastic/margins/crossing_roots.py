"""The closed-loop root each margin crossing puts on the imaginary axis, and its branch name.

A margin is the change of the loop that makes ``1 + L`` vanish at the crossing frequency
``omega_c``; ``1 + L(s) = det(sI - A - gain B C) / det(sI - A)`` (module
:mod:`~servoelastic.margins.frequency_response`), so the changed closed loop has a root at
``j omega_c``:

- a gain margin ``GM`` (dB) multiplies the loop gain by ``10^(GM/20)``: the real closed loop
  ``A + 10^(GM/20) gain B C`` has the root ``j omega_c``;
- a phase margin ``PM`` (deg) adds ``PM`` of phase lag, ``L -> L e^(-j PM)``: the complex
  closed loop ``A + e^(-j PM) gain B C`` has the root ``j omega_c``.

That root is the one that goes unstable, and the row is named after it. The name is the
eigenvalue analysis's own (:func:`servoelastic.stability.sweep.sweep_roots`), so that a
crossing found both by the margins and by a sweep or a gain study carries one name:

- gain rows: the name is the branch of the loop closed at the scaled gain, tracked in
  dynamic pressure from the first point of the naming grid (the case's sweep grid) to the
  row's ``qbar``, that reaches ``j omega_c`` (as a sweep at that gain names it,
  :func:`gain_row_branch`). It is computed the cheaper way round the same rectangle of
  (``qbar``, gain): the roots of the nominal loop at the row's ``qbar`` (named by the
  nominal sweep, shared with the phase rows) are continued in the gain factor from 1 to
  ``10^(GM/20)`` (:func:`gain_continued_root`), a few tens of eigenvalue problems instead of
  a sweep of the grid; the row takes the name of the root the continuation starts from. The
  two agree on every gain row checked (docs/margins.md);
- phase rows: no real gain reproduces a phase rotation, so the roots of the nominal loop at
  the row's ``qbar`` (named by the nominal sweep) are continued in the rotation ``phi`` from
  0 to ``PM`` (:func:`phase_continued_root`) and the row takes the name of the root the
  continuation starts from.

:func:`root_label` is the local reading used where no model is at hand (an
:class:`~servoelastic.margins.frequency_response.OpenLoop` alone): the participation label
of the root at the crossing, as ``servoelastic model --set control.<ch>.gain=...`` prints
it for a gain row.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from servoelastic.margins.continuation import SolvedRoots, continued_root, continued_roots
from servoelastic.margins.frequency_response import OpenLoop
from servoelastic.model.channel import ChannelModel
from servoelastic.model.poles import participation_factors
from servoelastic.vehicle import FloatArray

if TYPE_CHECKING:
    from servoelastic.margins.nominal_naming import NominalRoots
    from servoelastic.margins.results import LoopMargins
    from servoelastic.stability.sweep import RootSweep

#: Largest step of the phase continuation, deg. A 2 deg step changes the loop term
#: ``e^(-j phi) gain B C`` by 3.5 % of its size, a small perturbation that the tracker's
#: linear prediction follows; a 180 deg rotation is 91 small eigenvalue problems.
#: On the 144 phase rows of the bundled example's pitch and roll margin studies and of the
#: synthetic channel over 10-400 kPa, 2 deg and 0.1 deg steps start from the same root;
#: ``tests/validation/test_margins_branch_names.py`` checks the names against a 0.1 deg
#: nearest-neighbour continuation.
PHASE_STEP_DEG = 2.0

#: Largest step of the gain continuation, dB: ``10^(0.3/20) - 1`` = 3.5 %, the change of the
#: loop term ``factor * gain * B C`` per step that :data:`PHASE_STEP_DEG` allows. On the 944
#: gain rows of the bundled example's pitch and roll loops at 118 dynamic pressures (and of
#: the boost case and four variants of the example's gains, modes and spin), 0.3 dB and
#: 1 dB steps give the names of :func:`gain_row_branch`.
GAIN_STEP_DB = 0.3


#: Points of the default naming grid, from 0 Pa to the row's dynamic pressure, when no
#: sweep grid is given (the ``margins`` command on a case without ``analysis.dynamic_pressure``).
DEFAULT_NAMING_POINTS = 201


def gain_factor(db: float) -> float:
    """Loop-gain factor ``10^(GM/20)`` of a gain margin ``db`` (dB)."""
    return float(10.0 ** (db / 20.0))


def phase_factor(deg: float) -> complex:
    """Loop factor ``e^(-j PM)`` of a phase margin ``deg`` (deg of lag; negative: lead)."""
    return complex(np.exp(-1j * np.radians(deg)))


def closed_loop_with_factor(loop: OpenLoop, factor: complex) -> np.ndarray:
    """``A + factor * gain * B C`` (1/s): the loop closed with its transfer times ``factor``
    (complex for a phase rotation)."""
    return np.asarray(loop.A + factor * loop.gain * np.outer(loop.B, loop.C))


def axis_root(matrix: np.ndarray, omega: float) -> complex:
    """The eigenvalue of ``matrix`` nearest ``j omega`` (rad/s)."""
    values = np.linalg.eigvals(matrix)
    return complex(values[int(np.argmin(np.abs(values - 1j * omega)))])


def root_label(loop: OpenLoop, factor: complex, omega: float) -> str:
    """Participation label of the root of ``A + factor gain B C`` nearest ``j omega``.

    The label is the state label (``rigid``, ``bending-1``, ``sensor``, ...) with the largest
    summed participation factor, as :func:`servoelastic.model.poles.channel_poles` labels a
    pole; "" for a loop without state labels.
    """
    if len(loop.state_labels) != loop.n_states:
        return ""
    values, share = participation_factors(closed_loop_with_factor(loop, factor))
    k = int(np.argmin(np.abs(values - 1j * omega)))
    totals: dict[str, float] = {}
    for label, weight in zip(loop.state_labels, share[:, k], strict=True):
        totals[label] = totals.get(label, 0.0) + float(weight)
    return max(totals, key=lambda name: totals[name])


def _gain_factors(db: np.ndarray) -> np.ndarray:
    return np.asarray(10.0 ** (db / 20.0))


def _phase_factors(deg: np.ndarray) -> np.ndarray:
    return np.asarray(np.exp(-1j * np.radians(deg)))


def gain_continued_root(loop: OpenLoop, db: float, omega: float) -> complex:
    """The nominal closed-loop root (1/s) that reaches ``j omega`` when the loop gain is
    raised from its nominal value to ``10^(db/20)`` times it.

    The roots of ``A + f gain B C`` are followed from ``f = 1`` (the nominal closed loop at
    the loop's ``qbar``) to ``f = 10^(GM/20)`` in equal steps of at most
    :data:`GAIN_STEP_DB` in ``20 log10 f`` by the sweep's tracker on eigenvalues alone, as
    :func:`phase_continued_root` follows a rotation.
    """
    return continued_root(loop, _gain_factors, db, GAIN_STEP_DB, omega)


def phase_continued_root(loop: OpenLoop, phase_margin_deg: float, omega: float) -> complex:
    """The nominal closed-loop root (1/s) that reaches ``j omega`` when the phase lag grows
    from 0 to ``phase_margin_deg``.

    The roots of ``A + e^(-j phi) gain B C`` are followed from ``phi = 0`` (the nominal
    closed loop) to ``phi = PM`` in steps of at most :data:`PHASE_STEP_DEG` by the sweep's
    tracker (:func:`servoelastic.stability.tracking.track`, on eigenvalues alone as in a
    gain study: distance, then linear prediction). Continuation is chosen over matching the
    root at ``j omega`` directly to the nearest nominal root by eigenvector correlation: a
    rotation of tens of degrees moves a loop root far (the rigid-body crossovers have
    margins near 180 deg), and its eigenvector turns with it, while along a fine path each
    step is a small perturbation that the tracker follows without ambiguity.
    """
    return continued_root(loop, _phase_factors, phase_margin_deg, PHASE_STEP_DEG, omega)


def naming_path(grid: FloatArray | None, dynamic_pressure: float) -> tuple[FloatArray, int]:
    """The dynamic pressures (Pa) a row's roots are tracked along, and the index of the row's.

    The points of ``grid`` (the sweep grid) below ``dynamic_pressure``, then
    ``dynamic_pressure`` itself: up to the row, the path is the sweep's own, so at the
    nominal gain a row is named exactly as the sweep names the branch. Without ``grid``,
    :data:`DEFAULT_NAMING_POINTS` from 0 Pa. Where no grid point lies below (a row at or
    before the grid's start), the names are those at the row's ``qbar`` itself, on a
    two-point path starting there (the sweep needs a second point to order coincident roots).
    """
    q = float(dynamic_pressure)
    if grid is None:
        grid = np.linspace(0.0, q, DEFAULT_NAMING_POINTS)
    below = np.asarray(grid, dtype=float)
    below = np.unique(below[below < q * (1.0 - 1e-12) - 1e-12])
    if below.size:
        return np.append(below, q), int(below.size)
    return np.array([q, q + 1e-3 * max(abs(q), 1.0)]), 0


def _name_at(sweep: RootSweep, index: int, root: complex) -> str:
    from servoelastic.stability.crossings import mode_name

    roots = sweep.roots[index]
    return mode_name(sweep.branch_labels[int(np.argmin(np.abs(roots - root)))])


def gain_row_branch(
    model: ChannelModel, dynamic_pressure: float, db: float, omega: float, path: FloatArray
) -> str:
    """Branch name of a gain-margin row by its definition: the roots at
    ``gain * 10^(GM/20)`` tracked along ``path`` (ending at ``dynamic_pressure``, Pa) and
    named as a gain study names them (:func:`servoelastic.stability.sweep.start_labels`, the
    names :func:`~servoelastic.stability.sweep.sweep_roots` gives), the branch nearest
    ``j omega`` (rad/s) there.

    One tracked sweep of the path per row: :func:`name_crossings` gets the same name from
    the nominal sweep and :func:`gain_continued_root` instead (the reference it is checked
    against, ``tests/unit/test_margins_gain_continuation.py``)."""
    from servoelastic.stability.crossings import mode_name
    from servoelastic.stability.structural import deflate_structural
    from servoelastic.stability.sweep import start_labels, tracked_roots, with_structural

    if model.loop is None:
        raise ValueError(f"channel {model.channel!r} has no control loop")
    scaled = model.with_gain(model.loop.gain * gain_factor(db))
    # the gain study's cheap path (eigenvalues only): a row costs one batched eigvals call
    deflation = deflate_structural(scaled.A0, scaled.A1)
    moving, _ = tracked_roots(deflation, path, with_vectors=False)
    roots, structural, _ = with_structural(moving, deflation.n_structural)
    labels = start_labels(deflation, path, roots, structural, scaled)
    index = int(np.argmin(np.abs(path - dynamic_pressure)))
    return mode_name(labels[int(np.argmin(np.abs(roots[index] - 1j * omega)))])


def _gain_row_name(
    model: ChannelModel,
    sweep: RootSweep,
    index: int,
    loop: OpenLoop,
    row: tuple[float, float, complex],
    path: FloatArray,
) -> str:
    # the continuation's name where its label is the only branch of its mode, or a whirl
    # named by its sense; a numbered sibling ("bending-1" and "bending-1 #2", the
    # actuators) is told apart by the path taken, so those rows take the definition's sweep
    db, omega, start = row
    name = _name_at(sweep, index, start)
    if _path_named(sweep.branch_labels, name):
        return gain_row_branch(model, loop.dynamic_pressure, db, omega, path)
    return name


def _siblings(labels: tuple[str, ...], name: str) -> bool:
    from servoelastic.stability.crossings import mode_name
    from servoelastic.stability.whirl import mode_family

    base = mode_family(name)
    modes = {mode_name(label) for label in labels}
    return any(m != name and mode_family(m) == base for m in modes) or " #" in name


def _sense_named(name: str) -> bool:
    """Whether ``name`` is an elastic whirl named by its sense (``"bending-1 forward"``,
    ``"bending-1 backward"``; :func:`~servoelastic.stability.whirl.whirl_names`).

    The sense is read from the root's eigenvector (which way its pitch and yaw motions
    turn), not from the order of the roots at the first point, so it is the same whichever
    way round the rectangle of (``qbar``, gain) a root is followed, as for a mode without
    siblings: the two whirls of a mode are not exchanged by a path on which neither passes
    through the other (a coalescence, where no continuous naming is unique). The rigid
    pair's ``"nutation"`` and ``"precession"`` are not: they are told apart by the order of
    their whirl rates (both may turn with the spin), like ``"actuator #2"``."""
    return name.endswith((" forward", " backward"))


def _path_named(labels: tuple[str, ...], name: str) -> bool:
    """Whether a gain row whose root is ``name`` is named by its definition's sweep: ``name``
    has a sibling branch (:func:`_siblings`) told apart by the order of the roots at the
    path's first point (``"actuator #2"``), not by a whirl sense (:func:`_sense_named`)."""
    return _siblings(labels, name) and not _sense_named(name)


def _all_siblings(labels: tuple[str, ...]) -> bool:
    """Whether every branch name of ``labels`` is named by its path (:func:`_path_named`),
    so that no gain row can be named from its continuation's start."""
    from servoelastic.stability.crossings import mode_name

    return all(_path_named(labels, name) for name in {mode_name(label) for label in labels})


def name_crossings(
    model: ChannelModel,
    loop: OpenLoop,
    margins: LoopMargins,
    grid: FloatArray | None = None,
    nominal: NominalRoots | None = None,
) -> LoopMargins:
    """``margins`` with every gain and phase row named by the root it puts on the axis.

    Parameters
    ----------
    model : ChannelModel
        The channel with its loop, at its nominal gain.
    loop : OpenLoop
        ``model``'s loop broken at ``loop.dynamic_pressure`` (Pa).
    margins : LoopMargins
        The crossings of ``loop``.
    grid : ndarray, optional
        The sweep grid (Pa) whose first point the names are taken at; see
        :func:`naming_path`.
    nominal : NominalRoots, optional
        ``model``'s eigenpairs on ``grid``, shared by the rows of a study so that each
        phase row's nominal sweep reuses them (the same names, without re-solving the grid).
    """
    from servoelastic.stability.sweep import sweep_roots

    if not margins.gain_margins and not margins.phase_margins:
        return margins
    q = loop.dynamic_pressure
    path, index = naming_path(grid, q)
    # one nominal sweep names the starting roots of every row's continuation
    sweep = sweep_roots(model, path) if nominal is None else nominal.sweep_to(path)
    # every gain row's continuation on one shared path, and every phase row's on another
    gains = margins.gain_margins
    # the eigenvalues of the loop's gain and phase families solved once for every path
    solved = SolvedRoots(loop)
    if _all_siblings(sweep.branch_labels):
        # every name is a numbered sibling (a spinning channel whose whirl senses are not
        # told): whatever root a row's continuation started from, the row takes its
        # definition's sweep, so the continuation is not computed (docs/performance.md)
        gain_rows = tuple(
            replace(g, branch=gain_row_branch(model, q, g.db, g.frequency, path)) for g in gains
        )
    else:
        starts = continued_roots(
            loop,
            _gain_factors,
            [g.db for g in gains],
            GAIN_STEP_DB,
            [g.frequency for g in gains],
            solved,
        )
        gain_rows = tuple(
            replace(
                g, branch=_gain_row_name(model, sweep, index, loop, (g.db, g.frequency, r), path)
            )
            for g, r in zip(gains, starts, strict=True)
        )
    phases = margins.phase_margins
    starts = continued_roots(
        loop,
        _phase_factors,
        [p.deg for p in phases],
        PHASE_STEP_DEG,
        [p.frequency for p in phases],
        solved,
        mirrored=True,
    )
    phase_rows = tuple(
        replace(p, branch=_name_at(sweep, index, r)) for p, r in zip(phases, starts, strict=True)
    )
    return replace(margins, gain_margins=gain_rows, phase_margins=phase_rows)


__all__ = [
    "DEFAULT_NAMING_POINTS",
    "GAIN_STEP_DB",
    "PHASE_STEP_DEG",
    "axis_root",
    "closed_loop_with_factor",
    "gain_continued_root",
    "gain_factor",
    "gain_row_branch",
    "name_crossings",
    "naming_path",
    "phase_continued_root",
    "phase_factor",
    "root_label",
]

"""Gain and phase margins at every crossing, each named by the root that goes unstable.

Conventions (negative feedback, ``L = -gain C (sI - A)^-1 B``, closed loop ``1 + L = 0``):

- a *gain crossover* is a frequency where ``|L| = 1``; its phase margin is
  ``angle(-L)`` in degrees, in (-180, 180]: the phase lag (positive) or lead (negative)
  that would put ``L`` on ``-1``;
- a *phase crossover* is a frequency where ``L`` crosses the negative real axis; its gain
  margin is ``-20 log10 |L|`` dB: positive (``upward``) when the gain may rise by that
  much before ``L`` reaches ``-1``, negative (``downward``) when it may fall by that much;
- a crossing's ``branch`` is the closed-loop root its margin puts on the imaginary axis at
  the crossing frequency (the loop gain times ``10^(GM/20)``, or the loop transfer times
  ``e^(-j PM)``), labelled here by its modal participation there
  (:mod:`~servoelastic.margins.crossing_roots`); :func:`~servoelastic.margins.study.analyse_loop`
  renames it as the eigenvalue sweep names that root. A loop without state labels names a
  crossing after the open-loop pole nearest in frequency on a log scale;
  ``dominant_branch`` is the airframe branch whose modal term dominates ``L`` there, for
  information;
- a structural branch whose resonance peak stays below ``|L| = 1`` is *gain-stabilised*
  (its margin is the peak's distance below 0 dB); one whose peak rises through ``|L| = 1``
  crosses over and is *phase-stabilised* (its margins are the phase margins there).
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from servoelastic.margins.crossing_roots import gain_factor, phase_factor, root_label
from servoelastic.margins.crossovers import gain_crossovers, gain_margin_db, phase_crossovers
from servoelastic.margins.frequency_response import (
    FrequencyResponse,
    OpenLoop,
    SchurLoop,
    response_and_evaluator,
)
from servoelastic.margins.results import (
    AIRFRAME_PREFIXES,
    GainMargin,
    LoopBranch,
    LoopMargins,
    ModeStabilisation,
    PhaseMargin,
)


@dataclass(frozen=True)
class LoopEigen:
    """The eigendecomposition of an open loop's ``A`` (1/s), shared by its pole labels and
    its dominant branches: one ``eig``, one condition number, one inverse.

    Attributes
    ----------
    poles : ndarray of complex, shape (n,)
        Eigenvalues of ``A`` (1/s), in LAPACK's order.
    V : ndarray, shape (n, n)
        Right eigenvectors (columns).
    cond : float
        ``cond(V)``: below 1e10 the participation factors use the left eigenvectors; above
        it the residues are not computed.
    W : ndarray, shape (n, n), or None
        ``inv(V)`` (the left eigenvectors, rows) unless ``cond > 1e10``.
    """

    poles: np.ndarray
    V: np.ndarray
    cond: float
    W: np.ndarray | None

    @classmethod
    def of(cls, A: np.ndarray) -> LoopEigen:
        poles, V = np.linalg.eig(A)
        cond = float(np.linalg.cond(V))
        return cls(poles, V, cond, None if cond > 1e10 else np.linalg.inv(V))

    def participation(self) -> np.ndarray:
        """Participation factors ``|v_ik w_ki|`` (rows: states), as :func:`participation`."""
        if self.cond < 1e10 and self.W is not None:
            P = np.abs(self.V * self.W.T)
        else:
            P = np.abs(self.V) ** 2
        return np.asarray(P / np.maximum(P.sum(axis=0, keepdims=True), np.finfo(float).tiny))


def participation(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues of ``A`` and participation factors ``|v_ik w_ki|`` (rows: states).

    Each column sums to 1 for a diagonalisable ``A``; for a (numerically) defective ``A``
    the left eigenvectors are meaningless and ``|v_ik|^2`` normalised is used instead.
    """
    eigen = LoopEigen.of(A)
    return eigen.poles, eigen.participation()


def pole_labels(loop: OpenLoop, eigen: LoopEigen | None = None) -> tuple[np.ndarray, list[str]]:
    """Every open-loop pole and the state label it participates in most ("" unlabelled);
    ``eigen``: ``LoopEigen.of(loop.A)`` if already computed."""
    eigen = LoopEigen.of(loop.A) if eigen is None else eigen
    poles, P = eigen.poles, eigen.participation()
    labels = loop.state_labels if len(loop.state_labels) == loop.n_states else None
    if labels is None:
        return poles, [""] * poles.size
    groups = list(dict.fromkeys(labels))  # in order of first appearance
    if poles.size == 0:
        return poles, []
    if not np.all(np.isfinite(P)):
        out = []
        for k in range(poles.size):
            share: dict[str, float] = defaultdict(float)
            for i, lab in enumerate(labels):
                share[lab] += float(P[i, k])
            out.append(max(share, key=lambda name: share[name]))
        return poles, out
    # each label's share of each pole, summed state by state in order (cumsum adds in
    # sequence, as the sum over the states one at a time); the first largest label wins
    member = np.array(labels)
    shares = np.array([np.cumsum(P[member == g], axis=0)[-1] for g in groups])
    return poles, [groups[int(j)] for j in np.argmax(shares, axis=0)]


def dominant_branches(
    loop: OpenLoop,
    eigen: LoopEigen | None = None,
    labelled: tuple[np.ndarray, list[str]] | None = None,
) -> Callable[[float], str]:
    """A function ``omega -> label`` of the airframe branch whose modal term
    ``|r_k / (j omega - p_k)|`` (residue ``r_k = -gain (C v_k)(w_k B)``) contributes most to
    ``L(j omega)``; it returns "" when the eigenvectors are too ill-conditioned for residues.

    A second reading of "which branch is this crossing", beside the nearest-in-frequency
    label: a rigid-body loop's high-frequency phase crossover, shaped by actuator and gyro
    lag, is nearest a bending pole in frequency but dominated by the rigid-body term.
    ``eigen`` and ``labelled`` (:func:`pole_labels` of it): already computed, if given.
    """
    eigen = LoopEigen.of(loop.A) if eigen is None else eigen
    poles, V, W = eigen.poles, eigen.V, eigen.W
    _, labels = pole_labels(loop, eigen) if labelled is None else labelled
    airframe = np.array([lab.startswith(AIRFRAME_PREFIXES) for lab in labels], dtype=bool)
    if W is None or not airframe.any():
        return lambda _omega: ""
    residues = -loop.gain * (loop.C @ V) * (W @ loop.B)
    names = sorted({lab for lab, keep in zip(labels, airframe, strict=True) if keep})
    member = np.array(labels)
    masks = [member == name for name in names]

    def dominant(omega: float) -> str:
        with np.errstate(divide="ignore", invalid="ignore"):
            term = np.abs(residues / (1j * omega - poles))
        totals = [float(np.nansum(term[mask])) for mask in masks]
        return names[int(np.argmax(totals))]

    return dominant


def loop_branches(
    loop: OpenLoop, labelled: tuple[np.ndarray, list[str]] | None = None
) -> tuple[LoopBranch, ...]:
    """The open-loop poles (``Im >= 0``), each labelled by the label it participates most in.

    Without ``state_labels`` every pole is labelled ``pole-k`` (ascending frequency).
    ``labelled``: :func:`pole_labels` of ``loop``, if already computed.
    """
    poles, pole_label = pole_labels(loop) if labelled is None else labelled
    labels = loop.state_labels if len(loop.state_labels) == loop.n_states else None
    branches = []
    for k, p in enumerate(poles):
        if p.imag < -1e-12 * max(abs(p), 1.0):
            continue
        label = pole_label[k]
        oscillatory = abs(p.imag) > 1e-9 * abs(p)
        freq = abs(p.imag) if oscillatory else abs(p)
        branches.append(LoopBranch(label=label, pole=complex(p), frequency=float(freq)))
    branches.sort(key=lambda b: b.frequency)
    if labels is None:
        branches = [
            LoopBranch(f"pole-{i + 1}", b.pole, b.frequency) for i, b in enumerate(branches)
        ]
    return tuple(branches)


def nearest_branch(frequency: float, branches: tuple[LoopBranch, ...]) -> str:
    """Label of the airframe branch nearest ``frequency`` (rad/s) on a log scale.

    Falls back to every branch when the loop has no airframe-labelled pole (a textbook loop).
    """
    candidates = [b for b in branches if b.is_airframe] or list(branches)
    if not candidates:
        return ""
    tiny = 1e-12 * max(frequency, 1.0)
    distance = [abs(np.log(max(b.frequency, tiny) / frequency)) for b in candidates]
    return candidates[int(np.argmin(distance))].label


def loop_margins(
    loop: OpenLoop,
    omega_min: float | None = None,
    omega_max: float | None = None,
    response: FrequencyResponse | None = None,
    *,
    label: bool = True,
    evaluate: SchurLoop | None = None,
) -> LoopMargins:
    """Every gain and phase crossover of ``loop`` in ``omega_min .. omega_max`` (rad/s).

    Each crossing is bracketed on the adaptive grid of :func:`frequency_response` and then
    solved to machine precision by Brent's method on the exact ``L(j omega)``.

    ``label=False`` leaves each row's ``branch`` empty (""), for a caller that names every
    row itself (:func:`servoelastic.margins.study.analyse_loop`, by
    :func:`~servoelastic.margins.crossing_roots.name_crossings`): the local reading costs a
    participation analysis of the changed closed loop per row.

    ``evaluate``: ``SchurLoop.from_loop(loop)`` if already computed (with ``response``, as
    :func:`~servoelastic.margins.frequency_response.response_and_evaluator` gives both);
    without ``response`` the grid's own Schur form serves the crossings.

    Returns
    -------
    LoopMargins
        Crossings in increasing frequency; see the module docstring for signs.
    """
    if response is None:
        response, evaluate = response_and_evaluator(loop, omega_min, omega_max)
    elif evaluate is None:
        evaluate = SchurLoop.from_loop(loop)
    # one eigendecomposition of A for the pole labels and the dominant branches
    eigen = LoopEigen.of(loop.A)
    labelled = pole_labels(loop, eigen)
    branches = loop_branches(loop, labelled)
    dominant = dominant_branches(loop, eigen, labelled)
    omega, L = response.omega, response.response
    phase_margins = []
    for w in gain_crossovers(evaluate, omega, L):
        deg = float(np.degrees(np.angle(-complex(evaluate(1j * w)))))
        phase_margins.append(
            PhaseMargin(
                deg,
                w,
                _crossing_label(loop, branches, phase_factor(deg), w) if label else "",
                dominant(w),
            )
        )
    gain_margins = []
    for w, value in phase_crossovers(evaluate, omega, L):
        db = gain_margin_db(value)
        gain_margins.append(
            GainMargin(
                db,
                w,
                _crossing_label(loop, branches, gain_factor(db), w) if label else "",
                dominant(w),
            )
        )
    modes = _mode_stabilisation(branches, response)
    # the exact crossings join the grid, so plots and tables pass through them
    exact = np.array([g.frequency for g in gain_margins] + [p.frequency for p in phase_margins])
    if exact.size:
        omega_all = np.concatenate([omega, exact])
        order = np.argsort(omega_all, kind="stable")
        values = np.concatenate([L, evaluate(1j * exact)])
        response = FrequencyResponse(omega=omega_all[order], response=values[order])
    return LoopMargins(
        gain_margins=tuple(gain_margins),
        phase_margins=tuple(phase_margins),
        modes=modes,
        branches=branches,
        response=response,
    )


def _crossing_label(
    loop: OpenLoop, branches: tuple[LoopBranch, ...], factor: complex, omega: float
) -> str:
    # the root the margin puts on the axis, labelled where it is (the local reading; with
    # the channel model at hand, study.analyse_loop renames it as the sweep names it); a
    # loop without state labels (a textbook loop) falls back to the nearest pole's name
    if len(loop.state_labels) == loop.n_states:
        return root_label(loop, factor, omega)
    return nearest_branch(omega, branches)


def _mode_stabilisation(
    branches: tuple[LoopBranch, ...], response: FrequencyResponse
) -> tuple[ModeStabilisation, ...]:
    # The resonance of a structural pole is searched over a band reaching halfway (on a log
    # scale) to its airframe neighbours and never beyond +-15 %: wide enough to hold the peak
    # of a lightly damped mode, narrow enough not to pick up a neighbour's.
    airframe = [b for b in branches if b.is_airframe and b.frequency > 0.0]
    structural = [b for b in airframe if b.is_structural and b.pole.imag > 0.0]
    out = []
    magnitude = np.abs(response.response)
    for b in structural:
        others = [o.frequency for o in airframe if o is not b and o.frequency > 0.0]
        lower = [f for f in others if f < b.frequency]
        upper = [f for f in others if f > b.frequency]
        lo = max([np.sqrt(f * b.frequency) for f in lower] + [b.frequency / 1.15])
        hi = min([np.sqrt(f * b.frequency) for f in upper] + [b.frequency * 1.15])
        band = (response.omega >= lo) & (response.omega <= hi)
        if not np.any(band) or not np.all(np.isfinite(magnitude[band])):
            continue
        peak = float(np.max(magnitude[band]))
        kind = "gain" if peak < 1.0 else "phase"
        peak_db = 20.0 * np.log10(peak) if peak > 0.0 else -np.inf
        out.append(ModeStabilisation(b.label, b.frequency, float(peak_db), kind))
    return tuple(out)


__all__ = [
    "GainMargin",
    "LoopBranch",
    "LoopEigen",
    "LoopMargins",
    "ModeStabilisation",
    "PhaseMargin",
    "loop_branches",
    "loop_margins",
    "nearest_branch",
    "participation",
]

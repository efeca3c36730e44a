"""Joining flexible fin modes to a channel's open airframe (docs/theory.md, "Flexible fins
coupled with the body").

The body's equations of one channel are ``D_k a_k = F_k`` for its generalised accelerations
``a_k`` (pitch: ``u (alpha' - q)``, ``q'``, ``zeta_j''``; roll: ``p'``, ``gamma_j''``), with
``D_k`` the mass, inertia or generalised mass. A fin set's pattern of modal coordinates
``eta_i`` (every panel of the pattern deflecting ``c_k eta``, ``n_p = sum c_k^2``) adds

    D_k a_k + n_p sum_i G_ik eta_i''         = F_k + n_p qbar (L_k eta + L_c,k eta')
    m_i (eta_i'' + 2 zeta w_i eta_i' + w_i^2 eta_i) + sum_k G_ik a_k
                                             = qbar (Q_k eta + Q_c eta' / u + H_i x_body)_i

``G`` the inertia coupling (the plate's mass against the root's carried motion, and the
hinge rotor), ``L`` the fin's elastic lift on the body, ``H`` the load of the body's carried
incidence on the fin's modes and ``Q_k``, ``Q_c`` the fin's own aerodynamics. The mass
coupling makes the system ``E x' = (A0 + qbar A1) x``; ``E`` does not depend on ``qbar``, so
the model stays ``E^-1 A0 + qbar E^-1 A1``, exactly linear in the dynamic pressure. The
channel-specific terms (which motions the root carries, which fins deflect) are built in
:mod:`servoelastic.model.fin_channels`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from servoelastic.model.loop import Airframe
from servoelastic.vehicle import FloatArray


@dataclass(frozen=True)
class BodyRows:
    """Where the body's generalised accelerations ``a_k`` sit in a channel's airframe.

    ``a_k = mult[k] x'[cols[k]] + extra[k] @ x``; ``scale[k]`` is ``D_k`` (kg, kg m^2 or
    the generalised mass); ``elastic`` the indices ``k`` of the body's elastic modes and
    ``elastic_states`` the columns of their displacements (the restrained problem);
    ``names`` and ``units`` name each motion and its ``D_k`` in messages (``"roll"``,
    ``"kg m^2"``).
    """

    cols: tuple[int, ...]
    mult: FloatArray
    scale: FloatArray
    extra: FloatArray  # (nk, nx)
    elastic: tuple[int, ...]
    elastic_states: tuple[int, ...]
    names: tuple[str, ...] = ()
    units: tuple[str, ...] = ()


@dataclass(frozen=True)
class FinTerms:
    """One fin set's pattern in one channel: its modes and every coupling term.

    Attributes
    ----------
    name : str
        ``fin-<set>``: the states are ``fin-<set>-<kind>`` and ``fin-<set>-<kind>_dot``.
    kinds : tuple of str
    mass, omega : ndarray, shape (nf,)
        Generalised masses (kg) and in-vacuo frequencies (rad/s).
    damping_ratio : float
    weight : float
        ``n_p = sum c_k^2`` over the panels of the pattern.
    inertia : ndarray, shape (nf, nk)
        ``G``, in the units of ``D_k a_k`` per unit ``eta''``.
    lift, lift_rate : ndarray, shape (nk, nf)
        The fin's elastic lift on the body per unit qbar, per ``eta`` and per ``eta'``.
    carried : ndarray, shape (nf, nx)
        The body's carried incidence's load on the modes per unit qbar, per body state.
    stiffness, damping : ndarray, shape (nf, nf)
        The fin's own aerodynamics per unit qbar: ``Q_k`` (per ``eta``) and ``Q_c / u``
        (per ``eta'``).
    control, control_static : ndarray, shape (nf,)
        Load on the modes per radian of the channel's deflection, per unit qbar and not
        scaling with it (a hinged fin's actuator spring).
    control_body : ndarray, shape (nk,)
        Load on the body per radian of deflection per unit qbar (before ``n_p``).
    where : str
        The fin set's case-file path in messages (``aerodynamics.fin_set[0]``).
    states : int or None
        The reduced coupled basis (docs/fins.md, "Reduced coupled basis"): only the first
        ``states`` modes are states of the airframe, the others move rigidly with the root in
        the dynamic model and stay in the restrained problem. ``None``: every mode.
    """

    name: str
    kinds: tuple[str, ...]
    mass: FloatArray
    omega: FloatArray
    damping_ratio: float
    weight: float
    inertia: FloatArray
    lift: FloatArray
    lift_rate: FloatArray
    carried: FloatArray
    stiffness: FloatArray
    damping: FloatArray
    control: FloatArray
    control_static: FloatArray
    control_body: FloatArray
    where: str = "aerodynamics.fin_set"
    states: int | None = None

    @property
    def count(self) -> int:
        """Number of fin modes."""
        return int(self.mass.size)

    def leading(self) -> FinTerms:
        """The terms of the modes that are states (the first :attr:`states`); ``self``
        when :attr:`states` is ``None`` or covers every mode."""
        n = self.count if self.states is None else min(self.states, self.count)
        if n == self.count:
            return self
        return replace(
            self,
            kinds=self.kinds[:n],
            mass=self.mass[:n],
            omega=self.omega[:n],
            inertia=self.inertia[:n],
            lift=self.lift[:, :n],
            lift_rate=self.lift_rate[:, :n],
            carried=self.carried[:n],
            stiffness=self.stiffness[:n, :n],
            damping=self.damping[:n, :n],
            control=self.control[:n],
            control_static=self.control_static[:n],
            states=None,
        )


def fin_state_names(terms: FinTerms) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """``(names, labels)`` of one fin's ``2 nf`` states."""
    labels = tuple(f"{terms.name}-{kind}" for kind in terms.kinds)
    return (*labels, *(f"{label}_dot" for label in labels)), (*labels, *labels)


def couple_fins(airframe: Airframe, body: BodyRows, fins: tuple[FinTerms, ...]) -> Airframe:
    """The airframe with the fins' modal states appended after its own (module notes).

    Parameters
    ----------
    airframe : Airframe
        The channel's open airframe with rigid fins (states ``nx``).
    body : BodyRows
        Where its generalised accelerations sit.
    fins : tuple of FinTerms
        The flexible fin sets' terms in this channel.

    Returns
    -------
    Airframe
        States ``[airframe, fin_1 eta, fin_1 eta', fin_2 ...]`` of each fin's first
        ``states`` modes (:meth:`FinTerms.leading`; the restrained problem keeps them
        all); ``A0``, ``A1``, the control vectors solved through the mass coupling; the
        sensor reads the body only.
    """
    if not fins:
        return airframe
    rows = fin_rows(airframe, body, fins)
    solved = np.asarray(np.linalg.solve(rows.E, np.column_stack(rows.columns())), dtype=float)
    nx = rows.E.shape[0]
    return Airframe(
        channel=airframe.channel,
        speed=airframe.speed,
        A0=solved[:, :nx],
        A1=solved[:, nx : 2 * nx],
        control=solved[:, 2 * nx],
        state_names=rows.names,
        state_labels=rows.labels,
        sensor_row=None if airframe.sensor_row is None else _pad(airframe.sensor_row, nx),
        elastic_stiffness=rows.elastic_stiffness,
        elastic_aero_stiffness=rows.elastic_aero_stiffness,
        static_control=None if rows.static is None else solved[:, 2 * nx + 1],
    )


@dataclass(frozen=True)
class FinRows:
    """A channel's equations with its fins' states, before the mass coupling is solved:
    ``E x' = (A0 + qbar A1) x + control delta (+ static delta)`` (module notes), each body
    row divided by its ``D_k mult_k`` and each fin row by its generalised mass, so that a
    row's terms are accelerations of its own state. :func:`couple_fins` solves it; the
    spinning channel (:mod:`servoelastic.model.pitch_yaw`) adds its terms to the rows of two
    planes first. ``offsets[f]`` is the first state of fin ``f`` (its ``eta``; its ``eta'``
    follow after ``terms[f].count``), ``terms`` the fins' terms as states (their leading
    modes)."""

    E: FloatArray
    A0: FloatArray
    A1: FloatArray
    control: FloatArray
    static: FloatArray | None
    names: tuple[str, ...]
    labels: tuple[str, ...]
    terms: tuple[FinTerms, ...]
    offsets: tuple[int, ...]
    elastic_stiffness: FloatArray | None
    elastic_aero_stiffness: FloatArray | None

    def columns(self) -> list[FloatArray]:
        """``[A0, A1, control]`` and ``static`` when there is one: the right-hand sides
        :func:`couple_fins` solves ``E`` for."""
        return [self.A0, self.A1, self.control, *([] if self.static is None else [self.static])]


def fin_rows(airframe: Airframe, body: BodyRows, fins: tuple[FinTerms, ...]) -> FinRows:
    """The channel's rows with the fins' states (:class:`FinRows`), not yet solved; the
    coupled mass matrix is checked first (:func:`check_mass_coupling`, every mode)."""
    check_mass_coupling(airframe.channel, body, fins)  # every mode: the reduced basis' too
    restrained = fins
    fins = tuple(f.leading() for f in fins)
    nb = airframe.A0.shape[0]
    nx = nb + sum(2 * f.count for f in fins)
    A0 = _pad(airframe.A0, nx)
    A1 = _pad(airframe.A1, nx)
    control = _pad(airframe.control, nx)
    static = _pad(airframe.static_control, nx) if airframe.static_control is not None else None
    E = np.eye(nx)
    cols = np.asarray(body.cols)
    row_scale = 1.0 / (body.scale * body.mult)  # body row k: D_k mult_k x'_col = ...
    names, labels = list(airframe.state_names), list(airframe.state_labels)
    offsets = []
    offset = nb
    for f in fins:
        n = f.count
        offsets.append(offset)
        ie, ir = slice(offset, offset + n), slice(offset + n, offset + 2 * n)
        A0[ie, ir] = np.eye(n)
        A0[ir, ie] = -np.diag(f.omega**2)
        A0[ir, ir] = -np.diag(2.0 * f.damping_ratio * f.omega)
        inv_m = 1.0 / f.mass
        A1[ir, ie] += inv_m[:, None] * f.stiffness
        A1[ir, ir] += inv_m[:, None] * f.damping
        A1[ir, :nb] += inv_m[:, None] * f.carried
        # the body's rows: its acceleration against the fin's, and the fin's elastic lift
        body_scale = (f.weight * row_scale)[:, None]
        A1[cols, ie] += body_scale * f.lift
        A1[cols, ir] += body_scale * f.lift_rate
        E[cols, ir] += body_scale * f.inertia.T
        # the fin's rows: a_k = mult x'_col + extra x
        E[ir, cols] += inv_m[:, None] * f.inertia * body.mult[None, :]
        A0[ir, :nb] -= inv_m[:, None] * (f.inertia @ body.extra)
        control[ir] += inv_m * f.control
        control[cols] += f.weight * row_scale * f.control_body
        if np.any(f.control_static):
            static = np.zeros(nx) if static is None else static
            static[ir] += inv_m * f.control_static
        fin_names, fin_labels = fin_state_names(f)
        names += fin_names
        labels += fin_labels
        offset += 2 * n
    stiffness, aero_stiffness = _restrained(airframe, body, restrained)
    return FinRows(
        E=E,
        A0=A0,
        A1=A1,
        control=control,
        static=static,
        names=tuple(names),
        labels=tuple(labels),
        terms=fins,
        offsets=tuple(offsets),
        elastic_stiffness=stiffness,
        elastic_aero_stiffness=aero_stiffness,
    )


class IndefiniteFinMass(ValueError):
    """The coupled mass matrix of a channel is not positive definite (one line; ``index`` is
    the fin set's place among ``[[aerodynamics.fin_set]]``, ``-1`` when not known): the
    structure tables do not hold the plates (:mod:`servoelastic.model.build` adds the
    numbers to add)."""

    def __init__(self, head: str, advice: str, index: int) -> None:
        super().__init__(f"{head}{advice}")
        self.head, self.advice, self.index = head, advice, index


def _index(where: str) -> int:
    """``aerodynamics.fin_set[3]`` -> 3 (-1 without an index)."""
    head, _, tail = where.partition("[")
    return int(tail.rstrip("]")) if head and tail.rstrip("]").isdigit() else -1


#: Smallest eigenvalue of ``I - D^-1/2 P D^-1/2`` (``P`` the plates' participation) the mass
#: coupling accepts: below it the coupled mass matrix is indefinite or nearly singular.
SCHUR_TOLERANCE = 1.0e-6


def check_mass_coupling(channel: str, body: BodyRows, fins: tuple[FinTerms, ...]) -> None:
    """Refuse an indefinite coupled mass matrix (docs/theory.md, "Flexible fins coupled with
    the body", "Inertia").

    Scaled by ``n_p`` on the fin rows, the mass matrix is symmetric,
    ``[[D, n_p G^T], [n_p G, n_p m]]``; it is positive definite iff the Schur complement
    ``D - sum_f n_p G_f^T m_f^-1 G_f`` is. The formulation takes ``D`` as the body's inertia
    *with* the plates carried rigidly (their mass in the structure tables), of which the fin
    modes' participation is a part; a ``D`` without them lets a passive structure grow
    (real roots of ``A0`` with positive real part).

    Raises
    ------
    IndefiniteFinMass
        One line naming the first fin set whose participation makes the complement lose
        definiteness (relative tolerance :data:`SCHUR_TOLERANCE`), the channel, the body's
        and the plates' inertia along the motion it fails on, with units.
    """
    D = body.scale
    root = 1.0 / np.sqrt(D)
    participation = np.zeros((D.size, D.size))
    for f in fins:
        participation = participation + f.weight * f.inertia.T @ (f.inertia / f.mass[:, None])
        scaled = root[:, None] * participation * root[None, :]
        values, vectors = np.linalg.eigh(0.5 * (scaled + scaled.T))
        if 1.0 - values[-1] > SCHUR_TOLERANCE:
            continue
        v = vectors[:, -1]
        k = int(np.argmax(np.abs(v)))
        motion = root * v / (root[k] * v[k])  # the failing motion, unit a_k
        body_inertia = float(motion @ (D * motion))
        plates = float(motion @ participation @ motion)
        name = body.names[k] if body.names else f"row {k}"
        unit = f" {body.units[k]}" if body.units else ""
        raise IndefiniteFinMass(
            f"{f.where}.plate.coupled = true: in the {channel} channel the fin plates' modal "
            f"inertia {plates:.4g}{unit} reaches the body's {body_inertia:.4g}{unit} (in the "
            f"motion led by {name}): the coupled mass matrix is not positive definite; the "
            "structure tables are the whole vehicle, fins included: add the plates' mass and "
            "inertia (structure.roll_inertia_per_length, structure.mass_per_length, "
            "[[structure.point_mass]])",
            f", or set {f.where}.plate.coupled = false",
            _index(f.where),
        )


def _pad(a: FloatArray, n: int) -> FloatArray:
    out = np.zeros((n, n) if a.ndim == 2 else n)
    if a.ndim == 2:
        out[: a.shape[0], : a.shape[1]] = a
    else:
        out[: a.size] = a
    return out


def _restrained(
    airframe: Airframe, body: BodyRows, fins: tuple[FinTerms, ...]
) -> tuple[FloatArray | None, FloatArray | None]:
    """The restrained elastic problem with the fin modes (docs/theory.md, "The two
    divergences"): every rate and the rigid states zero, ``(K - qbar A_e) [zeta; eta] = 0``,
    each row in its own equation's units (the determinant does not depend on row scales)."""
    K, Ae = airframe.elastic_stiffness, airframe.elastic_aero_stiffness
    if K is None or Ae is None:
        return K, Ae
    nb = K.shape[0]
    total = nb + sum(f.count for f in fins)
    K_out, A_out = _pad(K, total), _pad(Ae, total)
    rows = list(body.elastic)
    states = list(body.elastic_states)
    offset = nb
    for f in fins:
        i = slice(offset, offset + f.count)
        K_out[i, i] = np.diag(f.mass * f.omega**2)
        A_out[i, i] = f.stiffness
        if rows:
            A_out[:nb, i] = f.weight * f.lift[rows]
            A_out[i, :nb] = f.carried[:, states]
        offset += f.count
    return K_out, A_out


__all__ = [
    "SCHUR_TOLERANCE",
    "BodyRows",
    "FinRows",
    "FinTerms",
    "IndefiniteFinMass",
    "check_mass_coupling",
    "couple_fins",
    "fin_rows",
    "fin_state_names",
]

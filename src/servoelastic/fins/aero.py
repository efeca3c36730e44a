"""Supersonic aerodynamics of a flexible fin's plate modes, per unit dynamic pressure.

The load per unit area on the plate (positive along ``+w``, docs/theory.md, "Flexible fins:
aerodynamics and flutter") is, with ``x`` aft and ``w`` the plate's deflection,

    quasi-steady linear theory:  f = -(4 qbar / beta) [dw/dx + mu (1/u) dw/dt],
                                 beta = sqrt(M^2 - 1),  mu = (M^2 - 2) / (M^2 - 1);
    first-order piston theory:   f = -(4 qbar / M) [dw/dx + (1/u) dw/dt].

The first is the two-dimensional unsteady supersonic thin-aerofoil theory to first order in
the reduced frequency (Bisplinghoff, Ashley and Halfman, *Aeroelasticity*, Addison-Wesley
1955, ch. 6; Dowell, *Aeroelasticity of Plates and Shells*, Noordhoff 1975, ch. 3), the
second its limit for ``M^2 >> 1`` (Ashley and Zartarian, "Piston Theory: A New Aerodynamic
Tool for the Aeroelastician", J. Aeronaut. Sci. 23, 1956, 1109-1118, DOI 10.2514/8.3740):
the surface pressure is ``p = p_inf + rho a v_n`` on each face, ``v_n = dw/dt + u dw/dx``,
so the two faces together load the plate by ``-2 rho a v_n = -(4 qbar/M)(dw/dx + dw/dt/u)``.

Both laws are local (each point feels its own slope and velocity: strip theory, no tip or
root relief), so with ``w = sum_j phi_j q_j`` the generalised force on mode ``i`` is

    Q_i = qbar [ sum_j K_ij q_j + sum_j C_ij q_dot_j / u ],
    K_ij = -a_k int phi_i dphi_j/dx dA,   C_ij = -a_c int phi_i phi_j dA,

``a_k = 4/beta``, ``a_c = 4 mu/beta`` (piston: ``a_k = a_c = 4/M``), integrated with the
planform's Gauss rule. ``C`` is minus a Gram matrix times ``a_c``: the aerodynamic damping
``-qbar C / u`` is dissipative exactly when ``a_c > 0``, i.e. above ``M = sqrt(2)`` for the
quasi-steady law; below it the term feeds energy into the fin (a warning says so).
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass
from typing import Literal, Protocol

import numpy as np

from servoelastic.vehicle import FloatArray

#: The two pressure laws.
Theory = Literal["quasi-steady", "piston"]
THEORIES: tuple[str, ...] = ("quasi-steady", "piston")

#: At and below this Mach number the fin's aerodynamics is the doublet-lattice method
#: (``fins/dlm.py``); this module's pressure laws hold from :data:`SUPERSONIC_MIN_MACH` up.
SUBSONIC_MAX_MACH = 0.8
#: Transonic band with no linear theory: 0.8 < M < 1.2 (the panels' own bound,
#: :data:`servoelastic.aero.ranges.SUPERSONIC_MIN_MACH`).
SUPERSONIC_MIN_MACH = 1.2
#: Below this Mach number the quasi-steady damping factor (M^2 - 2)/(M^2 - 1) is negative.
DAMPING_SIGN_MACH = math.sqrt(2.0)
#: Order of the planform's Gauss rule (``FinModes.quadrature``: exact for polynomials of this
#: total degree). The aerodynamic matrices integrate products of two Ritz shapes (Legendre
#: order 11 per direction, times the root's clamping factor): on the bundled example's tail
#: fin at 8 modes they change by 3e-2 from order 8 to 40, 1e-5 at 16, 1e-15 at 30 (relative,
#: largest entry; tests/unit/test_fins_flutter.py).
AERO_ORDER = 32
#: Below this Mach number piston theory (a high-Mach limit) is flagged: at M = 2 its
#: stiffness factor 4/M is 13 % below the linear theory's 4/beta.
PISTON_MIN_MACH = 2.0


class Planform(Protocol):
    """A trapezoidal fin planform in its own axes (``FinGeometry`` of :mod:`.modes`), m."""

    @property
    def root_chord(self) -> float: ...
    @property
    def tip_chord(self) -> float: ...
    @property
    def span(self) -> float: ...
    @property
    def sweep(self) -> float: ...


class FinModeSet(Protocol):
    """What the fin's aerodynamics and flutter take: ``FinModes`` of :mod:`.modes`, or any
    exact mode set with the same attributes (frequencies rad/s, generalised masses kg,
    ``shapes(x, y)`` giving ``w, dw/dx, dw/dy`` of each mode, ``quadrature`` the planform's
    points (m) and weights (m^2))."""

    @property
    def geometry(self) -> Planform: ...
    @property
    def frequencies(self) -> FloatArray: ...
    @property
    def kinds(self) -> tuple[str, ...]: ...
    @property
    def generalized_mass(self) -> FloatArray: ...
    @property
    def damping_ratio(self) -> float: ...
    def shapes(self, x: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``w, dw/dx, dw/dy`` of every mode at the points, each shape (n, npoints)."""
        ...

    def quadrature(self, order: int = 8) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Points ``x, y`` (m) and weights (m^2) of a Gauss rule over the planform."""
        ...


@dataclass(frozen=True)
class FinAero:
    """Generalised aerodynamic matrices of a fin's modes per unit dynamic pressure.

    The generalised force is ``qbar (stiffness @ q + damping @ q_dot / speed)``.

    Attributes
    ----------
    mach : float
    theory : {"quasi-steady", "piston"}
    stiffness : ndarray, shape (n, n)
        ``K_ij = -a_k int phi_i dphi_j/dx dA``, m^2 per unit of the modal coordinates
        (N per Pa of dynamic pressure for shapes normalised to 1 m).
    damping : ndarray, shape (n, n)
        ``C_ij = -a_c int phi_i phi_j dA``, m^2 (multiplies ``q_dot / u``).
    stiffness_factor, damping_factor : float
        ``a_k`` and ``a_c`` (dimensionless): ``4/beta`` and ``4 mu/beta``, or ``4/M``.
    warnings : tuple of str
        Every way this Mach number is outside the theory's range (empty when inside).
    """

    mach: float
    theory: str
    stiffness: FloatArray
    damping: FloatArray
    stiffness_factor: float
    damping_factor: float
    warnings: tuple[str, ...] = ()


def pressure_factors(mach: float, theory: str = "quasi-steady") -> tuple[float, float]:
    """``(a_k, a_c)``: the load is ``f = -qbar (a_k dw/dx + a_c dw/dt / u)``, ``M >= 1.2``.

    ``a_k = 4/beta``, ``a_c = (4/beta)(M^2 - 2)/(M^2 - 1)`` (quasi-steady), or
    ``a_k = a_c = 4/M`` (piston theory).
    """
    if theory not in THEORIES:
        raise ValueError(f"fin aerodynamics theory {theory!r}: expected one of {THEORIES}")
    if not math.isfinite(mach) or mach < SUPERSONIC_MIN_MACH:
        raise ValueError(f"supersonic fin aerodynamics needs Mach >= 1.2, got {mach!r}")
    if theory == "piston":
        return 4.0 / mach, 4.0 / mach
    m2 = mach * mach
    beta = math.sqrt(m2 - 1.0)
    return 4.0 / beta, 4.0 / beta * (m2 - 2.0) / (m2 - 1.0)


def range_warnings(mach: float, theory: str = "quasi-steady") -> tuple[str, ...]:
    """Why the fin aerodynamics at ``mach`` is outside its range (empty when inside).

    ``M <= 0.8``: the doublet-lattice method (``theory`` does not apply there);
    ``0.8 < M < 1.2``: no linear theory holds (transonic), the onsets are interpolated
    between Mach 0.8 and 1.2; ``1.2 <= M < sqrt(2)``: the quasi-steady damping term has
    changed sign (anti-damping) and the theory degrades towards ``M = 1``; piston theory
    below ``M = 2``: outside its high-Mach limit.
    """
    out = []
    if mach <= SUBSONIC_MAX_MACH:
        return ()
    if mach < SUPERSONIC_MIN_MACH:
        out.append(
            f"fin flutter at Mach {mach:.4g}: transonic (0.8 < M < 1.2), no linear theory "
            "holds; the onsets are interpolated linearly in Mach between the doublet-lattice "
            "ones at Mach 0.8 and the supersonic ones at Mach 1.2 (same speed of sound): "
            "indicative only"
        )
    elif theory == "quasi-steady" and mach < DAMPING_SIGN_MACH:
        out.append(
            f"fin flutter at Mach {mach:.4g} < sqrt(2): the quasi-steady aerodynamic damping "
            "factor (M^2 - 2)/(M^2 - 1) is negative (the air feeds the fin's motion) and the "
            "theory degrades towards M = 1; treat the onsets as indicative"
        )
    if theory == "piston" and SUPERSONIC_MIN_MACH <= mach < PISTON_MIN_MACH:
        out.append(
            f"fin flutter at Mach {mach:.4g} < 2 with piston theory: it is the high-Mach "
            f"limit of linear theory (stiffness 4/M = {4.0 / mach:.4g} against 4/beta = "
            f"{4.0 / math.sqrt(mach * mach - 1.0):.4g})"
        )
    return tuple(out)


def analysed(mach: float) -> bool:
    """Whether the fin aerodynamics has a method at ``mach``: the doublet lattice at
    ``0 <= M <= 0.8``, supersonic theory at ``M >= 1.2`` (between them the onsets are
    interpolated, ``servoelastic.analysis.fins``)."""
    return math.isfinite(mach) and (0.0 <= mach <= SUBSONIC_MAX_MACH or mach >= SUPERSONIC_MIN_MACH)


#: :func:`modal_integrals` of the mode sets still alive, by ``(id(modes), order)``: the
#: matched envelope and the trajectory rebuild a fin's aerodynamics at every speed and Mach
#: from the same (frozen) modes, and the integrals depend on the modes only.
_INTEGRALS: dict[tuple[int, int], tuple[weakref.ref[object], tuple[FloatArray, FloatArray]]] = {}


def modal_integrals(modes: FinModeSet, order: int = AERO_ORDER) -> tuple[FloatArray, FloatArray]:
    """``(int phi_i dphi_j/dx dA, int phi_i phi_j dA)`` over the planform, m^2, (n, n) each
    (read-only; computed once per mode set object and ``order``)."""
    key = (id(modes), order)
    hit = _INTEGRALS.get(key)
    if hit is not None and hit[0]() is modes:
        return hit[1]
    x, y, weight = modes.quadrature(order)
    w, dwdx, _ = modes.shapes(x, y)
    slope: FloatArray = np.array((w * weight) @ dwdx.T, dtype=float)
    product = (w * weight) @ w.T
    gram: FloatArray = np.array(0.5 * (product + product.T), dtype=float)
    slope.setflags(write=False)
    gram.setflags(write=False)

    def forget(_: object, key: tuple[int, int] = key) -> None:
        _INTEGRALS.pop(key, None)

    try:
        ref: weakref.ref[object] = weakref.ref(modes, forget)
    except TypeError:  # a mode set without weak references: not cached
        return slope, gram
    _INTEGRALS[key] = (ref, (slope, gram))
    return slope, gram


def fin_aero(
    modes: FinModeSet, mach: float, theory: str = "quasi-steady", order: int = AERO_ORDER
) -> FinAero:
    """The generalised aerodynamic matrices of ``modes`` at ``mach`` (``M >= 1.2``).

    Parameters
    ----------
    modes : FinModeSet
        The fin's in-vacuo modes.
    mach : float
        Free-stream Mach number (>= 1.2; below, :func:`range_warnings` says why not).
    theory : {"quasi-steady", "piston"}
        The pressure law (module notes).
    order : int
        Order of the planform's Gauss rule (:data:`AERO_ORDER`).
    """
    a_k, a_c = pressure_factors(mach, theory)
    slope, gram = modal_integrals(modes, order)
    return FinAero(
        mach=float(mach),
        theory=theory,
        stiffness=-a_k * slope,
        damping=-a_c * gram,
        stiffness_factor=a_k,
        damping_factor=a_c,
        warnings=range_warnings(mach, theory),
    )


__all__ = [
    "AERO_ORDER",
    "DAMPING_SIGN_MACH",
    "PISTON_MIN_MACH",
    "SUBSONIC_MAX_MACH",
    "SUPERSONIC_MIN_MACH",
    "THEORIES",
    "FinAero",
    "FinModeSet",
    "Planform",
    "Theory",
    "analysed",
    "fin_aero",
    "modal_integrals",
    "pressure_factors",
    "range_warnings",
]

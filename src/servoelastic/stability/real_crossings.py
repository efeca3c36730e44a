"""Every divergence inside a bracket, exactly: the real roots of ``det(A0 + qbar A1) = 0``.

A real root of ``A0 + qbar A1`` passes through zero exactly where the pencil is singular,
so the real, finite generalised eigenvalues ``mu`` of ``(A0, -A1)``
(``(A0 + mu A1) v = 0``) are *every* divergence crossing of the deflated pencil, however
many lie between two grid points (see ``docs/theory.md``, the two divergences). Each is
classified by the sign change of the root through zero: for a simple root with right and
left null vectors ``v``, ``w`` the first-order perturbation gives

    d lambda / d qbar = (w^H A1 v) / (w^H v),

positive for an onset (the root enters the right half plane as ``qbar`` rises), negative
for a recovery. Where ``w^H v`` vanishes (a defective root at zero, like the rigid-body pair
at ``qbar = 0``) the direction is not defined to first order and is left to the grid
(:attr:`ExactRoot.onset` is None).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from servoelastic.stability.eigen import pencil_eig_lr
from servoelastic.vehicle import FloatArray

#: Relative imaginary part below which a generalised eigenvalue counts as real.
REAL_RTOL = 1e-9

#: ``|w^H v| / (|w| |v|)`` below which the root through zero counts as defective (its
#: direction undefined to first order). Simple roots of these models sit many orders above.
DEFECTIVE_RTOL = 1e-8

#: Relative slope ``|d lambda/d qbar| * width / rho`` below which a root only touches zero.
TOUCH_RTOL = 1e-12


@dataclass(frozen=True)
class ExactRoot:
    """A dynamic pressure (Pa) at which a real root of ``A0 + qbar A1`` is exactly zero.

    Attributes
    ----------
    dynamic_pressure : float
        Pa.
    onset : bool or None
        True when the root goes from the left to the right half plane as ``qbar`` rises,
        False for the reverse; None where the first-order slope is undefined (defective).
    """

    dynamic_pressure: float
    onset: bool | None


def pencil_roots(
    A0: FloatArray, A1: FloatArray, within: tuple[float, float] | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Real finite generalised eigenvalues of ``(A0, -A1)`` (Pa) and the slope
    ``d lambda/d qbar`` (1/(s Pa)) of the root through zero at each (NaN where defective).

    One LAPACK call for the whole range; :func:`roots_in` then selects per bracket.
    ``within = (q_min, q_max)`` (Pa): only the eigenvalues in that closed range, whose
    eigenvectors alone are then unpacked and normalised for their slopes.
    """
    if A0.shape[0] == 0:
        return np.zeros(0), np.zeros(0)
    with np.errstate(divide="ignore", invalid="ignore"):
        # scipy.linalg.eig(A0, -A1, left=True, right=True), to the bit, the vectors of the
        # real eigenvalues only (pencil_eig_lr)
        eigen = pencil_eig_lr(A0, -A1)
    values = eigen.values
    finite = np.isfinite(values)
    real = finite & (np.abs(values.imag) <= REAL_RTOL * np.maximum(np.abs(values), 1.0))
    if within is not None:
        real &= (values.real >= within[0]) & (values.real <= within[1])
    mu = values.real[real]
    if not np.any(real):
        return mu, np.full(0, np.nan)
    w, v = eigen.left(real), eigen.right(real)
    overlap = np.einsum("ik,ik->k", w.conj(), v)
    norms = np.linalg.norm(w, axis=0) * np.linalg.norm(v, axis=0)
    forced = np.einsum("ik,ik->k", w.conj(), A1 @ v)
    simple = np.abs(overlap) > DEFECTIVE_RTOL * norms
    slope = np.full(mu.size, np.nan)
    slope[simple] = (forced[simple] / overlap[simple]).real
    return mu, slope


def roots_in(
    mu: np.ndarray, slope: np.ndarray, qa: float, qb: float, scale: float
) -> list[ExactRoot]:
    """The roots of :func:`pencil_roots` in ``[qa, qb]`` (Pa), ascending.

    ``scale`` (1/s) is the spectral radius there: a slope with ``|slope| (qb - qa)`` below
    :data:`TOUCH_RTOL` of it is a root that touches zero without crossing and is dropped.
    Values within round-off of an end point (a root that leaves zero at ``qbar = 0`` comes
    out at 1e-28 .. 1e-10 of the bracket, depending on the state order) are that end point.
    """
    width = qb - qa
    slack = 1e-9 * width
    out = []
    for q, s in sorted(zip(mu.tolist(), slope.tolist(), strict=True)):
        if not qa - slack <= q <= qb + slack:
            continue
        q = float(np.clip(q, qa, qb))
        for end in (qa, qb):
            if abs(q - end) <= 1e-8 * width:
                q = end
        if np.isnan(s):
            out.append(ExactRoot(q, None))
        elif abs(s) * width > TOUCH_RTOL * scale:
            out.append(ExactRoot(q, bool(s > 0.0)))
    return out


__all__ = ["DEFECTIVE_RTOL", "REAL_RTOL", "TOUCH_RTOL", "ExactRoot", "pencil_roots", "roots_in"]

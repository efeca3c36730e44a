"""Restrained elastic divergence: ``det(K - qbar A_e) = 0``.

The physics: docs/theory.md, "The two divergences".
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from servoelastic.model.channel import ChannelModel

#: A generalised eigenvalue counts as real when ``|Im| <= REAL_RTOL * |mu|``: ``K`` and
#: ``A_e`` are real, so genuinely real roots come out real to round-off.
REAL_RTOL = 1e-9


def restrained_divergence(model: ChannelModel) -> float | None:
    """Lowest positive dynamic pressure (Pa) with ``det(K - qbar A_e) = 0``.

    The elastic modes alone at fixed incidence and no rates: ``K`` the generalised
    stiffness (N/m per unit coordinate), ``A_e`` the aerodynamic stiffness per unit ``qbar``.

    Returns
    -------
    float or None
        ``None`` when the model has no elastic modes or no real positive root.

    Notes
    -----
    ``det(K - qbar A_e) = 0`` is the generalised eigenproblem ``K v = qbar A_e v``; its
    infinite eigenvalues (``A_e`` singular, e.g. a mode the load does not twist) and
    complex ones (a non-symmetric ``A_e``) are not divergences.
    """
    K = model.elastic_stiffness
    Ae = model.elastic_aero_stiffness
    if K is None or Ae is None or np.size(K) == 0:
        return None
    with np.errstate(divide="ignore", invalid="ignore"):
        mu = scipy.linalg.eigvals(np.atleast_2d(K), np.atleast_2d(Ae))
    mu = mu[np.isfinite(mu)]
    real = mu.real[np.abs(mu.imag) <= REAL_RTOL * np.abs(mu)]
    positive = real[real > 0.0]
    return float(np.min(positive)) if positive.size else None


__all__ = ["REAL_RTOL", "restrained_divergence"]

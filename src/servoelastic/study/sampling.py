"""Sample ``i`` of a study as a pure function of the seed and ``i``.

Each sample draws its own uniforms from ``numpy.random.SeedSequence(seed, spawn_key=(i,))``
(the ``i``-th child that ``SeedSequence(seed).spawn`` would give), so a sample's values do
not depend on which worker computes it, in which order, or how many samples came before.
The uniforms go through each distribution's inverse CDF (``scipy.stats`` ``ppf``): one
uniform per parameter, whatever the distribution.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from servoelastic.vehicle import FloatArray

#: Uniforms are kept off 0 and 1 so that unbounded inverse CDFs stay finite.
_TINY = 1e-16


@dataclass(frozen=True)
class Parameter:
    """One uncertain input of a Monte Carlo study.

    Attributes
    ----------
    key : str
        Dotted case key, as ``--set`` takes it.
    distribution : str
        ``"normal"`` (mean, std), ``"lognormal"`` (median, sigma of the logarithm),
        ``"uniform"`` (low, high) or ``"truncnormal"`` (mean, std, low, high).
    shape : tuple of (str, float)
        The distribution's parameters by name, in the key's units (or plain numbers for a
        factor).
    applies : str
        ``"value"`` (the draw is the value) or ``"factor"`` (it multiplies the nominal).
    """

    key: str
    distribution: str
    shape: tuple[tuple[str, float], ...]
    applies: str = "value"

    def quantile(self, u: FloatArray) -> FloatArray:
        """The inverse CDF at the probabilities ``u`` (each in (0, 1))."""
        from scipy import stats

        p = dict(self.shape)
        direct = _direct_quantile(self.distribution, p, np.asarray(u, dtype=float))
        if direct is not None:
            return direct
        if self.distribution == "normal":
            return np.asarray(stats.norm.ppf(u, loc=p["mean"], scale=p["std"]), dtype=float)
        if self.distribution == "lognormal":
            return np.asarray(stats.lognorm.ppf(u, s=p["sigma"], scale=p["median"]), dtype=float)
        if self.distribution == "uniform":
            return np.asarray(
                stats.uniform.ppf(u, loc=p["low"], scale=p["high"] - p["low"]), dtype=float
            )
        if self.distribution == "truncnormal":
            a = (p["low"] - p["mean"]) / p["std"]
            b = (p["high"] - p["mean"]) / p["std"]
            return np.asarray(
                stats.truncnorm.ppf(u, a, b, loc=p["mean"], scale=p["std"]), dtype=float
            )
        raise ValueError(f"unknown distribution {self.distribution!r}")


def _direct_quantile(distribution: str, p: dict[str, float], u: FloatArray) -> FloatArray | None:
    """``scipy.stats``' ``ppf`` of a normal, lognormal or uniform distribution written out,
    for ``u`` in (0, 1) and a positive, finite scale: ``rv_continuous.ppf`` is then
    ``_ppf(u) * scale + loc``, with ``_ppf`` the standard quantile (``scipy.special.ndtri``,
    ``exp(sigma ndtri(u))``, ``u``). The same floating-point operations, so the same values
    to the bit (``tests/unit/test_study_sampling.py``), without ``ppf``'s argument checks
    (60 us a call, two per sample of a two-key study). None otherwise: ``ppf`` decides."""
    from scipy.special import ndtri

    if not (u.size and np.all((u > 0.0) & (u < 1.0))):
        return None
    if distribution == "normal":
        loc, scale, shape_ok = p["mean"], p["std"], True
    elif distribution == "lognormal":
        loc, scale, shape_ok = 0.0, p["median"], p["sigma"] > 0.0
    elif distribution == "uniform":
        loc, scale, shape_ok = p["low"], p["high"] - p["low"], True
    else:
        return None
    if not (shape_ok and np.isfinite(scale) and scale > 0.0 and np.isfinite(loc)):
        return None
    if distribution == "normal":
        standard = ndtri(u)
    elif distribution == "lognormal":
        standard = np.exp(p["sigma"] * ndtri(u))
    else:
        standard = u
    return np.asarray(standard * scale + loc, dtype=float)


@dataclass(frozen=True)
class GridAxis:
    """One axis of a parameter map: ``key`` takes each of ``values`` (or factors)."""

    key: str
    values: tuple[float, ...]
    applies: str = "value"


@dataclass(frozen=True)
class Design:
    """What to sample: Monte Carlo ``parameters`` or a ``grid`` of one or two axes.

    Attributes
    ----------
    samples : int
        Number of samples (for a grid: the product of the axis lengths).
    seed : int
        Monte Carlo seed (unused by a grid).
    parameters : tuple of Parameter
    grid : tuple of GridAxis
        Sample ``i`` of a grid is the C-order (last key fastest) point ``i``.
    """

    samples: int
    seed: int
    parameters: tuple[Parameter, ...] = ()
    grid: tuple[GridAxis, ...] = ()

    @property
    def keys(self) -> tuple[str, ...]:
        """The varied keys, in the order of the sample values."""
        return tuple(p.key for p in self.parameters) + tuple(a.key for a in self.grid)

    @property
    def applies(self) -> tuple[str, ...]:
        """``"value"`` or ``"factor"`` per key."""
        return tuple(p.applies for p in self.parameters) + tuple(a.applies for a in self.grid)


def sample_uniforms(seed: int, index: int, count: int) -> FloatArray:
    """``count`` uniforms in (0, 1) of sample ``index``: a pure function of its arguments."""
    sequence = np.random.SeedSequence(seed, spawn_key=(index,))
    u = np.random.default_rng(sequence).random(count)
    return np.clip(u, _TINY, 1.0 - _TINY)


def sample_values(design: Design, index: int) -> tuple[float, ...]:
    """The values (or factors) of sample ``index``, one per key of ``design.keys``."""
    if not 0 <= index < design.samples:
        raise IndexError(f"sample {index} is outside 0..{design.samples - 1}")
    if design.grid:
        shape = tuple(len(a.values) for a in design.grid)
        point = np.unravel_index(index, shape)
        return tuple(float(a.values[int(k)]) for a, k in zip(design.grid, point, strict=True))
    u = sample_uniforms(design.seed, index, len(design.parameters))
    return tuple(float(p.quantile(u[k : k + 1])[0]) for k, p in enumerate(design.parameters))


__all__ = ["Design", "GridAxis", "Parameter", "sample_uniforms", "sample_values"]

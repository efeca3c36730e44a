"""Loads and responses input as the numerical core sees it: frozen SI data, validated by the
case (``case/response.py`` and ``[structure] bending_capacity``).

Stations ``s`` are metres aft of the nose tip; moments in N m, velocities in m/s, times in s.
See docs/loads.md.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

#: Loads stations along the body when the case gives none (docs/loads.md).
DEFAULT_LOAD_STATIONS = 41

#: The gust shapes of ``[[response.gust]] kind``.
GUST_KINDS: tuple[str, ...] = ("one-minus-cosine", "step")

#: The command shapes of ``[[response.command]] kind``.
COMMAND_KINDS: tuple[str, ...] = ("step", "doublet")

#: The turbulence spectra of ``[response.turbulence] model`` (MIL-HDBK-1797 forms).
TURBULENCE_MODELS: tuple[str, ...] = ("dryden", "von_karman")


@dataclass(frozen=True)
class BendingCapacity:
    """The allowable bending moment along the body, linear between stations.

    Attributes
    ----------
    station : ndarray
        Increasing stations, m (the structure's table stations).
    moment : ndarray
        Allowable bending moment magnitude, N m, the same in either sense (positive).
    """

    station: NDArray[np.float64]
    moment: NDArray[np.float64]

    def at(self, station: NDArray[np.float64]) -> NDArray[np.float64]:
        """Allowable moment (N m) at ``station`` (m), linear in the table."""
        return np.interp(np.asarray(station, dtype=float), self.station, self.moment)


@dataclass(frozen=True)
class Gust:
    """A discrete gust normal to the body axis, in the pitch plane.

    Attributes
    ----------
    kind : str
        ``"one-minus-cosine"``: ``w = V/2 (1 - cos(pi x / H))`` for ``0 <= x <= 2 H`` (it
        rises over ``H`` and falls over ``H``); ``"step"``: ``w = V`` for ``x >= 0``, with
        ``x`` the distance flown into the gust (m).
    velocity : float
        Peak gust velocity ``V``, m/s, positive when it raises the angle of attack (air
        moving up against a vehicle flying level; the gust's incidence is ``w / u``).
    gradient_length : float
        ``H``, m (unused by a step).
    start : float
        Time at which the gust front reaches the nose tip, s.
    penetration : bool
        True: the front travels along the body at the flight speed (station ``s`` meets it
        ``(s - s_0) / u`` later); False: the whole body meets it at once.
    """

    kind: str
    velocity: float
    gradient_length: float = 0.0
    start: float = 0.0
    penetration: bool = True


@dataclass(frozen=True)
class Command:
    """A step or doublet of one channel's loop reference ``e`` (rad/s of sensed rate).

    ``doublet``: ``+amplitude`` from ``start`` for ``width`` seconds, then ``-amplitude`` for
    ``width`` seconds, then zero.
    """

    channel: str
    kind: str
    amplitude: float
    start: float = 0.0
    width: float = 0.0


@dataclass(frozen=True)
class Turbulence:
    """Continuous turbulence normal to the body, in the pitch plane (docs/loads.md).

    Attributes
    ----------
    model : str
        ``"dryden"`` or ``"von_karman"``: the vertical-gust spectra of MIL-HDBK-1797.
    intensity : float
        ``sigma_w``, m/s rms.
    scale_length : float
        ``L_w``, m.
    penetration : bool
        True: each station meets the turbulence ``(s - s_0) / u`` after the nose (exact in
        the frequency domain, a phase); False: uniform over the body.
    bending_moment_level : float or None
        N m: a level whose expected exceedance rate is reported at every station.
    """

    model: str
    intensity: float
    scale_length: float
    penetration: bool = True
    bending_moment_level: float | None = None


@dataclass(frozen=True)
class WindProfile:
    """``[response.wind]``: the wind along the trajectory, across the flight path in the
    pitch plane (docs/loads.md, "Wind along the trajectory").

    Attributes
    ----------
    altitude : ndarray
        Strictly increasing altitudes, m above sea level (the trajectory's altitude).
    speed : ndarray
        Horizontal wind speed at each altitude, m/s, signed: positive raises the angle of
        attack (as a gust's ``velocity``); linear between altitudes.
    gust : bool
        True: the case's ``[[response.gust]]`` events also act at the point of largest
        ``qbar alpha_w``, on top of the wind's quasi-steady loads.
    rigid : bool
        True: rigid-body loads (no static aeroelastic deformation).
    trim : bool
        True: the pitch surfaces take the deflection that balances the pitch moment (no
        pitch acceleration); False: undeflected.
    flight_path : str
        ``"vertical"``: the whole wind is normal to the flight path; ``"trajectory"``: the
        flight path angle from the trajectory, ``sin gamma = (dh/dt) / V``.
    source : str
        Where the profile came from (``"[response.wind]"`` or the file), for messages.
    """

    altitude: NDArray[np.float64]
    speed: NDArray[np.float64]
    gust: bool = False
    rigid: bool = False
    trim: bool = False
    flight_path: str = "vertical"
    source: str = "[response.wind]"


@dataclass(frozen=True)
class ResponseSpec:
    """``[response]``: where loads are reported and what the time responses do.

    Attributes
    ----------
    stations : ndarray or None
        Loads stations, m; None: ``station_count`` evenly spaced from nose to tail.
    station_count : int
    dynamic_pressure : float or None
        Pa; None: the operating one (``[requirements]``, else the flight's).
    duration : float or None
        s; None: chosen from the inputs (docs/loads.md).
    time_step : float or None
        s; None: automatic from the highest retained mode.
    gusts, commands : tuple
    turbulence : Turbulence or None
    wind : WindProfile or None
        The wind along the trajectory (the q-alpha loads).
    """

    stations: NDArray[np.float64] | None = None
    station_count: int = DEFAULT_LOAD_STATIONS
    dynamic_pressure: float | None = None
    duration: float | None = None
    time_step: float | None = None
    gusts: tuple[Gust, ...] = ()
    commands: tuple[Command, ...] = ()
    turbulence: Turbulence | None = None
    wind: WindProfile | None = None


__all__ = [
    "COMMAND_KINDS",
    "DEFAULT_LOAD_STATIONS",
    "GUST_KINDS",
    "TURBULENCE_MODELS",
    "BendingCapacity",
    "Command",
    "Gust",
    "ResponseSpec",
    "Turbulence",
    "WindProfile",
]

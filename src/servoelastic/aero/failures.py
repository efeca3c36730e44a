"""Messages for an aerodynamic part that cannot be computed: which fin set or body, why.

The panel theory and the interference factors raise plain ``ValueError`` about their own
variables (``tau``, ``beta``); the user wrote a fin set's span, chords and offsets. These
helpers re-state the failure in the case's terms (``aerodynamics.fin_set[0].span = 0.0001
m: ...``), with plain numbers (``:g``) and units, so the CLI prints one field-named line.
"""

from __future__ import annotations

import math
from dataclasses import fields, is_dataclass

from servoelastic.vehicle import FinSet

#: A span below this fraction of the root chord or body radius is lost in their rounding.
_NEGLIGIBLE = 1.0e-12


def fin_set_failure(
    index: int, fin: FinSet, mach: float, body_radius: float, exc: BaseException
) -> ValueError:
    """The error for fin set ``index`` failing with ``exc`` at ``mach`` (radius in m)."""
    path = f"aerodynamics.fin_set[{index}]"
    label = f"fin set {fin.name!r}" if fin.name else "the fin set"
    text = " ".join(str(exc).split()) or type(exc).__name__
    # a span lost in rounding against the chord or the body radius: the panel theory
    # divides by it, and r/(r + span) rounds to 1 in the interference factors ("tau")
    if "tau" in text or fin.span < _NEGLIGIBLE * max(fin.root_chord, body_radius):
        return ValueError(
            f"{path}.span = {fin.span:g} m: negligible against the root chord "
            f"{fin.root_chord:g} m and the body radius {body_radius:g} m at the root of "
            f"{label} ({text}); check the span (m)"
        )
    if "forward-swept" in text:
        return ValueError(
            f"{path}.tip_leading_edge_offset = {fin.tip_leading_edge_offset:g} m: {label} "
            f"has a forward-swept leading edge that is subsonic at Mach {mach:g} ({text}); "
            "sweep the leading edge aft (offset >= 0 m) or give lift_slope (per rad)"
        )
    return ValueError(
        f"{path}: {label} (span {fin.span:g} m, root chord {fin.root_chord:g} m, tip chord "
        f"{fin.tip_chord:g} m, {fin.panels} panels) could not be computed at Mach {mach:g}: "
        f"{text}"
    )


def check_fin_set(index: int, fin: FinSet, mach: float, contribution: object) -> None:
    """Raise ``ValueError`` naming fin set ``index`` if a number of its ``contribution``
    (a dataclass of dataclasses) is NaN or infinite."""
    for name, value in _floats(contribution, ""):
        if not math.isfinite(value):
            label = f"fin set {fin.name!r}" if fin.name else "the fin set"
            raise ValueError(
                f"aerodynamics.fin_set[{index}]: {label}'s {name.lstrip('.')} came out "
                f"{value:g} at Mach {mach:g} (span {fin.span:g} m, root chord "
                f"{fin.root_chord:g} m); check its geometry (m) and flight.mach"
            )


def _floats(value: object, name: str) -> list[tuple[str, float]]:
    if isinstance(value, float):
        return [(name, value)]
    if is_dataclass(value) and not isinstance(value, type):
        found: list[tuple[str, float]] = []
        for item in fields(value):
            found.extend(_floats(getattr(value, item.name), f"{name}.{item.name}"))
        return found
    if isinstance(value, tuple):
        return [pair for item in value for pair in _floats(item, name)]
    return []


__all__ = ["check_fin_set", "fin_set_failure"]

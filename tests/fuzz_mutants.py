"""What the fuzz test (tests/property/test_fuzz_cases.py) and the exhaustive sweep
(benchmarks/fuzz_corpus.py) mutate: the bundled example on a coarse run, and every path
into it. Each keeps its own mutation kinds (the test draws them, the sweep enumerates the
applicable ones)."""

from __future__ import annotations

import copy
import tomllib
from importlib import resources
from typing import Any

EXAMPLE: dict[str, Any] = tomllib.loads(
    resources.files("servoelastic").joinpath("cases/example.toml").read_text()
)

#: Keeps each mutant cheap: fewer modes, a short sweep, a 3-gain study and a 2-Mach
#: envelope (``run`` uses them all; the other commands only the margins' naming path).
CHEAP: dict[str, Any] = {
    "bending_modes": 3,
    "torsion_modes": 1,
    "dynamic_pressure": {"start": 0.0, "stop": 1.0e5, "points": 11},
    "gain_sweep": {"channel": "pitch", "start": 0.01, "stop": 0.06, "points": 3},
    "envelope": {"mach": {"start": 2.0, "stop": 5.0, "points": 2}},
}

#: Edits of a whole array.
ARRAY_EDITS = ("drop", "repeat", "shift", "reverse", "empty", "long")


def base_case() -> dict[str, Any]:
    """A fresh copy of the bundled example on the coarse settings of :data:`CHEAP`."""
    case = copy.deepcopy(EXAMPLE)
    case["analysis"].update(copy.deepcopy(CHEAP))
    return case


def leaves(node: Any, path: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every path to a key, a table, an array or an array entry."""
    out: list[tuple[Any, ...]] = [path] if path else []
    if isinstance(node, dict):
        for key, value in node.items():
            out.extend(leaves(value, (*path, key)))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            out.extend(leaves(value, (*path, i)))
    return out

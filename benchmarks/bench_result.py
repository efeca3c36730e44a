"""The one machine-readable line each benchmark prints for ``run_all.py``'s table.

``emit("run_cpu_ratio", 4.9, "x reference", 3.0)`` prints

    BENCHMARK-RESULT {"name": "run_cpu_ratio", "value": 4.9, "unit": "x reference", ...}

``goal`` is the largest value that meets it (every goal of the benchmarks is an upper
bound); ``None`` for a figure without one. :func:`cpu` is the best-of-N CPU time the
benchmarks share. Nothing here asserts a time.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable

PREFIX = "BENCHMARK-RESULT "


def emit(name: str, value: float, unit: str, goal: float | None, what: str = "") -> str:
    """Print (and return) the result line of one figure."""
    record = {
        "name": name,
        "value": None if not math.isfinite(value) else float(value),
        "unit": unit,
        "goal": goal,
        "what": what,
    }
    line = PREFIX + json.dumps(record)
    print(line, flush=True)
    return line


def cpu(fn: Callable[[], object], repeats: int) -> float:
    """Best CPU time (s) of one call of ``fn`` over ``repeats`` calls."""
    best = float("inf")
    for _ in range(repeats):
        start = time.process_time()
        fn()
        best = min(best, time.process_time() - start)
    return best

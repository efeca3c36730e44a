"""The files ``servoelastic run`` writes on two source trees, compared.

Not a benchmark: ``python benchmarks/compare_outputs.py SRC_A SRC_B [--run-args="..."]``
runs ``python -m servoelastic run --out DIR --quiet [ARGS]`` with ``PYTHONPATH`` on each
tree's ``src`` (make the parent's with ``git archive COMMIT src | tar -x -C DIR``) and
prints, per file of the output directory, whether the two are the same bytes; for
``results.json`` the values that differ: how many numbers, the largest relative difference
and where, and every other difference (keys, lengths, strings, booleans) by its path.
"""

from __future__ import annotations

import argparse
import json
import os
import shlex
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any


def run(src: str, out: Path, args: list[str]) -> None:
    env = {**os.environ, "PYTHONPATH": src}
    command = [sys.executable, "-m", "servoelastic", "run", "--out", str(out), "--quiet", *args]
    subprocess.run(command, env=env, check=True, stdout=subprocess.DEVNULL)


def differences(a: Any, b: Any, path: str = "") -> list[tuple[str, float | None]]:
    """``(path, relative difference)`` of each number that differs, ``(path, None)`` for
    any other difference."""
    if isinstance(a, dict) and isinstance(b, dict):
        if set(a) != set(b):
            return [(f"{path} (keys)", None)]
        return [d for k in a for d in differences(a[k], b[k], f"{path}.{k}")]
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [(f"{path} (length)", None)]
        pairs = enumerate(zip(a, b, strict=True))
        return [d for i, (x, y) in pairs for d in differences(x, y, f"{path}[{i}]")]
    numbers = (int, float)
    if isinstance(a, numbers) and isinstance(b, numbers) and not isinstance(a, bool):
        if a == b:
            return []
        return [(path, abs(a - b) / max(abs(a), abs(b)))]
    return [] if a == b else [(path, None)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("src_a")
    parser.add_argument("src_b")
    parser.add_argument("--run-args", default="", help="more arguments of `servoelastic run`")
    args = parser.parse_args()
    extra = shlex.split(args.run_args)
    with tempfile.TemporaryDirectory() as tmp:
        a, b = Path(tmp) / "a", Path(tmp) / "b"
        run(args.src_a, a, extra)
        run(args.src_b, b, extra)
        names = sorted({p.name for p in a.iterdir()} | {p.name for p in b.iterdir()})
        print(f"servoelastic run {' '.join(extra)}: {len(names)} files")
        for name in names:
            fa, fb = a / name, b / name
            if not (fa.exists() and fb.exists()):
                print(f"  {name}: only in {'A' if fa.exists() else 'B'}")
                continue
            if fa.read_bytes() == fb.read_bytes():
                print(f"  {name}: the same bytes")
                continue
            if name != "results.json":
                print(f"  {name}: differs")
                continue
            found = differences(json.loads(fa.read_text()), json.loads(fb.read_text()))
            numeric = [(p, r) for p, r in found if r is not None]
            other = [p for p, r in found if r is None]
            largest = max(numeric, key=lambda item: item[1], default=None)
            print(f"  {name}: {len(numeric)} numbers differ", end="")
            if largest is not None:
                print(f", the largest by {largest[1]:.2g} relative ({largest[0]})", end="")
            print(f"; {len(other)} other differences{': ' if other else ''}{', '.join(other)}")


if __name__ == "__main__":
    main()

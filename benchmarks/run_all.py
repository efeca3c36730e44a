"""Run every benchmark in this folder, one after the other: ``python benchmarks/run_all.py``.

Each prints its own figures and ratios; nothing here asserts a time.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
BENCHMARKS = (
    ["bench_run.py", "--repeats", "1"],
    ["bench_figures.py", "--repeats", "1"],
    ["bench_stages.py", "--repeats", "1"],
    ["bench_exact.py", "--repeats", "1"],
    ["bench_sweep.py", "--repeats", "1"],
    ["bench_margin_names.py", "--repeats", "1"],
    ["bench_envelope.py"],
    ["bench_trajectory.py", "--points", "100"],
    ["bench_study.py", "--repeats", "1", "--samples", "16"],
    ["bench_memory.py"],
)


def main() -> int:
    status = 0
    for script, *args in BENCHMARKS:
        print(f"== {script} {' '.join(args)}", flush=True)
        status |= subprocess.run([sys.executable, str(HERE / script), *args]).returncode
    return status


if __name__ == "__main__":
    sys.exit(main())

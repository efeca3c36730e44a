"""The rows of the marginal study of ``bench_study.py``, to compare two trees.

Not a benchmark: ``python benchmarks/study_rows.py OUT.pkl [--samples N]`` writes the rows of
the study of the bundled example that ``bench_study.marginal`` times (the pitch gain and the
bending stiffness sampled) with the ``servoelastic`` on ``PYTHONPATH``; run it on two trees
and ``python benchmarks/study_rows.py --compare A.pkl B.pkl`` prints which columns differ
and their largest relative difference.
"""

from __future__ import annotations

import argparse
import math
import pickle
import tempfile
from pathlib import Path


def rows(samples: int) -> list[dict]:
    from bench_study import STUDY
    from servoelastic.case.load import bundled_case_path
    from servoelastic.study.evaluate import evaluate_chunk
    from servoelastic.study.run import prepare_study

    with tempfile.TemporaryDirectory() as tmp:
        case = Path(tmp) / "bench.toml"
        case.write_text(bundled_case_path().read_text() + STUDY)
        spec = prepare_study(case, [], samples=samples)
    return [row for chunk in range(spec.chunks) for row in evaluate_chunk(spec, chunk)[1]]


def compare(a: list[dict], b: list[dict]) -> None:
    worst: dict[str, float] = {}
    for x, y in zip(a, b, strict=True):
        for key in x:
            u, v = x[key], y[key]
            if u == v or (isinstance(u, float) and isinstance(v, float) and math.isnan(u + v)):
                continue
            if isinstance(u, float) and isinstance(v, float):
                worst[key] = max(worst.get(key, 0.0), abs(u - v) / abs(u))
            else:
                worst[key] = math.inf
    print(f"{len(a)} rows; every other column equal to the bit")
    for key, value in sorted(worst.items()):
        print(f"  {key}: largest relative difference {value:.2g}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?")
    parser.add_argument("--samples", type=int, default=60)
    parser.add_argument("--compare", nargs=2, metavar=("A", "B"))
    args = parser.parse_args()
    if args.compare:
        a, b = (pickle.loads(Path(p).read_bytes()) for p in args.compare)
        compare(a, b)
        return
    Path(args.out).write_bytes(pickle.dumps(rows(args.samples)))


if __name__ == "__main__":
    main()

"""Run every benchmark in this folder and print each figure against its goal in one table.

``python benchmarks/run_all.py`` runs the benchmarks one after the other (their own output
streamed as it comes), then prints one Markdown table of every ``BENCHMARK-RESULT`` line
they printed (``bench_result.emit``): the benchmark, the figure, its value and unit, the
goal (an upper bound) and whether it is met.

- ``--only bench_run.py bench_study.py``: those benchmarks only;
- ``--save FILE``: also write the benchmarks' whole output to ``FILE``;
- ``--from FILE``: build the table from a saved output instead of running anything;
- ``--readme [PATH]``: write the table into the README (default: the project's) between
  the lines :data:`START` and :data:`END`, leaving the rest of the file as it is.

Nothing here asserts a time. The figures are ratios measured within one run where the
benchmark says so; absolute times vary with the machine's load.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

from bench_result import PREFIX

HERE = Path(__file__).resolve().parent
README = HERE.parent / "README.md"
START = "<!-- benchmarks:start (python benchmarks/run_all.py --readme) -->"
END = "<!-- benchmarks:end -->"
#: The header line printed before each benchmark's output: ``== bench_run.py --repeats 1``.
HEADER = "== "
BENCHMARKS = (
    ["bench_run.py", "--repeats", "1"],
    ["bench_figures.py", "--repeats", "1"],
    ["bench_stages.py", "--repeats", "1"],
    ["bench_exact.py", "--repeats", "1"],
    ["bench_sweep.py", "--repeats", "1"],
    ["bench_margin_names.py", "--repeats", "1"],
    ["bench_envelope.py"],
    ["bench_trajectory.py", "--points", "100"],
    ["bench_wind.py", "--points", "200"],
    ["bench_study.py", "--repeats", "3", "--samples", "16"],
    ["bench_memory.py"],
    ["bench_fins.py", "--modes", "8", "--repeats", "1"],
)


def parse_results(text: str) -> list[dict[str, object]]:
    """Every ``BENCHMARK-RESULT`` record in the output ``text``, in order, each with the
    ``benchmark`` (script) whose ``== script ...`` header it follows ("" before any).

    Raises
    ------
    ValueError
        For a result line that is not a JSON object with a ``name``, naming its line number.
    """
    records: list[dict[str, object]] = []
    benchmark = ""
    for number, line in enumerate(text.splitlines(), start=1):
        if line.startswith(HEADER):
            benchmark = line[len(HEADER) :].split(" ", 1)[0]
        elif line.startswith(PREFIX):
            try:
                record = json.loads(line[len(PREFIX) :])
            except json.JSONDecodeError as exc:
                raise ValueError(f"line {number}: result is not JSON: {exc.msg}") from None
            if not isinstance(record, dict) or "name" not in record:
                raise ValueError(f"line {number}: result has no name: {line!r}")
            records.append({"benchmark": benchmark, **record})
    return records


def _number(value: object) -> str:
    if not isinstance(value, (int, float)):
        return "–"
    return f"{value:.3g}" if abs(value) < 1000 else f"{value:.0f}"


def verdict(record: dict[str, object]) -> str:
    """``yes``/``no`` (value at most the goal), ``–`` without a goal or a value."""
    value, goal = record.get("value"), record.get("goal")
    if not isinstance(value, (int, float)) or not isinstance(goal, (int, float)):
        return "–"
    return "yes" if value <= goal else "no"


def results_table(records: list[dict[str, object]]) -> str:
    """The Markdown table of ``records`` (benchmark, figure, value, goal, met), one row each,
    in their order."""
    lines = [
        "| benchmark | figure | value | goal | met |",
        "|---|---|---|---|---|",
    ]
    for r in records:
        unit = str(r.get("unit", ""))
        what = str(r.get("what") or r["name"])
        goal = r.get("goal")
        shown_goal = "–" if goal is None else f"<= {_number(goal)} {unit}"
        lines.append(
            f"| `{r['benchmark']}` | {what} (`{r['name']}`) | {_number(r.get('value'))} {unit} "
            f"| {shown_goal} | {verdict(r)} |"
        )
    return "\n".join(lines)


def replace_between(text: str, block: str, start: str = START, end: str = END) -> str:
    """``text`` with the lines between the marker lines ``start`` and ``end`` replaced by
    ``block`` (the markers kept).

    Raises
    ------
    ValueError
        When either marker is missing, appears twice, or ``end`` comes first.
    """
    lines = text.splitlines(keepends=True)
    starts = [i for i, line in enumerate(lines) if line.strip() == start]
    ends = [i for i, line in enumerate(lines) if line.strip() == end]
    if len(starts) != 1 or len(ends) != 1 or ends[0] < starts[0]:
        raise ValueError(
            f"the markers {start!r} and {end!r} must each appear once, in that order "
            f"(found {len(starts)} and {len(ends)})"
        )
    body = block if block.endswith("\n") else block + "\n"
    return "".join([*lines[: starts[0] + 1], body, *lines[ends[0] :]])


def run_benchmarks(selected: list[list[str]]) -> tuple[str, int]:
    """Run ``selected`` (script and arguments) one after the other, streaming their output;
    return the whole output (with a header line before each) and the OR of their statuses."""
    out: list[str] = []
    status = 0
    for script, *args in selected:
        header = f"{HEADER}{script} {' '.join(args)}".rstrip()
        print(header, flush=True)
        out.append(header + "\n")
        with subprocess.Popen(
            [sys.executable, str(HERE / script), *args], stdout=subprocess.PIPE, text=True
        ) as child:
            assert child.stdout is not None
            for line in child.stdout:
                print(line, end="", flush=True)
                out.append(line)
        status |= child.returncode
    return "".join(out), status


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="+", metavar="SCRIPT", help="run these benchmarks only")
    parser.add_argument("--save", type=Path, help="also write the whole output to this file")
    parser.add_argument("--from", dest="source", type=Path, help="table from a saved output")
    parser.add_argument("--readme", nargs="?", const=README, type=Path, help="update a README")
    args = parser.parse_args(argv)
    status = 0
    if args.source is not None:
        text = args.source.read_text()
    else:
        selected = [b for b in BENCHMARKS if args.only is None or b[0] in args.only]
        unknown = set(args.only or ()) - {b[0] for b in BENCHMARKS}
        if unknown:
            parser.error(f"--only: no benchmark {', '.join(sorted(unknown))}")
        text, status = run_benchmarks(selected)
    if args.save is not None:
        args.save.write_text(text)
    try:
        table = results_table(parse_results(text))
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print()
    print(table)
    if args.readme is not None:
        try:
            updated = replace_between(args.readme.read_text(), table)
        except ValueError as exc:
            print(f"error: {args.readme}: {exc}", file=sys.stderr)
            return 2
        args.readme.write_text(updated)
        print(f"wrote the table into {args.readme}")
    return status


if __name__ == "__main__":
    sys.exit(main())

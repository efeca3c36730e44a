"""The exhaustive single-mutation sweep of issue 17: every mutant through every command.

Not a test (the suite's Hypothesis fuzz, tests/property/test_fuzz_cases.py, samples the
same mutations within a minute); this script runs ALL of them and prints the count of
each outcome per command:

* ``exit 0``: finite results (the JSON on stdout, ``run``: its results.json);
* ``field-named``: exit 2, every line ``error: <field> = <value>: ...`` or ``error:
  <section>.<field>: ...`` (a dotted or indexed path);
* ``section-named``: exit 2, a line names only a section (``error: structure: ...``);
* ``vague``: exit 2 with a line that names no field;
* ``non-finite``: exit 0 but a NaN or infinity in the results;
* ``traceback``: any other exception or exit status;
* ``timeout``: not finished within ``--timeout`` seconds (the child is killed).

The mutants, from the bundled example on a coarse run (3 bending modes, 1 torsion mode,
11 dynamic pressures, 3 gains, a 2-Mach envelope, as the fuzz test): each key or array
entry deleted, zeroed, negated, 1e308, 1e-308, NaN, a string, a float where an integer
belongs; each array shortened, repeated, shifted by 1, reversed (unsorted), emptied,
made 40 times longer; and absurd loops (huge gains, 50 lags, a notch, a sensor off the
body). Duplicates (a mutation that changes nothing) are dropped.

Each mutant runs in a forked child (the parent has imported everything once), its
commands one after the other in-process through the CLI runner; a command that hangs is
killed at the timeout (the mutant's later commands count as timeouts too).

Run: ``python benchmarks/fuzz_corpus.py [--jobs 2] [--timeout 60] [--commands run,...]
[--show vague,traceback] [--limit N]``.
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import multiprocessing
import os
import re
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path
from typing import Any

import tomli_w

# the coarse base case and its paths are the fuzz test's (tests/fuzz_mutants.py)
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from fuzz_mutants import ARRAY_EDITS, base_case, leaves

COMMANDS: dict[str, tuple[str, ...]] = {
    "modes": ("--json",),
    "aero": ("--json",),
    "model": ("--json", "--dynamic-pressure", "60000"),
    "margins": ("--json", "-q", "60000", "--frequency-range", "1", "3000"),
    "run": ("--quiet", "--no-plots"),
}

SCALARS: dict[str, Any] = {
    "zero": 0.0,
    "negate": None,
    "huge": 1e308,
    "tiny": 1e-308,
    "nan": math.nan,
    "string": "x",
    "float-for-int": None,
}
ABSURD_LOOPS: list[tuple[str, Any]] = [
    ("gain", 1e6),
    ("gain", -1e308),
    ("compensator", [{"numerator": [1.0], "denominator": [0.001, 1.0]}] * 50),
    (
        "compensator",
        [
            {
                "numerator": [0.0011111111111111111, 0.0, 1.0],
                "denominator": [0.0011111111111111111, 0.05, 1.0],
            }
        ],
    ),
    ("sensor_station", 1e4),
    ("actuator", {"numerator": [1.0], "denominator": [1e-30, 1.0, 0.0]}),
]

#: A field path with its value (``name = 0.0: ...``) or a dotted/indexed path (``a.b: ...``).
_PATH = r"[A-Za-z_\-][\w\-]*(\[\d+\])?(\.[\w\-]+(\[\d+\])?)*"
FIELD = re.compile(rf"^error: ({_PATH} = |[A-Za-z_\-][\w\-]*(\[\d+\])?(\.[\w\-]+(\[\d+\])?)+: )")
#: Only a section named (``structure: the free-free modes could not be computed ...``).
SECTION = re.compile(r"^error: [A-Za-z_\-][\w\-]*: ")
LEAKS = ("np.float64", "Traceback", "array must not contain")


def mutate(case: dict[str, Any], path: tuple[Any, ...], kind: str) -> bool:
    """Apply one mutation in place; False when it does not apply to that value."""
    parent: Any = case
    for key in path[:-1]:
        parent = parent[key]
    key = path[-1]
    old = parent[key]
    number = isinstance(old, int | float) and not isinstance(old, bool)
    if kind == "delete":
        del parent[key]
    elif kind in ARRAY_EDITS:
        if not isinstance(old, list) or not old:
            return False
        if kind == "drop":
            parent[key] = old[:-1]
        elif kind == "repeat":
            parent[key] = [*old, old[-1]]
        elif kind == "shift":
            if not all(isinstance(v, int | float) for v in old):
                return False
            parent[key] = [v + 1.0 for v in old]
        elif kind == "reverse":
            parent[key] = old[::-1]
        elif kind == "empty":
            parent[key] = []
        else:
            parent[key] = old * 40
    elif kind == "negate":
        if not number or old == 0:
            return False
        parent[key] = -old
    elif kind == "float-for-int":
        if not isinstance(old, int) or isinstance(old, bool):
            return False
        parent[key] = float(old)
    elif isinstance(old, dict | list) and kind != "string":
        return False  # a number in place of a table is the "string" (wrong type) kind
    else:
        parent[key] = SCALARS[kind]
    return True


def corpus() -> list[tuple[str, dict[str, Any]]]:
    """Every distinct single mutation of :func:`base_case`, with a label."""
    base = base_case()
    seen = {tomli_w.dumps(base)}
    out: list[tuple[str, dict[str, Any]]] = []
    kinds = ["delete", *SCALARS, *ARRAY_EDITS]
    for path in leaves(base):
        for kind in kinds:
            case = copy.deepcopy(base)
            if not mutate(case, path, kind):
                continue
            text = tomli_w.dumps(case)
            if text not in seen:
                seen.add(text)
                out.append((f"{kind} {'.'.join(map(str, path))}", case))
    for loop in ("pitch", "roll"):
        for key, value in ABSURD_LOOPS:
            case = copy.deepcopy(base)
            case["control"][loop][key] = value
            out.append((f"absurd control.{loop}.{key} = {value!r:.50}", case))
    return out


def _finite(data: Any) -> bool:
    if isinstance(data, dict):
        return all(_finite(v) for v in data.values())
    if isinstance(data, list):
        return all(_finite(v) for v in data)
    return not isinstance(data, float) or math.isfinite(data)


def classify(case: dict[str, Any], command: str) -> tuple[str, str]:
    """Run ``command`` on ``case`` in this process: (outcome, first stderr line)."""
    from typer.testing import CliRunner

    from servoelastic.cli import app as cli

    cli._register()
    with tempfile.TemporaryDirectory() as directory:
        path = Path(directory) / "case.toml"
        path.write_text(tomli_w.dumps(case))
        out = Path(directory) / "out"
        extra = ("--out", str(out)) if command == "run" else ()
        result = CliRunner().invoke(cli.app, [command, str(path), *COMMANDS[command], *extra])
        lines = [line for line in result.stderr.splitlines() if line.strip()]
        first = lines[0] if lines else result.output[-200:]
        if result.exc_info is not None and not isinstance(result.exc_info[1], SystemExit):
            exc = result.exc_info[1]
            return "traceback", f"{type(exc).__name__}: {exc}"[:300]
        if result.exit_code == 0:
            data = (
                json.loads((out / "results.json").read_text())
                if command == "run"
                else json.loads(result.stdout)
            )
            return ("exit 0" if _finite(data) else "non-finite"), ""
        if result.exit_code != 2:
            return "traceback", f"exit {result.exit_code}: {first}"
        if command == "run" and out.exists():
            return "traceback", "exit 2 but the output folder was written"
        errors = [line if line.startswith("error: ") else "error: " + line for line in lines]
        if not errors or any(leak in result.output for leak in LEAKS):
            return "vague", first
        if all(FIELD.match(line) for line in errors):
            return "field-named", first
        if all(FIELD.match(line) or SECTION.match(line) for line in errors):
            return "section-named", first
        return "vague", first


def _child(case: dict[str, Any], commands: list[str], conn: Any) -> None:
    for command in commands:
        try:
            conn.send((command, *classify(case, command)))
        except BaseException as exc:  # a crash of the runner itself is an outcome
            conn.send((command, "traceback", f"{type(exc).__name__}: {exc}"[:300]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--timeout", type=float, default=60.0)
    parser.add_argument("--commands", default=",".join(COMMANDS))
    parser.add_argument("--show", default="vague,non-finite,traceback,timeout")
    parser.add_argument("--limit", type=int, default=0, help="only the first N mutants")
    args = parser.parse_args()
    from threadpoolctl import threadpool_limits

    threadpool_limits(1)
    commands = args.commands.split(",")
    # every lazy import done once here, before the forks (each child then starts warm)
    for command in commands:
        classify(base_case(), command)
    mutants = corpus()
    if args.limit:
        mutants = mutants[: args.limit]
    tasks = list(mutants)
    context = multiprocessing.get_context("fork")
    # per child: process, pipe, start of its current command, label, commands not yet done
    running: list[tuple[Any, Any, list[float], str, list[str]]] = []
    counts: dict[str, Counter[str]] = {c: Counter() for c in commands}
    shown: list[str] = []
    show = set(args.show.split(","))
    start = time.perf_counter()

    def record(command: str, label: str, outcome: str, detail: str) -> None:
        counts[command][outcome] += 1
        if outcome in show:
            shown.append(f"{outcome:13s} {command:8s} {label}: {detail}")

    while tasks or running:
        while tasks and len(running) < args.jobs:
            label, case = tasks.pop(0)
            receive, send = context.Pipe(duplex=False)
            process = context.Process(target=_child, args=(case, commands, send))
            process.start()
            send.close()
            running.append((process, receive, [time.perf_counter()], label, list(commands)))
        time.sleep(0.002)
        for item in list(running):
            process, receive, began, label, left = item
            while left and receive.poll():
                command, outcome, detail = receive.recv()
                left.remove(command)
                began[0] = time.perf_counter()
                record(command, label, outcome, detail)
            if left and not process.is_alive() and not receive.poll():
                for command in left:
                    record(command, label, "traceback", f"child died ({process.exitcode})")
                left.clear()
            elif left and time.perf_counter() - began[0] > args.timeout:
                process.kill()
                record(left[0], label, "timeout", f"more than {args.timeout:g} s")
                for command in left[1:]:
                    record(command, label, "timeout", "not run (an earlier command hung)")
                left.clear()
            if not left:
                process.join()
                receive.close()
                running.remove(item)
    elapsed = time.perf_counter() - start
    for line in shown:
        print(line)
    kinds = ["exit 0", "field-named", "section-named", "vague", "non-finite", "traceback"]
    kinds.append("timeout")
    print(
        f"\n{len(mutants)} mutants x {len(commands)} commands in {elapsed:.0f} s "
        f"(load average {os.getloadavg()[0]:.1f}, {args.jobs} jobs)"
    )
    print(f"{'command':10s}" + "".join(f"{k:>15s}" for k in kinds))
    for command in commands:
        print(f"{command:10s}" + "".join(f"{counts[command][k]:15d}" for k in kinds))
    total = sum((counts[c] for c in commands), Counter())
    print(f"{'all':10s}" + "".join(f"{total[k]:15d}" for k in kinds))


if __name__ == "__main__":
    main()

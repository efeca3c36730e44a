"""Audit: single-line mutants of source files, and which of them the given tests miss.

Not a benchmark and not a test: a development tool for the suite's "which test fails if I
flip this sign or drop this factor?". Each mutant changes one node of a module's syntax
tree:

- an arithmetic operator swapped (``+`` and ``-``, ``*`` and ``/``, ``**`` to ``*``);
- a unary minus dropped;
- a comparison's bound moved (``<`` and ``<=``, ``>`` and ``>=``);
- a float constant other than 0 and 1 doubled (a dropped or doubled factor).

The source and the tests are copied to a temporary directory (the working tree is never
written); each mutant is written there (``ast.unparse`` of the mutated tree) and the tests
are run on it with ``pytest -x`` (the copy's ``src`` first on the path). A mutant is
*killed* when some test fails, *survived* when all pass. A survivor is a missing test, or
an equivalent mutant (a bound that no input reaches exactly, a dead field, a tolerance):
read each one.

Run: ``python benchmarks/code_mutants.py FILE [FILE ...] --tests TEST [TEST ...]
[--workers N] [--out results.jsonl] [--timeout S]`` with FILE relative to
``src/servoelastic`` (e.g. ``fins/aero.py``) and TEST paths relative to the repository; a
mutant whose tests run past ``S`` seconds (300 by default) is killed: a loop it made
endless. Prints one line per mutant
and the survivors at the end. docs/fins.md ("Single-line bugs") quotes a run of it.
"""

from __future__ import annotations

import argparse
import ast
import json
import os
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

OPS: dict[type, type] = {
    ast.Add: ast.Sub,
    ast.Sub: ast.Add,
    ast.Mult: ast.Div,
    ast.Div: ast.Mult,
    ast.Pow: ast.Mult,
}
BOUNDS: dict[type, type] = {ast.Lt: ast.LtE, ast.LtE: ast.Lt, ast.Gt: ast.GtE, ast.GtE: ast.Gt}


def sites(tree: ast.AST) -> list[tuple[int, str]]:
    """``(index in ast.walk order, kind)`` of every node a mutant changes."""
    out = []
    for i, node in enumerate(ast.walk(tree)):
        if isinstance(node, ast.BinOp) and type(node.op) in OPS:
            out.append((i, "operator"))
        elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            out.append((i, "minus"))
        elif isinstance(node, ast.Compare) and len(node.ops) == 1 and type(node.ops[0]) in BOUNDS:
            out.append((i, "bound"))
        elif (
            isinstance(node, ast.Constant)
            and isinstance(node.value, float)
            and node.value not in (0.0, 1.0)
        ):
            out.append((i, "factor"))
    return out


def mutant(source: str, index: int, kind: str) -> tuple[str, int, str]:
    """The mutated source, the line of the changed node and what changed."""
    tree = ast.parse(source)
    nodes = list(ast.walk(tree))
    node = nodes[index]
    line = getattr(node, "lineno", 0)
    if isinstance(node, ast.BinOp):
        old = type(node.op).__name__
        node.op = OPS[type(node.op)]()
        what = f"{old} -> {type(node.op).__name__}"
    elif isinstance(node, ast.Compare):
        old = type(node.ops[0]).__name__
        node.ops = [BOUNDS[type(node.ops[0])]()]
        what = f"{old} -> {type(node.ops[0]).__name__}"
    elif isinstance(node, ast.Constant):
        what = f"{node.value!r} -> {2 * node.value!r}"
        node.value = 2 * node.value
    else:  # a unary minus: its operand takes its place in the parent
        assert isinstance(node, ast.UnaryOp)
        for parent in nodes:
            for field, value in ast.iter_fields(parent):
                if value is node:
                    setattr(parent, field, node.operand)
                elif isinstance(value, list):
                    value[:] = [node.operand if v is node else v for v in value]
        what = "unary minus dropped"
    return ast.unparse(tree), line, what


def copy_tree(into: Path) -> None:
    """The package, the tests and the project file, copied to ``into``."""
    shutil.copytree(ROOT / "src", into / "src")
    shutil.copytree(ROOT / "tests", into / "tests")
    shutil.copy(ROOT / "pyproject.toml", into / "pyproject.toml")


def run_file(
    relative: str, tests: list[str], out: Path | None, part: int, parts: int, timeout: float
) -> list:
    """Every ``parts``-th mutant of ``relative`` (from ``part``) on its own copy; a mutant
    whose tests run past ``timeout`` seconds (a loop that no longer ends) is killed too."""
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        copy = Path(tmp)
        copy_tree(copy)
        path = copy / "src" / "servoelastic" / relative
        source = path.read_text()
        env = dict(os.environ, PYTHONPATH=str(copy / "src"), PYTHONDONTWRITEBYTECODE="1")
        for k, (index, kind) in enumerate(sites(ast.parse(source))):
            if k % parts != part:
                continue
            text, line, what = mutant(source, index, kind)
            path.write_text(text)
            try:
                done = subprocess.run(
                    [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *tests],
                    cwd=copy,
                    env=env,
                    capture_output=True,
                    text=True,
                    timeout=timeout,
                )
                status = "killed" if done.returncode != 0 else "survived"
            except subprocess.TimeoutExpired:
                status = "killed (timed out)"
            record = [relative, line, kind, what, status]
            print(f"{relative}:{line} {what}: {status}", flush=True)
            results.append(record)
            if out is not None:
                with out.open("a") as fh:
                    fh.write(json.dumps(record) + "\n")
        path.write_text(source)
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="+", help="relative to src/servoelastic")
    parser.add_argument("--tests", nargs="+", required=True)
    parser.add_argument("--workers", type=int, default=1, help="processes (copies) at once")
    parser.add_argument("--out", type=Path, default=None, help="JSON lines, appended")
    parser.add_argument(
        "--timeout", type=float, default=300.0, help="s per mutant's tests (then killed)"
    )
    args = parser.parse_args()
    jobs = [(f, part) for f in args.files for part in range(args.workers)]
    with ThreadPoolExecutor(args.workers) as pool:
        results = [
            r
            for rs in pool.map(
                lambda job: run_file(
                    job[0], args.tests, args.out, job[1], args.workers, args.timeout
                ),
                jobs,
            )
            for r in rs
        ]
    survivors = [r for r in results if r[4] == "survived"]
    print(f"\n{len(results)} mutants, {len(survivors)} survived:")
    for relative, line, _, what, _ in survivors:
        print(f"  {relative}:{line} {what}")


if __name__ == "__main__":
    main()

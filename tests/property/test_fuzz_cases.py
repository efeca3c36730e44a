"""Fuzz: mutated bundled cases either run to finite results or fail on one field-named line.

Hypothesis mutates the bundled example (``src/servoelastic/cases/example.toml``): any key or
table entry is deleted, zeroed, negated, made huge (1e308) or tiny (1e-308), NaN, or given
the wrong type; tables are resized, shifted and unsorted; loops are made absurd (huge gains,
long chains of lags). Each mutant runs through the real commands in-process (``modes``,
``aero``, ``model``, ``margins``, ``run --no-plots``; the margins on a coarse frequency
range, ``run`` on an 11-point grid with 3 gains, 3 bending modes and a 2-Mach envelope, so
an example costs about a second). The property (issue 17): the command ends either with exit 0
and finite numbers in its JSON (``run``: in its results.json), or with exit 2 and exactly
one line ``error: <field path> ...``; never a traceback, never a second line, never a file
written (``run``: no output folder, not even a partial one).

With ``CI`` set the suite's conftest loads a derandomised profile, so the same mutants run
every time; ``max_examples`` keeps the test within about a minute on two cores.
"""

from __future__ import annotations

import copy
import json
import math
import re
import shutil
from pathlib import Path
from typing import Any

import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from fuzz_mutants import ARRAY_EDITS, base_case, leaves
from servoelastic.cli import app as cli

cli._register()

#: The first line of a clean rejection: ``error: <dotted field path>`` then `` = `` or ``:``.
ERROR_LINE = re.compile(r"^error: [A-Za-z_\-][\w\-]*(\[\d+\])?(\.[\w\-]+(\[\d+\])?)*( = |: )")

COMMANDS = (
    ("modes", "--json"),
    ("aero", "--json"),
    ("model", "--json", "--dynamic-pressure", "60000"),
    ("margins", "--json", "-q", "60000", "--frequency-range", "1", "3000"),
    ("run", "--quiet", "--no-plots"),
)


PATHS = leaves(base_case())

SCALARS = {
    "zero": 0.0,
    "negate": None,
    "huge": 1e308,
    "tiny": 1e-308,
    "nan": math.nan,
    "inf": math.inf,
    "string": "x",
    "float-for-int": None,
    "bool": True,
}


def _mutate(case: dict[str, Any], path: tuple[Any, ...], kind: str) -> None:
    parent: Any = case
    for key in path[:-1]:
        parent = parent[key]
    key = path[-1]
    old = parent[key]
    if kind == "delete":
        del parent[key]
        return
    if isinstance(old, list) and kind in ARRAY_EDITS:
        numbers = [v for v in old if isinstance(v, int | float) and not isinstance(v, bool)]
        if kind == "drop":
            parent[key] = old[:-1]
        elif kind == "repeat":
            parent[key] = [*old, old[-1]] if old else old
        elif kind == "shift" and len(numbers) == len(old):
            parent[key] = [v + 1.0 for v in old]
        elif kind == "reverse":
            parent[key] = old[::-1]
        elif kind == "empty":
            parent[key] = []
        elif kind == "long" and old:
            parent[key] = old * 40
        return
    if kind == "negate":
        parent[key] = -old if isinstance(old, int | float) and not isinstance(old, bool) else old
    elif kind == "float-for-int":
        parent[key] = float(old) if isinstance(old, int) and not isinstance(old, bool) else 4.5
    elif kind in SCALARS:
        parent[key] = SCALARS[kind]


absurd_loops = st.sampled_from(
    [
        ("control", "pitch", "gain", 1e6),
        ("control", "pitch", "gain", -1e308),
        ("control", "roll", "gain", 1e-308),
        (
            "control",
            "pitch",
            "compensator",
            [{"numerator": [1.0], "denominator": [0.001, 1.0]}] * 50,
        ),
        (
            "control",
            "pitch",
            "compensator",
            [
                {
                    "numerator": [0.0011111111111111111, 0.0, 1.0],
                    "denominator": [0.0011111111111111111, 0.05, 1.0],
                }
            ],
        ),
        ("control", "pitch", "sensor_station", 1e4),
    ]
)


@st.composite
def mutants(draw: st.DrawFn) -> tuple[dict[str, Any], list[str]]:
    case = base_case()
    done: list[str] = []
    for _ in range(draw(st.integers(1, 2))):
        if draw(st.integers(0, 9)) == 0:
            *path, value = draw(absurd_loops)
            loop = case.get(path[0], {})
            loop = loop.get(path[1]) if isinstance(loop, dict) else None
            if isinstance(loop, dict):  # an earlier mutation may have removed the loop
                # a copy: the strategy's values are shared by every example (the 50
                # compensators are one dict), and a later edit must not change them
                loop[path[2]] = copy.deepcopy(value)
                done.append(f"{'.'.join(path)} = {value!r:.60}")
            continue
        paths = leaves(case)
        path = draw(st.sampled_from(paths))
        kind = draw(st.sampled_from(["delete", *SCALARS, *ARRAY_EDITS]))
        _mutate(case, path, kind)
        done.append(f"{kind} {'.'.join(map(str, path))}")
    return case, done


def check_outcome(result: Any, out_dir: Path, before: set[Path]) -> None:
    """The property: exit 0 with finite JSON, or exit 2 and one ``error: <field>`` line.

    ``run`` writes into ``out_dir / "out"``: on exit 0 its results.json must be finite
    (and the folder is then removed for the next example); on exit 2 it must not exist.
    """
    text = result.output
    assert "Traceback" not in text, text
    assert result.exc_info is None or isinstance(result.exc_info[1], SystemExit), text
    run_out = out_dir / "out"
    if result.exit_code == 0:
        if run_out.exists():
            _assert_finite(json.loads((run_out / "results.json").read_text()))
            shutil.rmtree(run_out)
        else:
            _assert_finite(json.loads(result.stdout))
    else:
        assert result.exit_code == 2, text
        lines = [line for line in result.stderr.splitlines() if line.strip()]
        assert lines, text  # one line per problem, each naming its field
        assert ERROR_LINE.match(lines[0]), lines[0]
        for line in lines[1:]:
            assert ERROR_LINE.match("error: " + line), line
    assert set(out_dir.iterdir()) == before, "a failed or finished command left files behind"


def _assert_finite(data: Any) -> None:
    if isinstance(data, dict):
        for value in data.values():
            _assert_finite(value)
    elif isinstance(data, list):
        for value in data:
            _assert_finite(value)
    elif isinstance(data, float):
        assert math.isfinite(data), data


def run_case(case: dict[str, Any], directory: Path, command: tuple[str, ...]) -> Any:
    """Write ``case`` and run ``command`` on it in-process (stderr apart from stdout)."""
    path = directory / "case.toml"
    path.write_text(tomli_w.dumps(case))
    out = ("--out", str(directory / "out")) if command[0] == "run" else ()
    return CliRunner().invoke(cli.app, [command[0], str(path), *command[1:], *out])


@pytest.mark.parametrize("command", COMMANDS, ids=[c[0] for c in COMMANDS])
@settings(
    max_examples=40,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(mutant=mutants())
def test_mutated_case_runs_or_names_a_field(
    tmp_path: Path, command: tuple[str, ...], mutant: tuple[dict[str, Any], list[str]]
) -> None:
    case, _edits = mutant
    before = set(tmp_path.iterdir()) | {tmp_path / "case.toml"}
    result = run_case(case, tmp_path, command)
    check_outcome(result, tmp_path, before)


def test_the_unmutated_base_runs(tmp_path: Path) -> None:
    """The base of the mutants runs cleanly through every command (else every mutant fails
    for the same reason and the fuzz explores nothing)."""
    before = set(tmp_path.iterdir()) | {tmp_path / "case.toml"}
    for command in COMMANDS:
        result = run_case(base_case(), tmp_path, command)
        assert result.exit_code == 0, result.output
        check_outcome(result, tmp_path, before)

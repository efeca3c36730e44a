"""The command's process makes its automatic full garbage collections ten times rarer
(:func:`servoelastic.cli.entry.fewer_full_collections`) and freezes what is alive when it
exits out of the interpreter's final collections
(:func:`servoelastic.cli.entry.freeze_at_exit`); that ``main`` does both before the command
table is imported: ``tests/cli/test_cli_blas_threads.py``."""

from __future__ import annotations

import gc
import json
import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from servoelastic.cli.entry import FULL_COLLECTION_EVERY, fewer_full_collections


@pytest.fixture
def thresholds() -> Iterator[tuple[int, int, int]]:
    """The test process's collector thresholds, put back afterwards."""
    saved = gc.get_threshold()
    yield saved
    gc.set_threshold(*saved)


def test_raises_only_the_full_collection_threshold(thresholds: tuple[int, int, int]) -> None:
    gc.set_threshold(700, 10, 10)  # Python's default
    assert fewer_full_collections() is True
    assert gc.get_threshold() == (700, 10, FULL_COLLECTION_EVERY)
    assert FULL_COLLECTION_EVERY == 100


@pytest.mark.parametrize("chosen", [(700, 10, 500), (0, 10, 10), (5000, 20, 100)])
def test_leaves_a_higher_threshold_or_a_disabled_collector_alone(
    thresholds: tuple[int, int, int], chosen: tuple[int, int, int]
) -> None:
    gc.set_threshold(*chosen)
    assert fewer_full_collections() is False
    assert gc.get_threshold() == chosen


#: ``servoelastic run --no-plots --quiet`` through the console entry in a fresh
#: interpreter, counting the automatic full collections (generation 2); ``default``
#: keeps Python's thresholds (the entry's call replaced by a no-op).
CHILD = """
import gc, json, runpy, sys
full = [0]
gc.callbacks.append(lambda phase, info: full.__setitem__(0, full[0] + (
    phase == "stop" and info["generation"] == 2)))
if sys.argv[1] == "default":
    import servoelastic.cli.entry as entry
    entry.fewer_full_collections = lambda: False
sys.argv = ["servoelastic", "run", "--no-plots", "--quiet", "--out", sys.argv[2]]
try:
    runpy.run_module("servoelastic", run_name="__main__")
except SystemExit:
    pass
print(json.dumps(full[0]))
"""


def test_the_bundled_run_makes_no_automatic_full_collection(tmp_path: Path) -> None:
    """The bundled ``run --no-plots`` makes no automatic full collection with the
    command's threshold, and at least one with Python's (so the test can fail). Python's
    own rule, not a timing: it counts collections, which depend on the objects the run
    allocates and keeps."""
    env = dict(os.environ)
    env.setdefault("OPENBLAS_NUM_THREADS", "1")

    def full_collections(mode: str) -> int:
        out = subprocess.run(
            [sys.executable, "-c", CHILD, mode, str(tmp_path / mode)],
            env=env,
            capture_output=True,
            text=True,
            check=True,
        )
        return int(json.loads(out.stdout.strip().splitlines()[-1]))

    assert full_collections("command") == 0
    assert full_collections("default") >= 1


#: The console entry in a fresh interpreter, with a handler registered before it (so it
#: runs after the entry's: :mod:`atexit` runs them last in, first out) that prints how many
#: objects are frozen out of the collector when the interpreter's final collections are
#: about to run, and how often ``gc.freeze`` ran (counted through a wrapper; the entry is
#: called twice, and its registration must be one). ``default`` replaces the entry's
#: registration with a no-op.
EXIT_CHILD = """
import atexit, gc, json, sys
calls = []
real_freeze = gc.freeze
def counted_freeze():
    calls.append(1)
    real_freeze()
gc.freeze = counted_freeze
atexit.register(lambda: print(json.dumps([gc.get_freeze_count(), len(calls)])))
import servoelastic.cli.entry as entry
if sys.argv[1] == "default":
    entry.freeze_at_exit = lambda: None
else:
    entry.freeze_at_exit()  # a second registration below, in main: still one
sys.argv = ["servoelastic", "--version"]
entry.main()
"""


@pytest.mark.parametrize("mode", ["command", "default"])
def test_what_is_alive_at_exit_is_frozen_once(mode: str) -> None:
    """With the entry's registration, everything alive is frozen once when the command's
    process exits (a `--version` start-up alone leaves thousands of objects) and the command's
    output and status are those of the command; without it nothing is frozen (so the test
    can fail)."""
    out = subprocess.run(
        [sys.executable, "-c", EXIT_CHILD, mode], capture_output=True, text=True, check=True
    )
    lines = out.stdout.strip().splitlines()
    assert lines[0].startswith("servoelastic ")  # the version line, flushed before exit
    frozen, calls = json.loads(lines[-1])
    if mode == "command":
        assert calls == 1
        assert frozen > 1000
    else:
        assert (frozen, calls) == (0, 0)

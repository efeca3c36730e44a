"""The command runs its BLAS on one thread unless the user chose a count
(:func:`servoelastic.cli.entry.one_blas_thread_by_default`); ``main`` sets that, and the
collector's thresholds, before the command table is imported."""

from __future__ import annotations

import gc
import json
import os
import subprocess
import sys

import pytest

from servoelastic.cli import entry
from servoelastic.cli.entry import (
    BLAS_THREAD_VARIABLES,
    FULL_COLLECTION_EVERY,
    one_blas_thread_by_default,
)


def test_sets_one_openblas_thread_where_none_is_chosen() -> None:
    environ = {"PATH": "/bin"}
    assert one_blas_thread_by_default(environ) is True
    assert environ == {"PATH": "/bin", "OPENBLAS_NUM_THREADS": "1"}


@pytest.mark.parametrize("name", BLAS_THREAD_VARIABLES)
def test_leaves_a_chosen_count_alone(name: str) -> None:
    environ = {name: "4"}
    assert one_blas_thread_by_default(environ) is False
    assert environ == {name: "4"}


def test_main_sets_it_before_the_command_table_is_imported(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """``main`` prepares the process before the command table is imported: one BLAS
    thread, and the collector's full collections made rarer
    (:func:`servoelastic.cli.entry.fewer_full_collections`, from Python's default), and
    the collector's exit freeze registered (:func:`servoelastic.cli.entry.freeze_at_exit`;
    its effect: ``tests/cli/test_cli_collector.py``)."""
    for name in BLAS_THREAD_VARIABLES:  # set, then removed: restored after the test
        monkeypatch.setenv(name, "0")
        monkeypatch.delenv(name)
    seen: list[tuple[str | None, tuple[int, int, int], int]] = []
    frozen_at_exit: list[bool] = []

    def run_app() -> None:
        seen.append(
            (os.environ.get("OPENBLAS_NUM_THREADS"), gc.get_threshold(), len(frozen_at_exit))
        )
        raise SystemExit(0)

    import servoelastic.cli.app as app

    monkeypatch.setattr(app, "run_app", run_app)
    # the test process keeps its own signal handlers and, afterwards, its thresholds
    monkeypatch.setattr(entry.signals, "install", lambda: None)
    monkeypatch.setattr(entry.signals, "ignore", lambda: None)
    # and no exit freeze of its objects (registered, it would run when pytest exits)
    monkeypatch.setattr(entry, "freeze_at_exit", lambda: frozen_at_exit.append(True))
    saved = gc.get_threshold()
    gc.set_threshold(700, 10, 10)
    try:
        with pytest.raises(SystemExit):
            entry.main()
    finally:
        gc.set_threshold(*saved)
    assert seen == [("1", (700, 10, FULL_COLLECTION_EVERY), 1)]


def test_numpy_and_scipy_pools_load_with_one_thread() -> None:
    """The variable works on the installed libraries: set before numpy's import, every
    OpenBLAS pool (numpy's and scipy's own) has one thread; unset, OpenBLAS starts one per
    CPU (so the test could fail: on a one-CPU machine both are one, and it is skipped)."""
    if (os.cpu_count() or 1) < 2:
        pytest.skip("one CPU: OpenBLAS's default is one thread too")
    code = (
        "import json, sys\n"
        "from servoelastic.cli.entry import one_blas_thread_by_default\n"
        "if sys.argv[1] == 'set': one_blas_thread_by_default()\n"
        "import numpy, scipy.linalg\n"
        "from threadpoolctl import threadpool_info\n"
        "print(json.dumps([p['num_threads'] for p in threadpool_info()"
        " if p['internal_api'] == 'openblas']))\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in BLAS_THREAD_VARIABLES}

    def pools(mode: str) -> list[int]:
        out = subprocess.run(
            [sys.executable, "-c", code, mode], env=env, capture_output=True, text=True, check=True
        )
        return list(json.loads(out.stdout))

    one, default = pools("set"), pools("unset")
    if not default:
        pytest.skip("no OpenBLAS in this numpy/scipy build")
    assert len(one) >= 1 and set(one) == {1}
    assert max(default) > 1


def test_bench_run_unsets_the_same_variables() -> None:
    """``benchmarks/bench_run.py`` writes the names out (it does not import the package it
    measures); they must stay the command's."""
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
    try:
        import bench_run
    finally:
        sys.path.pop(0)
    assert bench_run.BLAS_VARIABLES == BLAS_THREAD_VARIABLES

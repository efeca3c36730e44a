"""Root tables (report/csv.py): long-format roots.csv and the gain-study cube in .npz."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any, cast

import numpy as np
import pytest

from servoelastic.job.pipeline import ChannelRun, RunResult
from servoelastic.model.channel import ChannelModel
from servoelastic.report.csv import ROOTS_COLUMNS, write_roots_csv, write_roots_npz
from servoelastic.stability.analysis import ChannelStability
from servoelastic.stability.gain_study import GainPoint, GainStudy
from servoelastic.stability.sweep import RootSweep
from servoelastic.vehicle import Structure, Vehicle

QBAR = np.array([0.0, 1.0e5, 2.0e5])
# a rigid pair and a real root per grid point, written so the values are not round numbers
ROOTS = np.array(
    [
        [-1.0 / 3.0 + 7.0j, -1.0 / 3.0 - 7.0j, -2.0],
        [-0.1 + 7.5j, -0.1 - 7.5j, -1.0],
        [0.2 + 8.0j, 0.2 - 8.0j, 0.5],
    ]
)
LABELS = ("rigid", "rigid (conj)", "bending-1")


def _run(channel: str, gain_roots: bool) -> ChannelRun:
    model = ChannelModel(
        channel=channel,
        speed=1000.0,
        A0=np.zeros((3, 3)),
        A1=np.zeros((3, 3)),
        state_names=("a", "b", "c"),
        state_labels=("rigid", "rigid", "bending-1"),
    )
    sweep = RootSweep(
        channel=channel,
        gain=0.025,
        dynamic_pressure=QBAR,
        roots=ROOTS,
        branch_labels=LABELS,
        structural=np.zeros(3, dtype=bool),
        zero_tolerance=np.full(QBAR.size, 1e-9),
    )
    study = GainStudy(
        channel,
        QBAR,
        (GainPoint(0.01, None, None, 2.0e5), GainPoint(0.02, 1.5e5, 1.2, 2.0e5)),
        roots=np.stack([ROOTS, ROOTS * 2.0]) if gain_roots else None,
    )
    stability = ChannelStability(channel, sweep, (), None, gain_study=study)
    return ChannelRun(channel=channel, model=model, stability=stability, margins=None)


def _result(gain_roots: bool = False) -> RunResult:
    vehicle = Vehicle(
        name="t",
        structure=Structure(np.array([0.0, 1.0]), np.ones(2), np.ones(2)),
    )
    return RunResult(
        vehicle=vehicle,
        modes=cast(Any, None),
        aero=cast(Any, None),
        dynamic_pressure=QBAR,
        channels={"pitch": _run("pitch", gain_roots), "roll": _run("roll", gain_roots)},
        gain_study_channel="pitch",
    )


def test_roots_csv_is_long_format_and_exact(tmp_path: Path) -> None:
    """Exact: one row per channel x grid point x branch; values round-trip bit for bit
    (written with repr); frequency = |imag|/2pi; damping = -real/|root|."""
    path = tmp_path / "roots.csv"
    write_roots_csv(path, _result())
    with path.open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert tuple(rows[0].keys()) == ROOTS_COLUMNS
    assert len(rows) == 2 * QBAR.size * len(LABELS)
    pitch = [r for r in rows if r["channel"] == "pitch"]
    for k, qbar in enumerate(QBAR):
        for j, label in enumerate(LABELS):
            row = pitch[k * len(LABELS) + j]
            root = ROOTS[k, j]
            assert float(row["dynamic_pressure"]) == qbar
            assert row["branch"] == label
            assert float(row["gain"]) == 0.025
            assert float(row["real"]) == root.real
            assert float(row["imag"]) == root.imag
            assert float(row["frequency_hz"]) == abs(root.imag) / (2 * np.pi)
            assert np.isclose(float(row["damping_ratio"]), -root.real / abs(root), rtol=1e-15)


def test_npz_only_when_roots_kept(tmp_path: Path) -> None:
    """No cube kept -> nothing written; a kept cube round-trips with its gains and grid."""
    assert not write_roots_npz(tmp_path / "none.npz", _result(gain_roots=False))
    assert not (tmp_path / "none.npz").exists()
    path = tmp_path / "roots_all.npz"
    assert write_roots_npz(path, _result(gain_roots=True))
    with np.load(path) as data:
        np.testing.assert_array_equal(data["pitch_roots"][1], ROOTS * 2.0)
        np.testing.assert_array_equal(data["pitch_gains"], [0.01, 0.02])
        np.testing.assert_array_equal(data["pitch_dynamic_pressure"], QBAR)
        assert list(data["roll_branches"]) == list(LABELS)


@pytest.mark.parametrize("rows_per_block", [1, 6])
def test_roots_csv_is_the_same_in_blocks(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, rows_per_block: int
) -> None:
    """Written a block of grid points at a time (three branches: one point a block, or two
    points and a last block of one): the same bytes as in one block."""
    from servoelastic.report import csv as roots_csv

    whole = tmp_path / "whole.csv"
    write_roots_csv(whole, _result())
    monkeypatch.setattr(roots_csv, "ROWS_PER_BLOCK", rows_per_block)
    blocks = tmp_path / "blocks.csv"
    write_roots_csv(blocks, _result())
    assert blocks.read_bytes() == whole.read_bytes()
    assert len(whole.read_text().splitlines()) == 1 + 2 * QBAR.size * len(LABELS)

"""Atomic output directory: all files appear together or not at all (report/writer.py)."""

from __future__ import annotations

from pathlib import Path

import pytest

from servoelastic.case import CaseError
from servoelastic.report.writer import write_atomically


def _fill_two(directory: Path) -> None:
    (directory / "results.json").write_text("{}")
    (directory / "report.md").write_text("# report\n")


def _leftovers(parent: Path) -> list[str]:
    return sorted(p.name for p in parent.iterdir() if p.name.startswith("."))


def test_creates_target_with_every_file(tmp_path: Path) -> None:
    """Exact: the files written by ``fill`` are in the target, no staging dir remains."""
    target = tmp_path / "out" / "case"
    write_atomically(target, _fill_two)
    assert sorted(p.name for p in target.iterdir()) == ["report.md", "results.json"]
    assert _leftovers(target.parent) == []


def test_failure_leaves_nothing(tmp_path: Path) -> None:
    """Exact: a fill that fails half way leaves neither the target nor a staging directory."""
    target = tmp_path / "case"

    def half(directory: Path) -> None:
        (directory / "results.json").write_text("{")
        raise RuntimeError("plotting failed")

    with pytest.raises(RuntimeError, match="plotting failed"):
        write_atomically(target, half)
    assert not target.exists()
    assert _leftovers(tmp_path) == []


def test_failure_keeps_previous_results(tmp_path: Path) -> None:
    """Exact: a failed rerun leaves the previous output directory byte for byte."""
    target = tmp_path / "case"
    write_atomically(target, _fill_two)

    def broken(directory: Path) -> None:
        (directory / "results.json").write_text("new")
        raise ValueError("boom")

    with pytest.raises(ValueError):
        write_atomically(target, broken)
    assert (target / "results.json").read_text() == "{}"
    assert _leftovers(tmp_path) == []


def test_rerun_replaces_previous_output(tmp_path: Path) -> None:
    """Exact: a successful rerun replaces the old files (stale ones disappear)."""
    target = tmp_path / "case"
    write_atomically(target, _fill_two)
    (target / "stale.png").write_text("old")

    def fresh(directory: Path) -> None:
        (directory / "results.json").write_text('{"new": true}')

    write_atomically(target, fresh)
    assert sorted(p.name for p in target.iterdir()) == ["results.json"]
    assert _leftovers(tmp_path) == []


def test_refuses_a_directory_that_is_not_an_output(tmp_path: Path) -> None:
    """A non-empty directory without results.json (e.g. ``--out .``) is never replaced."""
    (tmp_path / "thesis.tex").write_text("precious")
    with pytest.raises(CaseError, match="refusing"):
        write_atomically(tmp_path, _fill_two)
    assert (tmp_path / "thesis.tex").read_text() == "precious"


def test_refuses_a_file_as_target(tmp_path: Path) -> None:
    """A target that is a file is bad input, named in the message."""
    target = tmp_path / "file.txt"
    target.write_text("x")
    with pytest.raises(CaseError, match="not a directory"):
        write_atomically(target, _fill_two)


def test_empty_existing_directory_is_used(tmp_path: Path) -> None:
    """An existing empty directory is a fine target."""
    target = tmp_path / "empty"
    target.mkdir()
    write_atomically(target, _fill_two)
    assert (target / "results.json").is_file()


def test_recover_restores_a_lone_backup_and_removes_staging(tmp_path: Path) -> None:
    """A swap cut between its renames (only ``.case.previous``) is undone; staging copies of
    this target (folders and files) go; another target's and unrelated dot files stay."""
    from servoelastic.report.writer import backup_path, recover

    target = tmp_path / "case"
    backup_path(target).mkdir()
    (backup_path(target) / "results.json").write_text("old")
    (tmp_path / ".case.partial-abc12345").mkdir()
    (tmp_path / ".case.partial-def67890.png").write_text("half")
    (tmp_path / ".other.partial-abc12345").mkdir()
    (tmp_path / ".keep").write_text("mine")
    recover(target)
    assert (target / "results.json").read_text() == "old"
    assert _leftovers(tmp_path) == [".keep", ".other.partial-abc12345"]


def test_recover_drops_a_backup_beside_the_target(tmp_path: Path) -> None:
    """Killed after both renames: the target is the new results, the backup is deleted."""
    from servoelastic.report.writer import backup_path, recover

    target = tmp_path / "case"
    target.mkdir()
    (target / "results.json").write_text("new")
    backup_path(target).mkdir()
    recover(target)
    assert (target / "results.json").read_text() == "new"
    assert _leftovers(tmp_path) == []


def test_file_write_is_atomic_with_normal_permissions(tmp_path: Path) -> None:
    import os
    import stat

    from servoelastic.report.writer import write_file_atomically

    target = tmp_path / "figure.png"
    mask = os.umask(0o027)
    try:
        write_file_atomically(target, lambda path: path.write_bytes(b"png"))
    finally:
        os.umask(mask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o640  # 0666 less this umask

    def broken(path: Path) -> None:
        path.write_bytes(b"p")
        raise OSError(28, "No space left on device")

    with pytest.raises(OSError, match="No space"):
        write_file_atomically(target, broken)
    assert target.read_bytes() == b"png"
    assert _leftovers(tmp_path) == []


def test_lock_is_exclusive_reentrant_and_removed(tmp_path: Path) -> None:
    """A second open file description cannot take a held lock (as another process could
    not); the holder may re-enter; the lock file is gone after release."""
    import fcntl

    from servoelastic.report.lock import OutputInUse, lock_path, output_lock

    target = tmp_path / "case"
    with output_lock(target):
        with output_lock(target):
            assert lock_path(target).exists()
        with open(lock_path(target), "w") as other:
            with pytest.raises(BlockingIOError):
                fcntl.flock(other, fcntl.LOCK_EX | fcntl.LOCK_NB)
    assert not lock_path(target).exists()
    with open(lock_path(target), "w") as other:
        fcntl.flock(other, fcntl.LOCK_EX)
        with pytest.raises(OutputInUse), output_lock(target):
            pass

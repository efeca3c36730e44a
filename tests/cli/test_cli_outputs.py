"""Output paths through the real commands: checked before any work, one line and exit 2 on
a problem, every file written atomically with normal permissions, a lock per target.

Tests run as root, whom permission bits do not stop, so a read-only folder is simulated by
making the creation of files in it fail with EACCES/EROFS (the probe and the writers use
:func:`tempfile.mkstemp`); a full disk by making ``savefig`` and ``Path.write_bytes`` (the
run's figures) raise ENOSPC. The other cases (a path under a regular file, a dangling
symbolic link, a name too long) are real.
"""

from __future__ import annotations

import errno
import fcntl
import json
import os
import stat
import tempfile
from pathlib import Path

import pytest
from typer.testing import CliRunner

from servoelastic.cli import app as cli
from servoelastic.report.lock import lock_path

DATA = Path(__file__).parents[1] / "data"
UNIFORM = DATA / "structure_uniform.toml"
MODEL = DATA / "model_basic.toml"

cli._register()


def invoke(*args: str):
    return CliRunner().invoke(cli.app, list(args))


def hidden(folder: Path) -> list[str]:
    """Dot files and folders (staging copies, backups, lock files) left in ``folder``."""
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


def one_error_line(result, *words: str) -> None:
    assert result.exit_code == 2, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    for word in words:
        assert word in lines[0], lines[0]
    assert "Traceback" not in result.output


@pytest.fixture()
def no_pipeline(monkeypatch: pytest.MonkeyPatch) -> None:
    """Fail loudly if a command starts computing: output checks must come first."""
    import servoelastic.job.pipeline

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("the pipeline ran before the output path was checked")

    monkeypatch.setattr(servoelastic.job.pipeline, "run_pipeline", refuse)


def read_only(monkeypatch: pytest.MonkeyPatch, folder: Path, code: int = errno.EROFS) -> None:
    """Creating any file in ``folder`` fails as on a read-only file system."""
    original = tempfile.mkstemp

    def mkstemp(*args: object, **kwargs: object):
        if Path(str(kwargs.get("dir", ""))).absolute() == folder.absolute():
            raise OSError(code, os.strerror(code), str(folder))
        return original(*args, **kwargs)  # type: ignore[call-overload]

    monkeypatch.setattr(tempfile, "mkstemp", mkstemp)


@pytest.mark.parametrize(
    ("command", "option"),
    [
        (["run", "--quiet", "--out"], "--out"),
        (["modes", str(UNIFORM), "--plot"], "--plot"),
        (["aero", "--plot"], "--plot"),
        (["model", str(MODEL), "-q", "1e4", "--export"], "--export"),
        (["margins", "-q", "1e4", "--plot"], "--plot"),
    ],
)
def test_read_only_folder_refused_before_work(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, no_pipeline: None, command, option
) -> None:
    """Every output option: a folder where files cannot be created is one line, exit 2,
    before any computation (the pipeline is booby-trapped), and nothing is left."""
    read_only(monkeypatch, tmp_path)
    name = {"--export": "m.npz", "--out": "out"}.get(option, "p.png")
    if command[0] == "margins":
        name = "figures"
    result = invoke(*command, str(tmp_path / name))
    one_error_line(result, option, str(tmp_path / name), "Read-only file system")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("command", "option"),
    [
        (["run", "--quiet", "--out"], "--out"),
        (["modes", str(UNIFORM), "--plot"], "--plot"),
        (["model", str(MODEL), "-q", "1e4", "--export"], "--export"),
        (["margins", "-q", "1e4", "--plot"], "--plot"),
    ],
)
def test_path_under_a_regular_file(tmp_path: Path, no_pipeline: None, command, option) -> None:
    """``--out afile/sub`` and the like: named, exit 2, at once (not a FileExistsError
    traceback after the computation)."""
    (tmp_path / "afile").write_text("a file")
    leaf = {"--export": "m.npz", "--out": "sub"}.get(option, "p.png")
    if command[0] == "margins":
        leaf = "figures"
    result = invoke(*command, str(tmp_path / "afile" / leaf))
    one_error_line(result, option, "not a directory")


def test_dangling_symlink_and_long_name(tmp_path: Path, no_pipeline: None) -> None:
    (tmp_path / "link").symlink_to(tmp_path / "gone")
    one_error_line(invoke("run", "--quiet", "--out", str(tmp_path / "link")), "dangling")
    long = tmp_path / ("x" * 250)
    one_error_line(invoke("run", "--quiet", "--out", str(long)), "--out", "bytes")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link"]


def test_long_case_name_gets_a_short_default_folder() -> None:
    """A 300-character case name (``File name too long`` before): the default folder name
    is cut to 100 characters, no trailing separator."""
    from servoelastic.cli.run import SAFE_NAME_LENGTH, safe_name

    assert SAFE_NAME_LENGTH == 100
    assert safe_name("a" * 300) == "a" * 100
    assert safe_name("a/b" * 200) == ("a_b" * 200)[:100]
    assert safe_name("x" * 99 + "/y") == "x" * 99


def test_full_disk_leaves_nothing_and_keeps_previous_results(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """ENOSPC while the figures are written: one line naming the folder and the reason,
    exit 2, no staging folder, the previous results byte for byte."""
    from matplotlib.figure import Figure

    out = tmp_path / "out"
    out.mkdir()
    (out / "results.json").write_text('{"previous": true}')

    def full(self: object, *args: object, **kwargs: object) -> None:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    # the run's figures are written by plot.render.save (Path.write_bytes of the encoded
    # PNG), other commands' plots by savefig: the disk is full for both
    monkeypatch.setattr(Figure, "savefig", full)
    monkeypatch.setattr(Path, "write_bytes", full)
    monkeypatch.setattr("servoelastic.plot.render.WORKERS", 1)  # the fault is in this process
    result = invoke("run", "--quiet", "--out", str(out))
    one_error_line(result, "--out", str(out), "No space left on device")
    assert (out / "results.json").read_text() == '{"previous": true}'
    assert hidden(tmp_path) == []
    result = invoke("modes", str(UNIFORM), "--plot", str(tmp_path / "m.png"))
    one_error_line(result, "--plot", "No space left on device")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_plot_files_have_normal_permissions(tmp_path: Path) -> None:
    """``modes --plot`` and ``model --export``: 0666 less the umask, not mkstemp's 0600."""
    mask = os.umask(0o022)
    try:
        assert invoke("modes", str(UNIFORM), "--plot", str(tmp_path / "m.png")).exit_code == 0
        result = invoke("model", str(MODEL), "-q", "1e4", "--export", str(tmp_path / "m.npz"))
        assert result.exit_code == 0, result.output
    finally:
        os.umask(mask)
    for name in ("m.png", "m.npz"):
        assert stat.S_IMODE((tmp_path / name).stat().st_mode) == 0o644
    assert hidden(tmp_path) == []


def test_margins_plot_is_a_folder_created_if_missing(tmp_path: Path) -> None:
    """``margins --plot DIR/`` with DIR missing: the figures go inside it (never beside it
    as ``DIR_<channel>_bode.png``); the dynamic pressure is given with a unit."""
    folder = tmp_path / "new" / "figures"
    result = invoke("margins", "-q", "50kPa", "--json", "--plot", f"{folder}/")
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    assert doc["dynamic_pressure"] == 50000.0
    names = sorted(p.name for p in folder.iterdir())
    assert len(names) == 3 * len(doc["channels"]) and "margins_pitch_bode.png" in names
    assert sorted(p.name for p in tmp_path.iterdir()) == ["new"]
    assert sorted(p.name for p in (tmp_path / "new").iterdir()) == ["figures"]


def test_a_locked_target_is_in_use(tmp_path: Path) -> None:
    """Another process holding the lock (here: a second open file description, which
    flock treats the same way): one line "in use", exit 2, nothing written."""
    target = tmp_path / "m.png"
    with open(lock_path(target), "w") as other:
        fcntl.flock(other, fcntl.LOCK_EX)
        result = invoke("modes", str(UNIFORM), "--plot", str(target))
    one_error_line(result, "--plot", "in use by another servoelastic run")
    assert not target.exists()


@pytest.mark.parametrize(
    ("override", "field"),
    [
        (
            "structure.mass_per_length=[1.7e308, 1.7e308, 20, 23.5, 36.5, 36.5, 36.5, 29.5, 17.5]",
            "structure.mass_per_length[0] = 1.7e+308",
        ),
        ("aerodynamics.fin_set.0.span=1e200", "aerodynamics.fin_set[0].span = 1e+200"),
    ],
)
def test_aero_near_float_limits_is_an_error_naming_the_field(override: str, field: str) -> None:
    """Entries near 1e308 made ``aero --json`` print null with exit 0 (issue 18); the
    schema's plausibility bounds now refuse them before any arithmetic: exit 2, error lines
    naming the field and its value, nothing on stdout."""
    result = invoke("aero", "--json", "--set", override)
    assert result.exit_code == 2, result.output
    assert result.stdout == ""
    assert result.stderr.startswith(f"error: {field}: input should be less than or equal to")
    assert "null" not in result.stderr and "Traceback" not in result.stderr


def test_aero_non_finite_result_is_an_error_naming_inputs(monkeypatch) -> None:
    """A non-finite aerodynamic summary that passes the schema (forced here) is one line
    naming the quantities and the inputs to look at, exit 2, nothing on stdout: never a
    ``null`` where a number is promised."""
    import servoelastic.aero.summary as summary_module

    real = summary_module.aero_summary

    def poisoned(result):
        data = real(result)
        data["normal_force_slope"] = float("nan")
        return data

    monkeypatch.setattr(summary_module, "aero_summary", poisoned)
    result = invoke("aero", "--json")
    one_error_line(result, "normal_force_slope", "infinite or NaN")
    assert result.stdout == ""


def test_non_finite_fields_names_every_bad_value() -> None:
    from servoelastic.cli.aero import non_finite_fields

    data = {"a": 1.0, "b": float("inf"), "fins": [{"name": "tail", "x": float("nan")}, {"y": 2.0}]}
    assert non_finite_fields(data) == ["b", "fins[tail].x"]
    assert non_finite_fields({"fins": [{"y": float("-inf")}]}) == ["fins[0].y"]


#: A short bundled run (its output folder is what these tests look at, not its numbers).
SHORT = [
    "--set",
    "analysis.dynamic_pressure.points=41",
    "--set",
    "analysis.bending_modes=2",
    "--set",
    "analysis.torsion_modes=1",
    "--set",
    "analysis.gain_sweep={channel='pitch', values=[0.025]}",
]


def test_out_through_a_symlink_writes_its_folder_and_keeps_the_link(tmp_path: Path) -> None:
    """Issue 24: ``--out link`` (a link to a folder) was replaced by a real folder and a
    ``.link.previous`` link stayed, so every later run into it failed after the whole
    computation. Now the link's folder receives the results, twice in a row, the link stays
    a link to it and nothing is left beside either."""
    real = tmp_path / "real"
    real.mkdir()
    (real / "results.json").write_text('{"previous": true}')
    link = tmp_path / "link"
    link.symlink_to(real)
    for _ in range(2):
        result = invoke("run", "--quiet", "--no-plots", "--out", str(link), *SHORT)
        assert result.exit_code == 0, result.output
        assert link.is_symlink() and os.readlink(link) == str(real)
        assert "case" in json.loads((real / "results.json").read_text())
        assert hidden(tmp_path) == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link", "real"]


def test_read_only_previous_output_is_refused_before_work(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, no_pipeline: None
) -> None:
    """Issue 24: a previous output folder whose files cannot be removed (read-only) was
    renamed to ``.out.previous``, could not be deleted, and the next run failed with
    'Directory not empty'. Now refused before the computation (the pipeline is
    booby-trapped), naming the folder; the previous results and the parent untouched."""
    out = tmp_path / "out"
    (out / "plots").mkdir(parents=True)
    (out / "results.json").write_text('{"previous": true}')
    read_only(monkeypatch, out / "plots", errno.EACCES)  # a sub-folder is enough
    result = invoke("run", "--quiet", "--out", str(out))
    one_error_line(result, "--out", "previous output cannot be replaced", str(out / "plots"))
    assert "Permission denied" in result.stderr
    assert (out / "results.json").read_text() == '{"previous": true}'
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_a_stale_backup_that_cannot_be_removed_is_one_line_before_work(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, no_pipeline: None
) -> None:
    """What an earlier version left (an undeletable ``.out.previous`` beside ``out``): the
    next run says so in one line before computing, not 'Directory not empty' after it."""
    import shutil

    out = tmp_path / "out"
    out.mkdir()
    (out / "results.json").write_text("{}")
    (tmp_path / ".out.previous").mkdir()

    def cannot(path: object, *args: object, **kwargs: object) -> None:
        if not kwargs.get("ignore_errors"):
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), str(path))

    monkeypatch.setattr(shutil, "rmtree", cannot)
    result = invoke("run", "--quiet", "--out", str(out))
    one_error_line(result, "--out", "Permission denied", ".out.previous")


@pytest.mark.parametrize(
    ("command", "option", "leaf"),
    [
        (["run", "--quiet", "--out"], "--out", "out"),
        (["modes", str(UNIFORM), "--plot"], "--plot", "p.png"),
        (["margins", "-q", "1e4", "--plot"], "--plot", ""),
        (["model", str(MODEL), "-q", "1e4", "--export"], "--export", "m.npz"),
    ],
)
def test_a_path_part_over_255_bytes_is_one_line(
    tmp_path: Path, no_pipeline: None, command: list[str], option: str, leaf: str
) -> None:
    """Issue 24: a path part over 255 bytes gave an ``OSError`` traceback (``Path.exists``
    raises ENAMETOOLONG). Now one line naming the part and its length, exit 2."""
    part = "é" * 150  # 300 bytes in UTF-8 (150 characters: the bytes are what counts)
    target = tmp_path / part / leaf if leaf else tmp_path / part
    result = invoke(*command, str(target))
    one_error_line(result, option, "is 300 bytes; a file name may have at most 255 bytes")
    assert list(tmp_path.iterdir()) == []


def test_stability_model_path_too_long_is_one_line(tmp_path: Path) -> None:
    result = invoke("stability", str(tmp_path / ("m" * 300 + ".npz")), "-q", "0:1kPa:3")
    one_error_line(result, "File name too long")


def test_margins_plot_on_a_full_disk_leaves_no_figure(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Issue 24: ``margins --plot`` on a full disk left 5 of its 9 figures. The disk is
    'full' after 5 figures (the 6th ``savefig`` raises ENOSPC, the first 5 really write):
    one line naming --plot and the reason, exit 2, no figure in the folder (a file that was
    there stays), no staging folder beside it; then with room, all 9 appear."""
    from matplotlib.figure import Figure

    folder = tmp_path / "figures"
    folder.mkdir()
    (folder / "notes.txt").write_text("mine")
    real_savefig = Figure.savefig
    written: list[object] = []

    def full_after_five(self: Figure, *args: object, **kwargs: object) -> None:
        if len(written) == 5:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        written.append(args[0])
        real_savefig(self, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", full_after_five)
    result = invoke("margins", "-q", "60kPa", "--plot", str(folder))
    one_error_line(result, "--plot", str(folder), "No space left on device")
    assert len(written) == 5
    assert sorted(p.name for p in folder.iterdir()) == ["notes.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["figures"]
    monkeypatch.setattr(Figure, "savefig", real_savefig)
    result = invoke("margins", "-q", "60kPa", "--plot", str(folder))
    assert result.exit_code == 0, result.output
    assert len([p for p in folder.iterdir() if p.suffix == ".png"]) == 9
    assert hidden(folder) == [] and hidden(tmp_path) == []

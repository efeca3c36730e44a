"""Flexible fins in ``servoelastic run``: results.json ``fins``, the verdict, the trajectory
and the envelope, through the real command on the bundled cases with a plate.

The cases are the bundled example and boost with ``plate = {...}`` on their tail fin set
(the plate of docs/fins.md: 3.2 mm G10, the "soft" plate; 6 mm the "stiff" one). The notch of
docs/margins.md makes the example's channels pass (tests/cli/test_cli_run_notch.py), so the
fins alone decide the verdict. The plates are ``coupled = false``: the channel models keep
rigid fins (the bundled tables do not hold these plates, and a coupled run costs several
times a rigid one: docs/fins.md, "Coupled with the body"), so what is tested here is the
isolated fin analysis inside the run.
"""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import jsonschema
import pytest

import servoelastic
from servoelastic.report.results import results_schema

CASES = Path(servoelastic.__file__).parent / "cases"
FAST = ["--set", "analysis.gain_sweep={channel='pitch', values=[0.025]}"]
NOTCH = [
    "--set",
    "control.pitch.compensator=[{numerator=[1.0, 5.6386, 794.83], "
    "denominator=[1.0, 28.193, 794.83]}]",
]
CONTROL = 'control = ["pitch", "yaw", "roll"]\n'


def plated(tmp: Path, bundled: str, thickness: float) -> Path:
    """The bundled case ``bundled`` with a G10 plate ``thickness`` (m) on its tail fins."""
    text = (CASES / f"{bundled}.toml").read_text(encoding="utf-8")
    plate = (
        f'plate = {{ thickness = {thickness!r}, material = "G10", damping_ratio = 0.02, '
        "modes = 8, coupled = false }\n"
    )
    assert CONTROL in text
    case = tmp / f"{bundled}-{thickness}.toml"
    case.write_text(text.replace(CONTROL, CONTROL + plate, 1), encoding="utf-8")
    return case


def command(*args: str) -> subprocess.CompletedProcess[str]:
    done = subprocess.run(
        [sys.executable, "-m", "servoelastic", *args], capture_output=True, text=True, check=False
    )
    assert "Traceback" not in done.stderr, done.stderr
    return done


def run(case: Path, out: Path, *extra: str) -> tuple[dict[str, Any], str]:
    done = command("run", str(case), "--out", str(out), *FAST, *extra)
    assert done.returncode == 0, done.stderr
    results: dict[str, Any] = json.loads((out / "results.json").read_text(encoding="utf-8"))
    return results, done.stdout


def assert_same(a: Any, b: Any, rel: float = 1e-12) -> None:
    """``a == b`` with floats to ``rel``, through dicts and lists (same keys, same order)."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and list(a) == list(b)
        for key in a:
            assert_same(a[key], b[key], rel)
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b)
        for x, y in zip(a, b, strict=True):
            assert_same(x, y, rel)
    elif isinstance(a, float):
        assert b == pytest.approx(a, rel=rel)
    else:
        assert a == b


@pytest.fixture(scope="module")
def soft(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any], str]:
    tmp = tmp_path_factory.mktemp("soft")
    case = plated(tmp, "example", 0.0032)
    results, stdout = run(case, tmp / "out", "--no-plots", *NOTCH)
    return case, results, stdout


@pytest.fixture(scope="module")
def boost(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, dict[str, Any]]:
    tmp = tmp_path_factory.mktemp("boost")
    case = plated(tmp, "boost", 0.0032)
    results, _ = run(case, tmp / "out")
    return case, tmp / "out", results


def test_results_carry_fins_schema_valid_and_equal_to_the_fins_command(soft) -> None:
    case, results, _ = soft
    jsonschema.validate(results, results_schema())
    done = command("fins", str(case), "--json", *NOTCH)
    assert done.returncode == 0, done.stderr
    # the same document; floats to rounding (run limits BLAS to one thread, fins does not)
    assert_same(results["fins"], json.loads(done.stdout))
    (tail,) = results["fins"]["fin_sets"]
    # regression (docs/fins.md): the tail fin flutters at 105.1 kPa, 34.7 Hz at Mach 4.7
    assert tail["flutter_dynamic_pressure"] == pytest.approx(105.142e3, rel=1e-5)


def test_a_soft_plate_fails_the_vehicle_naming_the_fin_set(soft) -> None:
    """The soft fin's isolated flutter at 105.1 kPa, below 1.3225 x 80 kPa = 105.8 kPa, fails
    the fin set with a reason naming it. (With the fin modes coupled into the channels, the
    default, this plate also fails pitch, a body bending-3 flutter near 65 kPa: docs/fins.md,
    "Coupled with the body"; so the channels are not asserted to pass here.)"""
    _, results, stdout = soft
    verdict = results["verdict"]
    assert verdict["pass"] is False
    (fin,) = verdict["fins"]
    assert fin["pass"] is False and fin["flutter_branch"] == "tail-bending-1"
    expected = (
        "fin set 'tail': isolated flutter at 105.1 kPa (tail-bending-1, 34.7 Hz) at or below "
        "1.3225 x the limit 80 kPa = 105.8 kPa"
    )
    assert expected in fin["reasons"]
    assert "fin set 'tail'" in stdout.splitlines()[-1] or "more in report.md" in stdout
    assert fin["flutter_ratio_to_limit"] == pytest.approx(105.142e3 / 80e3, rel=1e-5)


def test_a_stiff_plate_passes(tmp_path: Path) -> None:
    results, stdout = run(
        plated(tmp_path, "example", 0.006), tmp_path / "out", "--no-plots", *NOTCH
    )
    (fin,) = results["verdict"]["fins"]
    assert fin["pass"] is True and fin["reasons"] == []
    assert results["verdict"]["pass"] is True
    assert stdout.rstrip().endswith("verdict: PASS")


def test_at_mach_1_the_fin_onsets_are_interpolated_and_said_so(tmp_path: Path) -> None:
    """The stiff plate at Mach 1, in the transonic band where no linear theory holds: the fin
    set is judged on onsets interpolated between the doublet lattice at Mach 0.8 and the
    supersonic theory at Mach 1.2 (docs/fins.md, "Transonic"), and a note says so."""
    vehicle = servoelastic.load_case(
        plated(tmp_path, "example", 0.006),
        overrides={
            "flight.mach": 1.0,
            "flight.speed": 300.0,
            "analysis.gain_sweep": {"channel": "pitch", "values": [0.025]},
        },
    )
    data = servoelastic.run(vehicle).to_dict()
    (fin,) = data["verdict"]["fins"]
    assert fin["analysed"] is True
    assert data["fins"]["fin_sets"][0]["method"] == "interpolated"
    assert any(
        note.startswith("fin set 'tail': fin flutter at Mach 1: transonic")
        and "interpolated" in note
        for note in data["notes"]
    )


def test_a_trajectory_point_equals_the_fins_command_at_its_mach_and_speed(boost) -> None:
    """At the point of smallest fin margin (and at burn-out), the fin onset along the
    trajectory is ``servoelastic fins --set flight.mach=M(t) --set flight.speed=V(t)``: the
    same modes and the same sweep, so the same number to rounding."""
    case, _, results = boost
    trajectory = results["trajectory"]
    tail = trajectory["fins"]["tail"]
    margins = [m for m in tail["margin"] if m is not None]
    smallest = tail["margin"].index(min(margins))
    for k in (smallest, len(trajectory["time"]) - 1):
        mach, speed = trajectory["mach"][k], trajectory["speed"][k]
        done = command(
            "fins",
            str(case),
            "--json",
            "--set",
            f"flight.mach={mach!r}",
            "--set",
            f"flight.speed={speed!r}",
        )
        assert done.returncode == 0, done.stderr
        (alone,) = json.loads(done.stdout)["fin_sets"]
        assert tail["flutter_dynamic_pressure"][k] == pytest.approx(
            alone["flutter_dynamic_pressure"], rel=1e-9
        )
        assert tail["flutter_frequency_hz"][k] == pytest.approx(
            alone["flutter_frequency"], rel=1e-9
        )
        # the margin is the onset over the flight's own dynamic pressure at that time
        q = trajectory["dynamic_pressure"][k]
        assert tail["margin"][k] == pytest.approx(alone["flutter_dynamic_pressure"] / q, rel=1e-9)


def test_the_boost_verdict_names_the_fin_set_and_the_time(boost) -> None:
    """Regression (docs/trajectory.md quotes it): the soft plate's smallest margin along the
    boost is 0.448 at t = 0 s, at Mach 1.02 in the transonic band, where the onsets are
    interpolated between the doublet lattice at Mach 0.8 and the supersonic theory at 1.2
    (indicative only, docs/fins.md); the supersonic points follow (1.36 at t = 0.5 s)."""
    _, _, results = boost
    (fin,) = results["verdict"]["fins"]
    assert fin["trajectory_min_margin"] == pytest.approx(0.4483, abs=1e-3)
    assert fin["trajectory_time_of_min_margin"] == 0.0
    assert any(
        r.startswith(
            "fin set 'tail': along the trajectory, margin qbar_crit/qbar = 0.448 at t = 0 s"
        )
        for r in fin["reasons"]
    )
    assert results["trajectory"]["fins"]["tail"]["analysed"][0] is True
    jsonschema.validate(results, results_schema())


def test_the_boost_outputs_carry_the_fins(boost) -> None:
    _, out, results = boost
    with (out / "trajectory.csv").open(encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    tail = results["trajectory"]["fins"]["tail"]
    assert [float(r["fin_tail_margin"]) if r["fin_tail_margin"] else None for r in rows] == tail[
        "margin"
    ]
    assert rows[0]["fin_tail_flutter_dynamic_pressure_pa"] != ""  # interpolated at Mach 1.02
    report = (out / "report.md").read_text(encoding="utf-8")
    for text in (
        "## Fins",
        "### fin set 'tail'",
        "### Fins along the trajectory",
        "tail-bending-1",
    ):
        assert text in report
    for figure in ("fin_roots_tail.png", "trajectory_fins.png"):
        assert (out / figure).stat().st_size > 10_000
        assert figure in results["files"] and figure in report


def test_envelope_fin_onsets_are_fixed_points_on_the_speed(soft) -> None:
    """Each envelope fin onset is the fixed-speed onset at its own matched speed (the fixed
    point of docs/envelope.md): ``servoelastic fins`` at (M, u(q)) gives q back, to the
    fixed point's tolerance (QBAR_RTOL 1e-9) and the sweep's refinement."""
    case, results, _ = soft
    points = [p for p in results["envelope"] if p["fins"]["tail"] is not None]
    assert len(points) == 6  # Mach 1.5 .. 6, all supersonic
    for point in (points[0], points[-1]):
        onsets = [c for c in point["fins"]["tail"]["instabilities"] if c["onset"]]
        low = min(onsets, key=lambda c: c["dynamic_pressure"])
        done = command(
            "fins",
            str(case),
            "--json",
            *NOTCH,
            "--set",
            f"flight.mach={point['mach']!r}",
            "--set",
            f"flight.speed={low['speed']!r}",
        )
        assert done.returncode == 0, done.stderr
        (alone,) = json.loads(done.stdout)["fin_sets"]
        assert alone["flutter_dynamic_pressure"] == pytest.approx(low["dynamic_pressure"], rel=1e-6)


def test_envelope_csv_carries_the_fin_rows_of_results_json(soft) -> None:
    """``envelope.csv`` has, after each Mach number's channel rows, the fin set's isolated
    matched crossings as channel ``fin-tail``: the same crossings, values and order as
    results.json ``envelope[i].fins.tail`` (the csv at full precision)."""
    case, results, _ = soft
    with (case.parent / "out" / "envelope.csv").open(encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    fin_rows = [r for r in rows if r["channel"] == "fin-tail"]
    expected = [
        (point["mach"], c)
        for point in results["envelope"]
        if point["fins"]["tail"] is not None
        for c in point["fins"]["tail"]["instabilities"]
    ]
    assert len(fin_rows) == len(expected) > 0
    for row, (mach, c) in zip(fin_rows, expected, strict=True):
        assert float(row["mach"]) == mach
        assert (row["kind"], row["onset"]) == (c["kind"], "true" if c["onset"] else "false")
        assert float(row["dynamic_pressure"]) == c["dynamic_pressure"]
        assert float(row["speed"]) == c["speed"]
        assert row["branch"] == c["branch"]
    # at each Mach the channels' rows come first
    for mach in {r["mach"] for r in fin_rows}:
        kinds = [r["channel"].startswith("fin-") for r in rows if r["mach"] == mach]
        assert kinds == sorted(kinds)

"""A spinning vehicle with a coupled plate through the real commands (docs/fins.md, "On a
spinning vehicle"): ``model`` lists the fin whirls of the ``pitch_yaw`` channel, and ``run``
names the fin branches by their whirl sense, warns that the plates' own centrifugal effects
are left out, and writes it into results.json.

The case is the bundled example with the docs' 3.2 mm G10 plate on its tail fins and the
plates' mass and inertia as a point mass (docs/fins.md, "Example, the tables holding the
plates"), spinning at 20 rad/s; ``run`` takes 4 plate modes and 2 bending modes to stay
near 20 s.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import servoelastic

CASES = Path(servoelastic.__file__).parent / "cases"
CONTROL = 'control = ["pitch", "yaw", "roll"]\n'
MASS = (
    "\n[[structure.point_mass]]\nstation = 5.21\nmass = 2.6\npitch_inertia = 0.1089\n"
    "roll_inertia = 0.1663\n"
)


def case(tmp: Path, modes: int) -> Path:
    text = (CASES / "example.toml").read_text(encoding="utf-8")
    plate = (
        'plate = { thickness = 0.0032, material = "G10", damping_ratio = 0.02, '
        f"modes = {modes} }}\n"
    )
    assert CONTROL in text
    path = tmp / f"spin-{modes}.toml"
    path.write_text(text.replace(CONTROL, CONTROL + plate, 1) + MASS, encoding="utf-8")
    return path


def command(*args: str) -> subprocess.CompletedProcess[str]:
    done = subprocess.run(
        [sys.executable, "-m", "servoelastic", *args], capture_output=True, text=True, check=False
    )
    assert "Traceback" not in done.stderr, done.stderr
    return done


def test_model_lists_the_fin_modes_of_the_spinning_channel(tmp_path: Path) -> None:
    done = command("model", str(case(tmp_path, 8)), "-q", "60kPa", "--set", "flight.roll_rate=20")
    assert done.returncode == 0, done.stderr
    assert "pitch_yaw channel at 60000 Pa" in done.stdout
    assert "fin-tail-bending-1" in done.stdout


def test_run_names_the_fin_whirls_and_warns_of_the_plates_centrifugal_effects(
    tmp_path: Path,
) -> None:
    out = tmp_path / "out"
    done = command(
        "run", str(case(tmp_path, 4)), "--out", str(out), "--no-plots", "--quiet",
        "--set", "flight.roll_rate=20", "--set", "analysis.bending_modes=2",
        "--set", "analysis.gain_sweep={channel='pitch', values=[0.025]}",
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    results = json.loads((out / "results.json").read_text(encoding="utf-8"))
    channel = results["channels"]["pitch_yaw"]
    branches = {i["branch"] for i in channel["instabilities"]}
    assert {"fin-tail-bending-1 forward", "fin-tail-bending-1 backward"} <= branches
    assert "pitch_fin-tail-bending-1" in channel["states"]
    warning = next(w for w in results["verdict"]["warnings"] if "coupled fin set 'tail'" in w)
    assert "spinning at up to 20 rad/s" in warning and "5.69 %" in warning
    assert "warning: coupled fin set 'tail' spinning at up to 20 rad/s" in done.stderr

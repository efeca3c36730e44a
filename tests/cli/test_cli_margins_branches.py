"""The real commands agree on the name of the bundled example's roll loop crossing.

``servoelastic margins`` names the roll gain margin near 8.9 Hz after the root that reaches
the axis when the gain is raised by that margin; ``servoelastic model --set
control.roll.gain=...`` at that gain lists that root on the axis with the same label.
"""

import json
import subprocess
import sys

import numpy as np

from servoelastic.case.load import bundled_case_path

CASE = str(bundled_case_path())


def _json(*args: str) -> dict:
    done = subprocess.run(
        [sys.executable, "-m", "servoelastic", *args, "--json"],
        capture_output=True,
        text=True,
        check=False,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def test_roll_crossing_named_alike_by_margins_and_model_at_the_raised_gain():
    """Regression on the bundled example at 60 kPa: the roll row near 8.9 Hz is the loop's
    sensor root (not torsion-1, at about 145 Hz); the model at gain * 10^(GM/20) has a pole
    at j omega_c (1e-6 relative, the tolerance of
    tests/validation/test_margins_branch_names.py) labelled ``sensor``."""
    margins = _json("margins", CASE, "-q", "60000")
    roll = margins["channels"]["roll"]
    (row,) = [g for g in roll["gain_margins"] if g["frequency_hz"] < 20.0]
    assert row["branch"] == "sensor"
    gain = roll["loop_gain"] * 10 ** (row["db"] / 20)
    model = _json("model", CASE, "-q", "60000", "--set", f"control.roll.gain={gain!r}")
    poles = model["channels"]["roll"]["poles"]
    omega = row["frequency_rad_s"]
    nearest = min(poles, key=lambda p: abs(complex(p["real"], p["imag"]) - 1j * omega))
    assert abs(complex(nearest["real"], nearest["imag"]) - 1j * omega) < 1e-6 * omega
    assert nearest["label"] == "sensor"
    torsion = [p for p in poles if p["label"] == "torsion-1" and p["imag"] > 0]
    assert all(abs(p["frequency_hz"] - row["frequency_hz"]) > 50.0 for p in torsion)
    assert np.isclose(model["channels"]["roll"]["loop"]["gain"], gain, rtol=1e-12)

"""``model --export``'s response model (docs/loads.md, "The response model with
python-control"): the time histories of ``servoelastic response`` equal python-control's
``forced_response`` on the exported ``pitch/response_{A,B,C,D}``, and the exported model
is the stability analysis's closed loop."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

CASE = [
    "--set", "response.gust=[{velocity=8.0, gradient_length=20.0, start=0.02, penetration=false}]",
    "--set", "response.command=[{kind='doublet', amplitude=0.2, start=0.1, width=0.04}]",
    "--set", "response.stations=13",
    "--set", "response.duration=0.5",
    "--set", "response.time_step=0.00125",  # 401 samples: the JSON keeps every one
]  # fmt: skip


def servoelastic(*args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "COLUMNS": "120"}
    done = subprocess.run(
        [sys.executable, "-m", "servoelastic", *args],
        capture_output=True, text=True, timeout=180, check=False, env=env,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    return done


def test_time_histories_equal_python_control_on_the_exported_model(tmp_path):
    # both integrate x' = A x + B u exactly for inputs linear between samples (the command's
    # lsim, python-control's forced_response), from the same samples of the uniform gust
    # and the doublet, so they agree to rounding: 1e-8 of each output's peak. The export's
    # load rows are built from unit states and inputs (response/statespace.py), the
    # command's loads from the simulated x and x' (response/simulate.py): a wrong row or a
    # missing D term shows here.
    control = pytest.importorskip("control")
    doc = json.loads(servoelastic("response", "--json", *CASE).stdout)
    assert doc["inputs"]["samples"] == 401 and doc["inputs"]["stored_every"] == 1
    path = tmp_path / "model.npz"
    servoelastic("model", "-q", "60kPa", "--export", str(path), *CASE)
    data = np.load(path)
    names = list(data["pitch/response_outputs"])
    assert list(data["pitch/response_inputs"]) == ["gust_velocity", "reference"]
    np.testing.assert_array_equal(data["pitch/response_A"], data["pitch/A"])
    np.testing.assert_allclose(data["pitch/load_stations"], doc["loads"]["stations"])
    system = control.ss(
        data["pitch/response_A"],
        data["pitch/response_B"],
        data["pitch/response_C"],
        data["pitch/response_D"],
    )
    time = np.array(doc["time"])
    inputs = np.vstack([doc["inputs"]["gust_velocity"], doc["inputs"]["reference"]])
    y = control.forced_response(system, T=time, U=inputs).outputs  # (p, T)
    moment = np.array(doc["loads"]["bending_moment"])
    rows = [names.index(f"bending_moment[{j}]") for j in range(moment.shape[1])]
    peak = np.max(np.abs(moment))
    assert peak > 1.0  # N m
    np.testing.assert_allclose(y[rows].T, moment, rtol=0, atol=1e-8 * peak)
    shear = np.array(doc["loads"]["shear_force"])
    rows = [names.index(f"shear_force[{j}]") for j in range(shear.shape[1])]
    np.testing.assert_allclose(y[rows].T, shear, rtol=0, atol=1e-8 * np.max(np.abs(shear)))
    for name in (
        "alpha", "q", "sensed_rate", "deflection", "deflection_rate",
        "normal_acceleration", "pitch_acceleration",
    ):  # fmt: skip
        ours = np.array(doc["outputs"][name])
        assert np.max(np.abs(ours)) > 0.0, name
        np.testing.assert_allclose(
            y[names.index(name)], ours, rtol=0, atol=1e-8 * np.max(np.abs(ours)), err_msg=name
        )
